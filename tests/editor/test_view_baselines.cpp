// The graph docks' views drawn at a fixed size and compared with reviewed baseline images
// (tests/editor/baselines; a missing or different image is written to build/.../actual for
// review): the motion graph and the distance matrix of the demo performer's graph, and the
// evaluation report (in test_graph_editor.cpp, where the evaluation runs).
#include <gtest/gtest.h>

#include <QApplication>
#include <QTreeWidget>
#include <cmath>
#include <memory>

#include "core/graph/graph_build.h"
#include "editor/views/distance_view.h"
#include "editor/views/graph_panel.h"
#include "editor/views/graph_view.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/demo_support.h"

namespace mg::editor {
namespace {

using test::expect_matches_baseline;

struct DemoBuild {
  std::shared_ptr<const MotionGraph> graph;
  std::shared_ptr<const DistanceScan> scan;
  std::shared_ptr<const DistanceEngine> engine;
  std::vector<int> starts;
};

const DemoBuild& demo_build() {
  static const DemoBuild b = [] {
    const Database& db = test::demo_database();
    BuildResult r = build_motion_graph(db, GraphParams{});
    DemoBuild out;
    out.graph = std::make_shared<const MotionGraph>(std::move(r.graph));
    out.scan = std::make_shared<const DistanceScan>(std::move(r.scan));
    out.engine = r.engine;
    for (const auto& t : db.takes) out.starts.push_back(t.first);
    return out;
  }();
  return b;
}

TEST(ViewBaseline, MotionGraphOfTheDemoPerformer) {
  const auto& b = demo_build();
  GraphView view;
  view.resize(1000, 420);
  view.set_graph(b.graph);
  view.set_cursor(b.graph->takes[2].first + 60);
  // A selected transition and node, drawn highlighted.
  for (std::size_t e = 0; e < b.graph->edges.size(); ++e)
    if (b.graph->edges[e].alive() && b.graph->edges[e].kind == EdgeKind::transition) {
      view.select_edge(static_cast<int>(e));
      break;
    }
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("graph_view_demo"));
}

// The pixels of the view with a node selected: each of the node's transitions is drawn in the
// colour of its distance on the legend's bar, and where other transitions would be (drawn there
// with every transition shown) there is only background.
TEST(ViewBaseline, ANodeSelectedDrawsOnlyItsOwnTransitions) {
  const auto& b = demo_build();
  const MotionGraph& g = *b.graph;
  GraphView view;
  view.resize(1000, 420);
  view.set_graph(b.graph);
  auto own_transitions = [&](int v) {
    std::vector<int> out;
    for (int e = 0; e < static_cast<int>(g.edges.size()); ++e) {
      const auto& edge = g.edge(e);
      if (edge.alive() && edge.kind == EdgeKind::transition && !edge.ring && (edge.from == v || edge.to == v))
        out.push_back(e);
    }
    return out;
  };
  // A node of an action take with a few transitions, none of them into or out of a ring.
  // Jumps into and out of a default ring (drawn in the ring's colour when their node is selected).
  auto ring_jumps = [&](int v) {
    int n = 0;
    for (const auto& edge : g.edges)
      n += edge.alive() && edge.kind == EdgeKind::transition && !edge.ring && (edge.from == v || edge.to == v) &&
           (g.node(edge.from).ring >= 0 || g.node(edge.to).ring >= 0);
    return n;
  };
  auto between_takes = [&](int v) {
    std::vector<int> out;
    for (int e : own_transitions(v))
      if (g.node(g.edge(e).from).ring < 0 && g.node(g.edge(e).to).ring < 0) out.push_back(e);
    return out;
  };
  // The node of take 3 with the most transitions to other takes, preferably without ring jumps.
  int node = -1;
  std::size_t most = 3;
  for (int no_jumps = 1; no_jumps >= 0 && node < 0; --no_jumps)
    for (int v = 0; v < static_cast<int>(g.nodes.size()); ++v)
      if (g.node(v).alive() && g.node(v).ring < 0 && g.node(v).take == 3 && between_takes(v).size() > most &&
          (!no_jumps || ring_jumps(v) == 0))
        node = v, most = between_takes(v).size();
  ASSERT_GE(node, 0);
  const std::vector<int> own = between_takes(node);
  view.select_node(node);
  EXPECT_EQ(view.transitions_in_scope(), static_cast<int>(own.size()) + ring_jumps(node));
  const QImage shown = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  auto close = [](QRgb a, QColor c, int tolerance) {
    return std::abs(qRed(a) - c.red()) + std::abs(qGreen(a) - c.green()) + std::abs(qBlue(a) - c.blue()) <= tolerance;
  };
  const QColor background(32, 34, 40);
  auto off_lanes = [&](const QPointF& at) {
    for (std::size_t v = 0; v < g.nodes.size(); ++v)  // the lanes: where the takes' nodes are
      if (g.nodes[v].ring < 0 && std::abs(view.node_position(static_cast<int>(v)).y() - at.y()) <= 8) return false;
    if (at.x() > view.width() - 160) return false;  // the rings
    return at.y() >= 24 && at.y() <= view.height() - 50;
  };
  // Each own transition: along its arc, away from the lanes, the colour of a distance on the
  // bar, its own or that of another of the node's arcs crossing it (a pixel of the 3 x 3 around
  // the point, the arcs being antialiased).
  std::vector<QColor> own_colours;
  for (int e : own) own_colours.push_back(view.colour_of(view.value_of(e)));
  int checked = 0, own_colour = 0;
  for (int e : own) {
    const auto pts = view.edge_polyline(e);
    for (std::size_t k = 2; k + 2 < pts.size(); k += 3) {
      if (!off_lanes(pts[k])) continue;
      bool mine = false, ours = false;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy) {
          const QRgb px = shown.pixel(pts[k].toPoint() + QPoint(dx, dy));
          mine = mine || close(px, view.colour_of(view.value_of(e)), 40);
          for (const QColor& c : own_colours) ours = ours || close(px, c, 40);
        }
      EXPECT_TRUE(ours) << "transition " << e << " at " << pts[k].x() << "," << pts[k].y();
      ++checked;
      own_colour += mine;
    }
  }
  EXPECT_GE(checked, static_cast<int>(own.size()));
  EXPECT_GT(own_colour, checked * 3 / 4) << "mostly the arc's own colour";
  // Other transitions' midpoints, away from the lanes and the node's own arcs: background.
  std::vector<QPointF> others;
  for (int e = 0; e < static_cast<int>(g.edges.size()) && others.size() < 200; ++e) {
    const auto& edge = g.edge(e);
    if (!edge.alive() || edge.kind != EdgeKind::transition || edge.ring || edge.from == node || edge.to == node ||
        g.node(edge.from).ring >= 0 || g.node(edge.to).ring >= 0)
      continue;
    const QPointF at = view.edge_point(e);
    if (at.x() < 200 || at.x() > view.width() - 160 || at.y() < 24 || at.y() > view.height() - 50) continue;
    const bool clear = off_lanes(at);
    // Nothing the view draws with this selection (the node's arcs, clips, nodes) within 5 px.
    if (clear && view.hit(at) == std::pair<int, int>{-1, -1}) others.push_back(at);
  }
  ASSERT_GE(others.size(), 20u);
  for (const QPointF& at : others)
    EXPECT_TRUE(close(shown.pixel(at.toPoint()), background, 12)) << at.x() << "," << at.y();
  // With every transition drawn, most of those points are arcs: the check above could fail.
  view.set_scope(GraphView::Scope::all);
  const QImage all = view.grab().toImage().convertToFormat(QImage::Format_RGB32);
  int drawn = 0;
  for (const QPointF& at : others) drawn += !close(all.pixel(at.toPoint()), background, 12);
  EXPECT_GT(drawn, static_cast<int>(others.size()) * 3 / 4);
  view.set_scope(GraphView::Scope::selection);
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("graph_view_node_selected"));
}

