#include "editor/views/signal_plot.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>

namespace mg::editor {
namespace {
constexpr int kLeft = 40, kRight = 10, kTop = 18, kBottom = 22;
}

SignalPlot::SignalPlot(QWidget* parent) : QWidget(parent) {
  setMinimumHeight(120);
  setMouseTracking(false);
  setCursor(Qt::SizeHorCursor);
  setToolTip(tr("Drag sideways to move the measured signal (changes the sync offset; Ctrl+Z undoes)"));
}

void SignalPlot::set_signals(const SensorStream& measured, const SensorStream& reference, double offset_s,
                             double rate_ratio) {
  mt_ = measured.times_s;
  rt_ = reference.times_s;
  mv_.clear();
  rv_.clear();
  for (const auto& a : measured.acc_g) mv_.push_back(a.norm());
  for (const auto& a : reference.acc_g) rv_.push_back(a.norm());
  offset_ = offset_s;
  ratio_ = rate_ratio;
  t0_ = rt_.empty() ? 0 : rt_.front();
  t1_ = rt_.empty() ? 1 : std::max(rt_.back(), t0_ + 0.1);
  double hi = 2.0;
  for (double v : mv_) hi = std::max(hi, v);
  for (double v : rv_) hi = std::max(hi, v);
  v0_ = 0;
  v1_ = std::min(hi * 1.05, 8.0);
  update();
}

void SignalPlot::clear() {
  mt_.clear();
  mv_.clear();
  rt_.clear();
  rv_.clear();
  update();
}

void SignalPlot::set_offset(double offset_s) {
  offset_ = offset_s;
  update();
}

void SignalPlot::set_cursor(double time_s) {
  cursor_ = time_s;
  update();
}

double SignalPlot::seconds_per_pixel() const { return (t1_ - t0_) / std::max(1, width() - kLeft - kRight); }

QPointF SignalPlot::to_pixel(double t, double v) const {
  const double w = width() - kLeft - kRight, h = height() - kTop - kBottom;
  return {kLeft + (t - t0_) / (t1_ - t0_) * w, kTop + (1.0 - (v - v0_) / (v1_ - v0_)) * h};
}

void SignalPlot::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), QColor(30, 32, 38));
  const QRectF area(kLeft, kTop, width() - kLeft - kRight, height() - kTop - kBottom);
  p.setPen(QColor(70, 74, 82));
  p.drawRect(area);
  for (double g = 1; g < v1_; g += 1) {
    const QPointF a = to_pixel(t0_, g), b = to_pixel(t1_, g);
    p.drawLine(a, b);
    p.drawText(QPointF(4, a.y() + 4), QStringLiteral("%1 g").arg(g));
  }
  auto curve = [&](const std::vector<double>& t, const std::vector<double>& v, double scale, double shift,
                   const QColor& c) {
    if (t.empty()) return;
    QPainterPath path;
    for (std::size_t i = 0; i < t.size(); ++i) {
      const QPointF q = to_pixel(scale * t[i] + shift, v[i]);
      if (i == 0)
        path.moveTo(q);
      else
        path.lineTo(q);
    }
    p.setPen(QPen(c, 1.4));
    p.drawPath(path);
  };
  p.setClipRect(area);
  curve(rt_, rv_, 1.0, 0.0, QColor(255, 150, 50));
  curve(mt_, mv_, ratio_, offset_, QColor(80, 200, 240));
  if (cursor_ >= t0_ && cursor_ <= t1_) {
    p.setPen(QPen(QColor(230, 230, 230), 1, Qt::DashLine));
    p.drawLine(to_pixel(cursor_, v0_), to_pixel(cursor_, v1_));
  }
  p.setClipping(false);
  p.setPen(QColor(200, 200, 200));
  p.drawText(QPointF(kLeft + 4, 13),
             tr("measured |a| (blue, offset %1 s)   virtual |a| (orange)").arg(offset_, 0, 'f', 3));
  p.drawText(QPointF(kLeft, height() - 6), QStringLiteral("%1 s").arg(t0_, 0, 'f', 1));
  p.drawText(QPointF(width() - kRight - 40, height() - 6), QStringLiteral("%1 s").arg(t1_, 0, 'f', 1));
}

void SignalPlot::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || mt_.empty()) return;
  dragging_ = true;
  drag_x_ = e->position().x();
  drag_offset_ = offset_;
}

void SignalPlot::mouseMoveEvent(QMouseEvent* e) {
  if (!dragging_) return;
  const double o = drag_offset_ + (e->position().x() - drag_x_) * seconds_per_pixel();
  if (o != offset_) {
    offset_ = o;
    update();
    emit offset_dragged(o);
  }
}

void SignalPlot::mouseReleaseEvent(QMouseEvent*) { dragging_ = false; }

}  // namespace mg::editor
