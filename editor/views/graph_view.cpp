#include "editor/views/graph_view.h"

#include <QContextMenuEvent>
#include <QHelpEvent>
#include <QKeyEvent>
#include <QLocale>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "core/base/index.h"
#include "editor/views/distance_view.h"

namespace mg::editor {
namespace {

double distance_to_segment(const QPointF& p, const QPointF& a, const QPointF& b) {
  const QPointF ab = b - a;
  const double len2 = QPointF::dotProduct(ab, ab);
  const double t = len2 > 0 ? std::clamp(QPointF::dotProduct(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  const QPointF q = a + t * ab - p;
  return std::hypot(q.x(), q.y());
}

const QColor kClip(120, 180, 255), kRing(90, 230, 140), kRemoved(130, 130, 130, 120), kSelected(255, 255, 255),
    kFaint(200, 200, 210, 22), kUnknown(170, 150, 130);

}  // namespace

GraphView::GraphView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(160, 80);
  setFocusPolicy(Qt::ClickFocus);
  setMouseTracking(false);
}

void GraphView::set_problem(const QString& problem) {
  problem_ = problem;
  update();
}

void GraphView::set_waiting(const QString& what) {
  waiting_ = what;
  update();
}

void GraphView::set_graph(std::shared_ptr<const MotionGraph> graph) {
  graph_ = std::move(graph);
  max_frames_ = 1;
  names_width_ = 0;
  if (graph_)
    for (const auto& t : graph_->takes) {
      max_frames_ = std::max(max_frames_, t.frames);
      names_width_ = std::max<double>(names_width_, fontMetrics().horizontalAdvance(QString::fromStdString(t.name)));
    }
  // Selections of elements that are gone are dropped.
  std::set<int> keep;
  for (int v : selected_nodes_)
    if (graph_ && v < static_cast<int>(graph_->nodes.size()) && graph_->node(v).alive()) keep.insert(v);
  selected_nodes_ = keep;
  if (!graph_ || selected_edge_ >= static_cast<int>(graph_->edges.size()) ||
      (selected_edge_ >= 0 && !graph_->edge(selected_edge_).alive()))
    selected_edge_ = -1;
  std::set<int> keep_edges;
  for (int e : selected_edges_)
    if (graph_ && e < static_cast<int>(graph_->edges.size())) keep_edges.insert(e);
  selected_edges_ = keep_edges;
  if (graph_ && values_.size() != graph_->edges.size()) values_.clear();  // of another graph
  update_colour_range();
  update();
}

void GraphView::set_show_removed(bool on) {
  if (on == show_removed_) return;
  show_removed_ = on;
  update();
  emit show_removed_changed(on);
}

void GraphView::set_scope(Scope scope) {
  scope_ = scope;
  update();
}

void GraphView::set_colours(const QString& caption, std::vector<double> values) {
  values_ = std::move(values);
  colour_caption_ = values_.empty() ? QString() : caption;
  update_colour_range();
  update();
}

double GraphView::value_of(int edge) const {
  if (values_.empty()) return graph_->edge(edge).distance;
  return edge < static_cast<int>(values_.size()) ? values_[ix(edge)] : std::nan("");
}

void GraphView::update_colour_range() {
  std::vector<double> v;
  if (graph_)
    for (int i = 0; i < static_cast<int>(graph_->edges.size()); ++i) {
      const auto& e = graph_->edge(i);
      if (e.kind == EdgeKind::transition && e.alive() && !e.ring && !ring_jump(i) && std::isfinite(value_of(i)))
        v.push_back(value_of(i));
    }
  if (v.empty()) {
    colour_lo_ = 0, colour_hi_ = 1;
    return;
  }
  std::sort(v.begin(), v.end());
  colour_lo_ = v.front();
  colour_hi_ = v[static_cast<std::size_t>(std::floor(0.98 * static_cast<double>(v.size() - 1)))];
  if (!(colour_hi_ > colour_lo_)) colour_hi_ = colour_lo_ + (colour_lo_ != 0 ? std::abs(colour_lo_) : 1.0);
}

QColor GraphView::value_colour(double t) {
  // Viridis without its darkest part, which vanishes on the view's dark background.
  return QColor(DistanceCanvas::ramp(0.3 + 0.7 * std::clamp(t, 0.0, 1.0)));
}

QColor GraphView::colour_of(double value) const {
  if (!std::isfinite(value)) return kUnknown;
  return value_colour((value - colour_lo_) / (colour_hi_ - colour_lo_));
}

bool GraphView::in_selection(int edge) const {
  const auto& e = graph_->edge(edge);
  if (edge == selected_edge_ || selected_edges_.count(edge) || selected_nodes_.count(e.from) ||
      selected_nodes_.count(e.to))
    return true;
  if (!selected_nodes_.empty() || selected_edge_ >= 0 || !selected_edges_.empty() || cursor_ < 0) return false;
  // Nothing selected: the transitions into or out of the take shown.
  const int take = graph_->take_of(cursor_);
  return e.kind == EdgeKind::transition && (graph_->node(e.from).take == take || graph_->node(e.to).take == take);
}

int GraphView::transitions_in_scope() const {
  int n = 0;
  if (graph_)
    for (int i = 0; i < static_cast<int>(graph_->edges.size()); ++i) {
      const auto& e = graph_->edge(i);
      n += e.kind == EdgeKind::transition && !e.ring && e.alive() && drawn(i) &&
           (scope_ == Scope::all || in_selection(i));
    }
  return n;
}

QString GraphView::scope_caption() const {
  if (!graph_) return {};
  const int n = transitions_in_scope();
  const QString count = QLocale().toString(n);
  if (scope_ == Scope::all) return tr("All %1 transitions drawn").arg(count);
  if (selected_edge_ >= 0 && graph_->edge(selected_edge_).kind == EdgeKind::transition && selected_nodes_.empty() &&
      selected_edges_.empty())
    return tr("Transition %1 drawn").arg(selected_edge_);
  if (!selected_edges_.empty() || selected_nodes_.size() > 1)
    return tr("%1 transitions of the selection drawn").arg(count);
  if (!selected_nodes_.empty()) return tr("%1 transitions of node %2 drawn").arg(count).arg(*selected_nodes_.begin());
  if (selected_edge_ >= 0) return tr("%1 transitions of the selection drawn").arg(count);
  const int take = cursor_ >= 0 ? graph_->take_of(cursor_) : -1;
  if (take >= 0)
    return tr("%1 transitions into or out of %2 drawn: click a node or an arc for its own")
        .arg(count)
        .arg(QString::fromStdString(graph_->takes[ix(take)].name));
  return tr("Click a node or show a take to draw its transitions");
}

void GraphView::set_cursor(int frame) {
  cursor_ = frame;
  update();
}

void GraphView::select_node(int node, bool add) {
  if (!add) selected_nodes_.clear();
  selected_edge_ = -1;
  selected_edges_.clear();
  if (node >= 0) selected_nodes_.insert(node);
  update();
  emit node_selected(node);
}

void GraphView::select_edge(int edge) {
  selected_nodes_.clear();
  selected_edges_.clear();
  selected_edge_ = edge;
  update();
  emit edge_selected(edge);
}

void GraphView::select_elements(const std::vector<int>& nodes, const std::vector<int>& edges) {
  selected_nodes_.clear();
  selected_edges_.clear();
  selected_edge_ = -1;
  bool removed = false;
  if (graph_) {
    for (int v : nodes)
      if (v >= 0 && v < static_cast<int>(graph_->nodes.size()))
        selected_nodes_.insert(v), removed = removed || !graph_->node(v).alive();
    for (int e : edges)
      if (e >= 0 && e < static_cast<int>(graph_->edges.size()))
        selected_edges_.insert(e), removed = removed || !graph_->edge(e).alive();
  }
  if (removed) set_show_removed(true);
  update();
}

double GraphView::left() const { return std::clamp(names_width_ + 14, kMinLeft, std::max(kMinLeft, width() / 3.0)); }

double GraphView::lane_y(int take) const { return kTop + pan_y_ + (take + 0.5) * kLane; }

double GraphView::frame_x(int take, int frame) const {
  const auto& t = graph_->takes[ix(take)];
  const double span = std::max(50.0, width() - left() - kRingSpace - 10);
  return left() + pan_x_ + (frame - t.first) / static_cast<double>(max_frames_) * span * zoom_;
}

QPointF GraphView::ring_position(int node) const {
  const auto& n = graph_->node(node);
  const auto& ring = graph_->rings[ix(n.ring)];
  const auto at = std::find(ring.nodes.begin(), ring.nodes.end(), node) - ring.nodes.begin();
  const double r = 40, a = -M_PI / 2 + 2 * M_PI * static_cast<double>(at) / static_cast<double>(ring.nodes.size());
  const QPointF centre(width() - kRingSpace / 2, kTop + 55 + n.ring * 110);
  return centre + QPointF(r * std::cos(a), r * std::sin(a));
}

QPointF GraphView::node_position(int node) const {
  const auto& n = graph_->node(node);
  if (n.ring >= 0 && n.ring < static_cast<int>(graph_->rings.size())) return ring_position(node);
  return {frame_x(n.take, n.frame), lane_y(n.take)};
}

std::vector<QPointF> GraphView::edge_polyline(int edge) const {
  const auto& e = graph_->edge(edge);
  const QPointF a = node_position(e.from), b = node_position(e.to);
  if (e.kind == EdgeKind::self_loop) {
    std::vector<QPointF> loop;
    for (int s = 0; s <= 12; ++s) {
      const double t = 2 * M_PI * s / 12;
      loop.push_back(a + QPointF(5 * std::sin(t), -6 - 6 * std::cos(t) + 6));
    }
    return loop;
  }
  if (e.kind == EdgeKind::clip) return {a, b};
  // Transitions bow away from the lanes so that arcs between neighbours stay visible.
  const QPointF mid = (a + b) / 2, d = b - a;
  const double len = std::hypot(d.x(), d.y());
  const QPointF normal = len > 0 ? QPointF(-d.y() / len, d.x() / len) : QPointF(0, -1);
  const QPointF c = mid + normal * std::min(60.0, 12 + 0.25 * len);
  std::vector<QPointF> pts;
  for (int s = 0; s <= 16; ++s) {
    const double t = s / 16.0;
    pts.push_back((1 - t) * (1 - t) * a + 2 * (1 - t) * t * c + t * t * b);
  }
  return pts;
}

bool GraphView::ring_jump(int edge) const {
  const auto& e = graph_->edge(edge);
  return e.kind == EdgeKind::transition && !e.ring && (graph_->node(e.from).ring >= 0 || graph_->node(e.to).ring >= 0);
}

bool GraphView::drawn(int edge) const {
  // Jumps into and out of a default ring would cover everything (every ring node leaves to
  // every node near the pose): drawn only when one of their nodes is selected.
  const auto& e = graph_->edge(edge);
  return !ring_jump(edge) || selected_nodes_.count(e.from) || selected_nodes_.count(e.to) || edge == selected_edge_;
}

QPointF GraphView::edge_point(int edge) const {
  const auto pts = edge_polyline(edge);
  return pts[pts.size() / 2];
}

std::pair<int, int> GraphView::hit(const QPointF& pos) const {
  if (!graph_) return {-1, -1};
  double best = 6.0;
  int node = -1;
  for (std::size_t v = 0; v < graph_->nodes.size(); ++v) {
    const auto& n = graph_->nodes[v];
    if (!visible(n.alive()) || n.ring < -1) continue;
    const QPointF p = node_position(static_cast<int>(v));
    const double d = std::hypot(p.x() - pos.x(), p.y() - pos.y());
    if (d < best) best = d, node = static_cast<int>(v);
  }
  if (node >= 0) return {node, -1};
  best = 5.0;
  int edge = -1;
  for (std::size_t i = 0; i < graph_->edges.size(); ++i) {
    const auto& e = graph_->edges[i];
    if (!visible(e.alive()) || graph_->node(e.from).ring < -1 || !drawn(static_cast<int>(i))) continue;
    const bool arc = e.kind == EdgeKind::transition && !e.ring;
    if (arc && scope_ == Scope::selection && !in_selection(static_cast<int>(i))) continue;
    const auto pts = edge_polyline(static_cast<int>(i));
    for (std::size_t s = 1; s < pts.size(); ++s) {
      const double d = distance_to_segment(pos, pts[s - 1], pts[s]);
      if (d < best) best = d, edge = static_cast<int>(i);
    }
  }
  return {-1, edge};
}

QString GraphView::describe_node(int node) const {
  const auto& n = graph_->node(node);
  const auto& t = graph_->takes[ix(n.take)];
  QString s = tr("node %1: %2, frame %3").arg(node).arg(QString::fromStdString(t.name)).arg(n.frame - t.first);
  if (n.ring >= 0)
    s += n.gateway ? tr(", gateway of default ring %1").arg(n.ring) : tr(", default ring %1").arg(n.ring);
  if (n.merged_frames.size() > 1) s += tr(", %1 cuts merged").arg(n.merged_frames.size());
  if (!n.alive()) s += tr(" (removed: %1)").arg(QString::fromLatin1(to_string(n.removed)));
  return s;
}

QString GraphView::describe_edge(int edge) const {
  const auto& e = graph_->edge(edge);
  QString s;
  if (e.kind == EdgeKind::clip) {
    const auto& t = graph_->takes[ix(graph_->node(e.from).take)];
    QStringList labels;
    for (const auto& l : e.labels) labels << QString::fromStdString(l);
    s = tr("clip %1: %2 frames %3-%4")
            .arg(edge)
            .arg(QString::fromStdString(t.name))
            .arg(e.first - t.first)
            .arg(e.last - t.first);
    if (!labels.isEmpty()) s += QStringLiteral(" [") + labels.join(QStringLiteral(", ")) + QStringLiteral("]");
  } else if (e.kind == EdgeKind::transition) {
    s = tr("transition %1: node %2 -> node %3, D = %4, blend %5 frames, turn %6 deg")
            .arg(edge)
            .arg(e.from)
            .arg(e.to)
            .arg(e.distance, 0, 'g', 4)
            .arg(e.blend)
            .arg(e.alignment.theta * 180 / M_PI, 0, 'f', 1);
    if (!e.alive() && e.removed == Removal::above_threshold)
      s += tr(" (threshold %1)").arg(graph_->threshold, 0, 'g', 4);
  } else {
    s = tr("self loop %1 at node %2: play on").arg(edge).arg(e.from);
  }
  if (!e.alive()) s += tr(" (removed: %1)").arg(QString::fromLatin1(to_string(e.removed)));
  return s;
}

void GraphView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(32, 34, 40));
  if (!graph_) {
    if (problem_.isEmpty()) {
      p.setPen(Qt::lightGray);
      p.drawText(rect(), Qt::AlignCenter,
                 waiting_.isEmpty() ? tr("No motion graph: Graph > Build motion graph") : waiting_);
    } else {
      p.setPen(QColor(240, 170, 80));
      p.drawText(rect().adjusted(24, 24, -24, -24), Qt::AlignCenter | Qt::TextWordWrap,
                 tr("The project's motion graph could not be read:\n%1\n\nGraph > Build motion graph makes a new "
                    "one.")
                     .arg(problem_));
    }
    return;
  }
  p.setRenderHint(QPainter::Antialiasing);
  // Lanes (their names are drawn last, over whatever was panned under them).
  for (std::size_t t = 0; t < graph_->takes.size(); ++t) {
    const double y = lane_y(static_cast<int>(t));
    if (y < -kLane || y > height() + kLane) continue;
    p.setPen(QColor(70, 72, 80));
    p.drawLine(QPointF(frame_x(static_cast<int>(t), graph_->takes[t].first), y),
               QPointF(frame_x(static_cast<int>(t), graph_->takes[t].first + graph_->takes[t].frames), y));
  }
  // Edges, bottom to top: transitions outside the selection (faint), removed elements, the
  // selection's transitions (the highest values last, on top), clips, loops and rings, and the
  // selected elements over everything.
  auto draw = [&](int i, const QPen& pen) {
    p.setPen(pen);
    const auto pts = edge_polyline(i);
    p.drawPolyline(pts.data(), static_cast<int>(pts.size()));
  };
  std::vector<int> faint, removed, shown, structure;
  for (int i = 0; i < static_cast<int>(graph_->edges.size()); ++i) {
    const auto& e = graph_->edge(i);
    if (graph_->node(e.from).ring < -1 || graph_->node(e.to).ring < -1) continue;
    if (!visible(e.alive()) || !drawn(i)) continue;
    const bool arc = e.kind == EdgeKind::transition && !e.ring;
    const bool full = !arc || scope_ == Scope::all || in_selection(i);
    if (!full) {
      if (scope_ == Scope::selection_faint && e.alive()) faint.push_back(i);
    } else if (!e.alive()) {
      removed.push_back(i);
    } else {
      (arc ? shown : structure).push_back(i);
    }
  }
  for (int i : faint) draw(i, QPen(kFaint, 1.0));
  for (int i : removed) {
    QPen pen(kRemoved, graph_->edge(i).kind == EdgeKind::clip ? 3.0 : 1.0);
    pen.setStyle(Qt::DashLine);
    draw(i, pen);
  }
  std::stable_sort(shown.begin(), shown.end(), [&](int x, int y) {
    const double vx = value_of(x), vy = value_of(y);
    return (std::isfinite(vx) ? vx : -1e300) < (std::isfinite(vy) ? vy : -1e300);
  });
  const double arc_width = shown.size() > 400 ? 1.0 : 1.6;
  for (int i : shown) {
    // Jumps into and out of a ring join a pose, not a window of D: drawn in the ring's colour.
    draw(i, QPen(ring_jump(i) ? QColor(kRing.red(), kRing.green(), kRing.blue(), 110) : colour_of(value_of(i)),
                 arc_width));
  }
  for (int i : structure) {
    const auto& e = graph_->edge(i);
    draw(i, QPen(e.ring ? kRing : kClip, e.kind == EdgeKind::clip ? 3.0 : 1.0));
  }
  for (int i : selected_edges_)
    if (visible(graph_->edge(i).alive())) {
      QPen pen(kSelected, graph_->edge(i).kind == EdgeKind::clip ? 3.0 : 1.5);
      if (!graph_->edge(i).alive()) pen.setStyle(Qt::DashLine);
      draw(i, pen);
    }
  if (selected_edge_ >= 0 && visible(graph_->edge(selected_edge_).alive()))
    draw(selected_edge_, QPen(kSelected, graph_->edge(selected_edge_).kind == EdgeKind::clip ? 4.0 : 2.5));
  // A playback's walk, over the edges.
  for (int w : walk_) {
    if (w < 0 || w >= static_cast<int>(graph_->edges.size())) continue;
    p.setPen(QPen(QColor(255, 150, 40), w == walk_current_ ? 4.0 : 2.0));
    const auto pts = edge_polyline(w);
    p.drawPolyline(pts.data(), static_cast<int>(pts.size()));
  }
  // Nodes.
  for (std::size_t v = 0; v < graph_->nodes.size(); ++v) {
    const auto& n = graph_->nodes[v];
    if (!visible(n.alive()) || n.ring < -1) continue;
    const QPointF c = node_position(static_cast<int>(v));
    const bool selected = selected_nodes_.count(static_cast<int>(v)) != 0;
    p.setPen(QPen(selected ? kSelected : QColor(20, 20, 20), selected ? 2 : 1));
    p.setBrush(!n.alive() ? kRemoved : n.gateway ? QColor(255, 230, 90) : n.ring >= 0 ? kRing : kClip);
    const double r = n.gateway ? 6 : 4;
    p.drawEllipse(c, r, r);
  }
  // Playback position.
  if (cursor_ >= 0) {
    const int t = graph_->take_of(cursor_);
    if (t >= 0) {
      const double x = frame_x(t, cursor_), y = lane_y(t);
      p.setPen(QPen(QColor(255, 80, 80), 2));
      p.drawLine(QPointF(x, y - kLane / 2 + 2), QPointF(x, y + kLane / 2 - 2));
    }
  }
  draw_lane_names(p);
  // What is drawn, along the top.
  const QString caption =
      fontMetrics().elidedText(scope_caption(), Qt::ElideRight, static_cast<int>(width() - left() - kRingSpace));
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(32, 34, 40, 200));
  p.drawRect(QRectF(left() - 2, 0, fontMetrics().horizontalAdvance(caption) + 8, kTop));
  p.setPen(QColor(200, 200, 205));
  p.drawText(QRectF(left() + 2, 0, width() - left() - kRingSpace, kTop), Qt::AlignVCenter | Qt::AlignLeft, caption);
  draw_legend(p);
}