// With nothing selected the take shown has its transitions drawn; the pruning summary lists
// every reason the build removed something, and a click on a row selects its elements.
TEST(ViewBaseline, TheGraphPanelDrawsTheTakeShownAndSelectsWhatPruningRemoved) {
  const auto& b = demo_build();
  const MotionGraph& g = *b.graph;
  GraphPanel panel;
  panel.resize(1200, 460);
  panel.set_graph(b.graph);
  GraphView& view = *panel.view();
  view.set_cursor(g.takes[1].first + 30);
  int of_take = 0;
  for (const auto& e : g.edges)
    of_take += e.alive() && e.kind == EdgeKind::transition && !e.ring && g.node(e.from).ring < 0 &&
               g.node(e.to).ring < 0 && (g.node(e.from).take == 1 || g.node(e.to).take == 1);
  EXPECT_EQ(view.transitions_in_scope(), of_take);
  EXPECT_NE(view.scope_caption().indexOf(QString::fromStdString(g.takes[1].name)), -1);
  const PruningSummary s = pruning_summary(g);
  ASSERT_FALSE(s.reasons.empty());
  QTreeWidgetItem* row = nullptr;
  for (int i = 0; i < panel.pruning()->topLevelItemCount() && !row; ++i)
    if (panel.pruning()->topLevelItem(i)->text(0).startsWith(
            QString::fromLatin1(to_string(s.reasons[0].reason)).replace(QLatin1Char('_'), QLatin1Char(' '))))
      row = panel.pruning()->topLevelItem(i);
  ASSERT_NE(row, nullptr);
  view.set_show_removed(false);
  panel.select_row(row);
  EXPECT_TRUE(view.show_removed()) << "removed elements are shown to be seen";
  EXPECT_EQ(view.selected_nodes(), std::set<int>(s.reasons[0].nodes.begin(), s.reasons[0].nodes.end()));
  std::set<int> edges(s.reasons[0].clips.begin(), s.reasons[0].clips.end());
  edges.insert(s.reasons[0].transitions.begin(), s.reasons[0].transitions.end());
  edges.insert(s.reasons[0].self_loops.begin(), s.reasons[0].self_loops.end());
  EXPECT_EQ(view.selected_edges(), edges);
  view.select_node(-1);
  expect_matches_baseline(panel.grab().toImage(), QStringLiteral("graph_panel_take_shown"));
}

