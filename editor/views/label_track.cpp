#include "editor/views/label_track.h"

#include <QContextMenuEvent>
#include <QKeyEvent>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

#include "core/base/index.h"

namespace mg::editor {
namespace {
constexpr int kMargin = 8;     // the slider handle's half width: frames line up with the slider
constexpr int kLane = 20;      // height of one lane of bars
constexpr int kEndGrip = 5;    // pixels either side of a bar's end that resize it
constexpr int kDragStart = 3;  // pixels before a press becomes a drag

// A colour per name, the same in every take and run.
QColor colour_of(const std::string& name) {
  std::uint32_t h = 2166136261u;
  for (const unsigned char c : name) h = (h ^ c) * 16777619u;
  return QColor::fromHsv(static_cast<int>(h % 360), 110, 175);
}
}  // namespace

LabelTrack::LabelTrack(QWidget* parent) : QWidget(parent) {
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  setToolTip(
      tr("Action labels of the take. Drag over the track to label frames; drag a label to move it, "
         "its ends to resize it (Shift+drag starts a new one over it); double-click to rename; Delete removes it."));
}

void LabelTrack::set_take(int frames, std::vector<Label> labels, bool editable) {
  frames_ = std::max(frames, 0);
  editable_ = editable;
  selected_ = -1;
  drag_ = Drag::none;
  labels_ = std::move(labels);
  layout_lanes();
}

void LabelTrack::set_labels(std::vector<Label> labels) {
  Label was;
  const bool had = selected_ >= 0 && selected_ < static_cast<int>(labels_.size());
  if (had) was = labels_[ix(selected_)];
  labels_ = std::move(labels);
  selected_ = -1;
  if (had)
    for (std::size_t i = 0; i < labels_.size(); ++i)
      if (labels_[i].name == was.name && labels_[i].begin == was.begin && labels_[i].end == was.end)
        selected_ = static_cast<int>(i);
  drag_ = Drag::none;
  layout_lanes();
}

void LabelTrack::layout_lanes() {
  // Greedy interval colouring in order of the beginnings: each label in the first lane free.
  std::vector<std::size_t> order(labels_.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [this](std::size_t a, std::size_t b) { return labels_[a].begin < labels_[b].begin; });
  lane_.assign(labels_.size(), 0);
  std::vector<int> lane_end;
  for (const std::size_t i : order) {
    std::size_t lane = 0;
    while (lane < lane_end.size() && lane_end[lane] > labels_[i].begin) ++lane;
    if (lane == lane_end.size()) lane_end.push_back(0);
    lane_end[lane] = labels_[i].end;
    lane_[i] = static_cast<int>(lane);
  }
  updateGeometry();
  update();
}

int LabelTrack::lanes() const {
  int n = 1;
  for (const int l : lane_) n = std::max(n, l + 1);
  return n;
}

QSize LabelTrack::sizeHint() const { return {400, lanes() * kLane + 6}; }
QSize LabelTrack::minimumSizeHint() const { return {100, lanes() * kLane + 6}; }

void LabelTrack::set_cursor(int frame) {
  if (frame == cursor_) return;
  cursor_ = frame;
  update();
}

void LabelTrack::select(int index) {
  selected_ = index >= 0 && index < static_cast<int>(labels_.size()) ? index : -1;
  update();
}

double LabelTrack::x_of(double frame) const {
  const double span = std::max(1, width() - 2 * kMargin);
  return kMargin + span * frame / std::max(frames_, 1);
}

int LabelTrack::frame_at(double x) const {
  const double span = std::max(1, width() - 2 * kMargin);
  return std::clamp(static_cast<int>(std::lround((x - kMargin) / span * frames_)), 0, frames_);
}

QRect LabelTrack::bar(int index) const {
  const Label& l = labels_.at(ix(index));
  const int x0 = static_cast<int>(std::lround(x_of(l.begin)));
  const int x1 = std::max(x0 + 2, static_cast<int>(std::lround(x_of(l.end))));
  return {x0, 3 + lane_.at(ix(index)) * kLane, x1 - x0, kLane - 3};
}

LabelTrack::Hit LabelTrack::hit(const QPoint& at) const {
  Hit best;
  for (int i = static_cast<int>(labels_.size()) - 1; i >= 0; --i) {
    const QRect r = bar(i);
    if (at.y() < r.top() || at.y() > r.bottom()) continue;
    if (std::abs(at.x() - r.left()) <= kEndGrip) return {i, Drag::begin};
    if (std::abs(at.x() - r.right()) <= kEndGrip) return {i, Drag::end};
    if (r.contains(at)) best = {i, Drag::move};
  }
  return best;
}

void LabelTrack::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(36, 38, 44));
  if (frames_ == 0) {
    p.setPen(QColor(130, 134, 142));
    p.drawText(rect(), Qt::AlignCenter, tr("no take"));
    return;
  }
  const auto draw_bar = [&p](const QRect& r, const QColor& fill, const QString& text, bool selected) {
    p.setPen(selected ? QPen(QColor(255, 255, 255), 2) : QPen(fill.darker(140), 1));
    p.setBrush(fill);
    p.drawRoundedRect(r, 3, 3);
    p.setPen(QColor(20, 20, 24));
    const QRect inner = r.adjusted(4, 0, -3, 0);
    p.drawText(inner, Qt::AlignVCenter | Qt::AlignLeft,
               p.fontMetrics().elidedText(text, Qt::ElideRight, inner.width()));
  };
  for (std::size_t i = 0; i < labels_.size(); ++i) {
    const bool dragged = drag_ != Drag::none && drag_ != Drag::create && selected_ == static_cast<int>(i);
    const QColor c = colour_of(labels_[i].name);
    draw_bar(bar(static_cast<int>(i)), dragged ? c.darker(170) : c, QString::fromStdString(labels_[i].name),
             !dragged && selected_ == static_cast<int>(i));
  }
  if (drag_ != Drag::none && preview_.end > preview_.begin) {  // where the drag puts it
    const int x0 = static_cast<int>(std::lround(x_of(preview_.begin)));
    const int x1 = static_cast<int>(std::lround(x_of(preview_.end)));
    const int lane = drag_ == Drag::create ? 0 : lane_.at(ix(selected_));
    const QRect r(x0, 3 + lane * kLane, std::max(2, x1 - x0), kLane - 3);
    QColor fill = drag_ == Drag::create ? QColor(230, 230, 230) : colour_of(preview_.name);
    fill.setAlpha(200);
    draw_bar(r, fill,
             drag_ == Drag::create ? tr("new label: %1 frames").arg(preview_.end - preview_.begin)
                                   : QString::fromStdString(preview_.name),
             true);
  }
  if (labels_.empty() && drag_ == Drag::none) {
    p.setPen(QColor(130, 134, 142));
    p.drawText(rect(), Qt::AlignCenter,
               editable_ ? tr("No labels: drag over this track to label an action")
                         : tr("No labels (open the take in a project to label it)"));
  }
  if (cursor_ >= 0) {
    const double x = x_of(cursor_);
    p.setPen(QPen(QColor(235, 80, 70), 2));
    p.drawLine(QPointF(x, 0), QPointF(x, height()));
  }
}