void GraphView::draw_lane_names(QPainter& p) const {
  const double w = left() - 6;
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(32, 34, 40, 225));
  p.drawRect(QRectF(0, 0, w, height() - kLegend));
  p.setPen(Qt::lightGray);
  for (std::size_t t = 0; t < graph_->takes.size(); ++t) {
    const double y = lane_y(static_cast<int>(t));
    if (y < -kLane || y > height() + kLane) continue;
    const QString name = fontMetrics().elidedText(QString::fromStdString(graph_->takes[t].name), Qt::ElideMiddle,
                                                  static_cast<int>(w - 6));
    p.drawText(QRectF(4, y - kLane / 2, w - 4, kLane), Qt::AlignVCenter | Qt::AlignLeft, name);
  }
}

// What the colours mean, along the bottom edge: the elements' key, then the transitions'
// colour bar.
void GraphView::draw_legend(QPainter& p) const {
  const QRectF strip(0, height() - kLegend, width(), kLegend);
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(24, 25, 30));
  p.drawRect(strip);
  struct Item {
    QColor colour;
    bool line, dashed;
    QString text;
  };
  const Item items[] = {{kClip, true, false, tr("clip")},
                        {QColor(), true, false, tr("transition")},
                        {kRing, true, false, tr("default-pose ring")},
                        {QColor(255, 230, 90), false, false, tr("gateway node")},
                        {kRemoved, true, true, tr("removed")},
                        {kSelected, true, false, tr("selected")},
                        {QColor(255, 80, 80), true, false, tr("frame shown")}};
  double x = 8;
  const double y = strip.top() + kLegendRow / 2;
  for (const auto& item : items) {
    if (!item.colour.isValid()) {  // a transition: a few of the colour bar's colours
      for (int k = 0; k < 6; ++k) {
        p.setPen(QPen(value_colour(k / 5.0), 3, Qt::SolidLine, Qt::FlatCap));
        p.drawLine(QPointF(x + 3 * k, y), QPointF(x + 3 * k + 3, y));
      }
    } else if (item.line) {
      QPen pen(item.colour, 3);
      if (item.dashed) pen.setStyle(Qt::DashLine);
      p.setPen(pen);
      p.drawLine(QPointF(x, y), QPointF(x + 18, y));
    } else {
      p.setPen(QPen(QColor(20, 20, 20), 1));
      p.setBrush(item.colour);
      p.drawEllipse(QPointF(x + 9, y), 5, 5);
    }
    x += 24;
    p.setPen(Qt::lightGray);
    const double tw = fontMetrics().horizontalAdvance(item.text);
    p.drawText(QRectF(x, strip.top(), tw + 2, kLegendRow), Qt::AlignVCenter | Qt::AlignLeft, item.text);
    x += tw + 16;
  }
  draw_colour_bar(p, QRectF(0, strip.top() + kLegendRow, width(), kLegendRow));
}