TEST(ViewBaseline, DistanceMatrixOfTheDemoPerformer) {
  const auto& b = demo_build();
  DistanceView view;
  view.resize(520, 560);
  view.set_data(b.scan, b.engine, b.starts);
  std::vector<std::string> names;
  for (const auto& t : test::demo_database().takes) names.push_back(t.name);
  view.set_takes(names, test::demo_database().rate_hz);
  view.set_quantile(0.02);
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("distance_view_demo"));
  // Zoomed onto the first takes at full resolution.
  view.canvas()->set_view(QRectF(0, 0, 400, 400));
  ASSERT_TRUE(view.canvas()->full_resolution());
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("distance_view_demo_zoomed"));
}

// The legend says what the matrix shows: at sampled pairs of a full-resolution view, the
// matrix's pixel is the colour the legend's bar has at that pair's distance (computed anew by
// the engine), and the threshold line lies where the threshold's distance is on the bar.
TEST(DistanceLegend, ItsColoursAreTheMatrixsAtTheDistancesShown) {
  const auto& b = demo_build();
  DistanceView view;
  view.resize(520, 560);
  view.set_data(b.scan, b.engine, b.starts);
  view.set_quantile(0.05);
  view.canvas()->set_view(QRectF(100, 100, 300, 300));
  ASSERT_TRUE(view.canvas()->full_resolution());
  const QImage matrix = view.canvas()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const QImage legend = view.legend()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const auto close = [](QRgb a, QRgb c, int tolerance) {
    return std::abs(qRed(a) - qRed(c)) + std::abs(qGreen(a) - qGreen(c)) + std::abs(qBlue(a) - qBlue(c)) <= tolerance;
  };
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    // Pairs in the view's lower half (below the take-name band), away from the candidates.
    const int i = 260 + (k * 37) % 130, j = 150 + (k * 53) % 240;  // clear of the name bands
    const double d = b.engine->pair(i, j).distance;
    if (!std::isfinite(d)) continue;
    bool near_candidate = false;
    for (const auto& m : b.scan->minima)
      near_candidate =
          near_candidate || (std::abs(m.i - i) + std::abs(m.j - j) < 4) || (std::abs(m.j - i) + std::abs(m.i - j) < 4);
    if (near_candidate) continue;
    const QPointF at = view.canvas()->to_widget(i + 0.5, j + 0.5);
    const QRgb shown = matrix.pixel(at.toPoint());
    // The view is scaled to the widget: the pixel shows this pair or a neighbour.
    bool matches = false;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        matches = matches ||
                  close(shown, view.canvas()->colour(static_cast<float>(b.engine->pair(i + di, j + dj).distance)), 6);
    EXPECT_TRUE(matches) << i << "," << j << std::hex << " shown " << shown;
    const int y = static_cast<int>(std::lround(view.legend()->y_of(d)));
    const QRgb bar = legend.pixel(view.legend()->bar_left() + view.legend()->bar_width() / 2, y);
    EXPECT_TRUE(close(bar, shown, 24)) << "pair " << i << "," << j << " D=" << d << ": bar " << std::hex << bar
                                       << " matrix " << shown;
    ++checked;
  }
  EXPECT_GE(checked, 20);
  // The threshold line, in the candidates' red, at the threshold's place on the bar.
  const int ty = static_cast<int>(std::lround(view.legend()->y_of(view.canvas()->threshold())));
  const QRgb line = legend.pixel(legend.width() - 3, ty);
  EXPECT_GT(qRed(line), 200);
  EXPECT_LT(qGreen(line), 120);
}

}  // namespace
}  // namespace mg::editor