void LabelTrack::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || frames_ == 0) return;
  press_at_ = e->position().toPoint();
  press_frame_ = frame_at(e->position().x());
  // With Shift a drag always makes a new label, even one starting over another.
  const Hit h = editable_ && !(e->modifiers() & Qt::ShiftModifier) ? hit(press_at_) : Hit{};
  if (h.label >= 0) {
    selected_ = h.label;
    preview_ = labels_[ix(h.label)];
  } else {
    preview_ = {{}, press_frame_, press_frame_};
  }
  drag_ = h.label >= 0 ? h.drag : Drag::create;
  update();
}

void LabelTrack::mouseMoveEvent(QMouseEvent* e) {
  const QPoint at = e->position().toPoint();
  if (drag_ == Drag::none) {  // hovering: tell what a press would do
    const Hit h = editable_ ? hit(at) : Hit{};
    setCursor(h.drag == Drag::begin || h.drag == Drag::end ? Qt::SizeHorCursor
              : h.drag == Drag::move                       ? Qt::OpenHandCursor
                                                           : Qt::ArrowCursor);
    return;
  }
  if ((at - press_at_).manhattanLength() < kDragStart) return;
  const int f = frame_at(e->position().x());
  if (drag_ == Drag::create) {
    if (!editable_) return;
    preview_ = {{}, std::min(press_frame_, f), std::max(press_frame_, f)};
  } else {
    const Label& l = labels_.at(ix(selected_));
    preview_ = l;
    if (drag_ == Drag::move) {
      const int shift = std::clamp(f - press_frame_, -l.begin, frames_ - l.end);
      preview_.begin = l.begin + shift;
      preview_.end = l.end + shift;
    } else if (drag_ == Drag::begin) {
      preview_.begin = std::clamp(f, 0, l.end - 1);
    } else {
      preview_.end = std::clamp(f, l.begin + 1, frames_);
    }
  }
  update();
}

void LabelTrack::mouseReleaseEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || drag_ == Drag::none) return;
  const Drag was = std::exchange(drag_, Drag::none);
  const bool moved = (e->position().toPoint() - press_at_).manhattanLength() >= kDragStart;
  update();
  if (!moved) {
    if (was == Drag::create) {
      selected_ = -1;
      emit frame_clicked(press_frame_);
    }
    return;
  }
  if (was == Drag::create) {
    if (preview_.end > preview_.begin) emit create_requested(preview_.begin, preview_.end);
    return;
  }
  const Label& l = labels_.at(ix(selected_));
  if (preview_.begin != l.begin || preview_.end != l.end)
    emit change_requested(selected_, preview_.begin, preview_.end);
}

void LabelTrack::mouseDoubleClickEvent(QMouseEvent* e) {
  const Hit h = editable_ ? hit(e->position().toPoint()) : Hit{};
  if (h.label < 0) return;
  drag_ = Drag::none;
  selected_ = h.label;
  update();
  emit rename_requested(h.label);
}

void LabelTrack::keyPressEvent(QKeyEvent* e) {
  if (editable_ && selected_ >= 0 && (e->key() == Qt::Key_Delete || e->key() == Qt::Key_Backspace)) {
    emit delete_requested(selected_);
    return;
  }
  if (editable_ && selected_ >= 0 && (e->key() == Qt::Key_F2 || e->key() == Qt::Key_Return)) {
    emit rename_requested(selected_);
    return;
  }
  QWidget::keyPressEvent(e);
}

void LabelTrack::contextMenuEvent(QContextMenuEvent* e) {
  const Hit h = editable_ ? hit(e->pos()) : Hit{};
  if (h.label < 0) return;
  selected_ = h.label;
  update();
  QMenu menu(this);
  const int index = h.label;
  menu.addAction(tr("Rename %1...").arg(QString::fromStdString(labels_[ix(index)].name)), this,
                 [this, index]() { emit rename_requested(index); });
  menu.addAction(tr("Delete"), this, [this, index]() { emit delete_requested(index); });
  menu.exec(e->globalPos());
}

}  // namespace mg::editor