// "transitions coloured by <what>: lo [bar] hi", and the neutral colour of unknown values.
void GraphView::draw_colour_bar(QPainter& p, const QRectF& row) const {
  const QLocale locale;
  auto number = [&](double v) { return locale.toString(v, 'g', 3); };
  const QString caption =
      tr("transitions coloured by %1:").arg(colour_caption_.isEmpty() ? tr("distance D") : colour_caption_);
  p.setPen(Qt::lightGray);
  double x = 8;
  const double tw = fontMetrics().horizontalAdvance(caption);
  p.drawText(QRectF(x, row.top(), tw + 2, row.height()), Qt::AlignVCenter | Qt::AlignLeft, caption);
  x += tw + 8;
  const QString lo = number(colour_lo_), hi = number(colour_hi_);
  const double lw = fontMetrics().horizontalAdvance(lo);
  p.drawText(QRectF(x, row.top(), lw + 2, row.height()), Qt::AlignVCenter | Qt::AlignLeft, lo);
  x += lw + 6;
  const double bar = std::clamp(width() * 0.25, 80.0, 260.0);
  const QRectF bar_rect(x, row.top() + 6, bar, row.height() - 12);
  for (int k = 0; k < static_cast<int>(bar); ++k) {
    p.setPen(value_colour(k / (bar - 1)));
    p.drawLine(QPointF(x + k + 0.5, bar_rect.top()), QPointF(x + k + 0.5, bar_rect.bottom()));
  }
  x += bar + 6;
  const QString top = tr("%1 and above").arg(hi);
  const double hw = fontMetrics().horizontalAdvance(top);
  p.setPen(Qt::lightGray);
  p.drawText(QRectF(x, row.top(), hw + 2, row.height()), Qt::AlignVCenter | Qt::AlignLeft, top);
  x += hw + 20;
  if (!values_.empty()) {
    p.setPen(QPen(kUnknown, 3));
    p.drawLine(QPointF(x, row.center().y()), QPointF(x + 18, row.center().y()));
    x += 24;
    p.setPen(Qt::lightGray);
    const QString unknown = tr("not measured yet");
    p.drawText(QRectF(x, row.top(), fontMetrics().horizontalAdvance(unknown) + 2, row.height()),
               Qt::AlignVCenter | Qt::AlignLeft, unknown);
    x += fontMetrics().horizontalAdvance(unknown) + 20;
  }
  if (scope_ == Scope::selection_faint) {
    p.setPen(QPen(QColor(200, 200, 210, 90), 3));
    p.drawLine(QPointF(x, row.center().y()), QPointF(x + 18, row.center().y()));
    x += 24;
    p.setPen(Qt::lightGray);
    p.drawText(QRectF(x, row.top(), width() - x, row.height()), Qt::AlignVCenter | Qt::AlignLeft,
               tr("faint: outside the selection"));
  }
}

void GraphView::set_walk(std::vector<int> edges, int current) {
  walk_ = std::move(edges);
  walk_current_ = current;
  update();
}

void GraphView::mousePressEvent(QMouseEvent* e) {
  press_ = e->position();
  press_pan_x_ = pan_x_;
  press_pan_y_ = pan_y_;
  dragging_ = false;
}

void GraphView::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton)) return;
  const QPointF d = e->position() - press_;
  if (!dragging_ && std::hypot(d.x(), d.y()) < 4) return;
  dragging_ = true;
  pan_x_ = press_pan_x_ + d.x();
  pan_y_ = press_pan_y_ + d.y();
  update();
}

void GraphView::mouseReleaseEvent(QMouseEvent* e) {
  if (dragging_ || e->button() != Qt::LeftButton) return;
  const auto [node, edge] = hit(e->position());
  if (node >= 0)
    select_node(node, e->modifiers() & Qt::ControlModifier);
  else if (edge >= 0)
    select_edge(edge);
}

void GraphView::wheelEvent(QWheelEvent* e) {
  if (e->modifiers() & Qt::ShiftModifier) {
    pan_y_ += e->angleDelta().y() / 4.0;
  } else {
    const double factor = std::pow(1.25, e->angleDelta().y() / 120.0);
    const double x = e->position().x() - left();
    pan_x_ = x - (x - pan_x_) * factor;
    zoom_ = std::clamp(zoom_ * factor, 0.2, 500.0);
  }
  update();
  e->accept();
}

void GraphView::keyPressEvent(QKeyEvent* e) {
  if ((e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace) && selected_edge_ >= 0)
    emit delete_requested(selected_edge_);
  else if (e->key() == Qt::Key_M && selected_nodes_.size() >= 2)
    emit merge_requested({selected_nodes_.begin(), selected_nodes_.end()});
  else
    QWidget::keyPressEvent(e);
}

void GraphView::contextMenuEvent(QContextMenuEvent* e) {
  QMenu menu(this);
  QAction* del = menu.addAction(tr("Delete transition"), this, [this]() { emit delete_requested(selected_edge_); });
  del->setEnabled(graph_ && selected_edge_ >= 0 && graph_->edge(selected_edge_).kind == EdgeKind::transition);
  QAction* merge = menu.addAction(tr("Merge selected nodes"), this, [this]() {
    emit merge_requested({selected_nodes_.begin(), selected_nodes_.end()});
  });
  merge->setEnabled(selected_nodes_.size() >= 2);
  menu.addSeparator();
  menu.addAction(tr("Mark current frame as a default pose"), this, &GraphView::default_pose_requested)
      ->setEnabled(graph_ != nullptr);
  menu.addAction(tr("Rebuild default sub-graph"), this, &GraphView::rebuild_rings_requested)
      ->setEnabled(graph_ != nullptr);
  menu.addSeparator();
  QAction* removed = menu.addAction(tr("Show removed"), this, [this](bool on) { set_show_removed(on); });
  removed->setCheckable(true);
  removed->setChecked(show_removed_);
  menu.exec(e->globalPos());
}

bool GraphView::event(QEvent* e) {
  if (e->type() == QEvent::ToolTip && graph_) {
    auto* h = static_cast<QHelpEvent*>(e);
    const auto [node, edge] = hit(h->pos());
    if (node >= 0)
      QToolTip::showText(h->globalPos(), describe_node(node), this);
    else if (edge >= 0)
      QToolTip::showText(h->globalPos(), describe_edge(edge), this);
    else
      QToolTip::hideText();
    return true;
  }
  return QWidget::event(e);
}

}  // namespace mg::editor
