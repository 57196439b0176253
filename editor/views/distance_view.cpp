#include "editor/views/distance_view.h"

#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QSlider>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "core/base/index.h"

namespace mg::editor {
namespace {

// Dark (similar) to light (different): deep blue, violet, orange, pale yellow.
QRgb ramp(double t) {
  static const double stops[][3] = {{10, 20, 60}, {90, 40, 140}, {220, 90, 60}, {250, 200, 80}, {255, 250, 220}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int a = std::min(3, static_cast<int>(t));
  const double u = t - a;
  auto mix = [&](int c) { return static_cast<int>(stops[a][c] + u * (stops[a + 1][c] - stops[a][c])); };
  return qRgb(mix(0), mix(1), mix(2));
}

constexpr QRgb kNoWindow = 0xff2a2b30;

// Quantile slider: 0..1000 maps to 0.1 % .. 20 % of pairs, logarithmically.
double slider_to_quantile(int v) { return 0.001 * std::pow(200.0, v / 1000.0); }
int quantile_to_slider(double q) {
  return static_cast<int>(std::lround(1000 * std::log(std::max(q, 0.001) / 0.001) / std::log(200.0)));
}

}  // namespace

DistanceCanvas::DistanceCanvas(QWidget* parent) : QWidget(parent) {
  setMinimumSize(120, 120);
  setMouseTracking(false);
}

void DistanceCanvas::clear() {
  scan_.reset();
  engine_.reset();
  sorted_minima_.clear();
  image_ = QImage();
  update();
}

void DistanceCanvas::set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                              std::vector<int> take_starts) {
  scan_ = std::move(scan);
  engine_ = std::move(engine);
  take_starts_ = std::move(take_starts);
  sorted_minima_.clear();
  if (!scan_) return clear();
  for (const auto& m : scan_->minima) sorted_minima_.push_back(m.distance);
  std::sort(sorted_minima_.begin(), sorted_minima_.end());
  const double lo = std::max(1e-12, scan_->histogram.quantile(0.001)),
               hi = std::max(lo * 10, scan_->histogram.quantile(0.9));
  log_lo_ = std::log10(lo);
  log_hi_ = std::log10(hi);
  view_ = QRectF(0, 0, scan_->frames, scan_->frames);
  rebuild_image();
}

void DistanceCanvas::set_threshold(double d) {
  threshold_ = d;
  update();
}

int DistanceCanvas::candidate_count() const {
  return static_cast<int>(
      std::upper_bound(sorted_minima_.begin(), sorted_minima_.end(), static_cast<float>(threshold_)) -
      sorted_minima_.begin());
}

void DistanceCanvas::set_view(const QRectF& frames) {
  if (!scan_) return;
  const double n = scan_->frames;
  const double w = std::clamp(frames.width(), 20.0, n), h = std::clamp(frames.height(), 20.0, n);
  const double x = std::clamp(frames.x(), 0.0, n - w), y = std::clamp(frames.y(), 0.0, n - h);
  view_ = QRectF(x, y, w, h);
  rebuild_image();
  emit view_changed();
}

QPointF DistanceCanvas::to_widget(double i, double j) const {
  return {(j - view_.x()) / view_.width() * width(), (i - view_.y()) / view_.height() * height()};
}

QRgb DistanceCanvas::colour(float d) const {
  if (!std::isfinite(d)) return kNoWindow;
  const double l = std::log10(std::max(1e-12, static_cast<double>(d)));
  return ramp((l - log_lo_) / (log_hi_ - log_lo_));
}

void DistanceCanvas::rebuild_image() {
  if (!scan_) return;
  const int n = scan_->frames;
  const int j0 = std::max(0, static_cast<int>(std::floor(view_.left()))),
            j1 = std::min(n, static_cast<int>(std::ceil(view_.right())));
  const int i0 = std::max(0, static_cast<int>(std::floor(view_.top()))),
            i1 = std::min(n, static_cast<int>(std::ceil(view_.bottom())));
  full_res_ = engine_ && j1 - j0 <= kFullResolution && i1 - i0 <= kFullResolution;
  if (full_res_) {
    const auto block = engine_->block(i0, i1, j0, j1);
    image_ = QImage(j1 - j0, i1 - i0, QImage::Format_RGB32);
    for (int r = 0; r < i1 - i0; ++r) {
      auto* line = reinterpret_cast<QRgb*>(image_.scanLine(r));
      for (int c = 0; c < j1 - j0; ++c) line[c] = colour(block[ix(r) * (j1 - j0) + c]);
    }
    image_view_ = QRectF(j0, i0, j1 - j0, i1 - i0);
  } else {
    const int s = scan_->image_size;
    const auto px = [&](double f) { return std::clamp(static_cast<int>(f * s / n), 0, s); };
    const int p0 = px(j0), p1 = std::max(p0 + 1, std::min(s, px(j1) + 1));
    const int q0 = px(i0), q1 = std::max(q0 + 1, std::min(s, px(i1) + 1));
    image_ = QImage(p1 - p0, q1 - q0, QImage::Format_RGB32);
    for (int r = q0; r < q1; ++r) {
      auto* line = reinterpret_cast<QRgb*>(image_.scanLine(r - q0));
      for (int c = p0; c < p1; ++c) line[c - p0] = colour(scan_->image[ix(r) * s + c]);
    }
    const double f = static_cast<double>(n) / s;
    image_view_ = QRectF(p0 * f, q0 * f, (p1 - p0) * f, (q1 - q0) * f);
  }
  update();
}

void DistanceCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(kNoWindow));
  if (!scan_) {
    p.setPen(Qt::lightGray);
    p.drawText(rect(), Qt::AlignCenter, tr("Build the motion graph to see its distance matrix"));
    return;
  }
  const QPointF a = to_widget(image_view_.top(), image_view_.left()),
                b = to_widget(image_view_.bottom(), image_view_.right());
  p.drawImage(QRectF(a, b), image_);
  // Take boundaries.
  p.setPen(QPen(QColor(255, 255, 255, 90), 1));
  for (int s : take_starts_) {
    if (s <= 0) continue;
    const QPointF h = to_widget(s, 0), v = to_widget(0, s);
    p.drawLine(QPointF(0, h.y()), QPointF(width(), h.y()));
    p.drawLine(QPointF(v.x(), 0), QPointF(v.x(), height()));
  }
  // Candidates at and below the threshold, both halves of the symmetric matrix.
  p.setRenderHint(QPainter::Antialiasing);
  p.setPen(QPen(QColor(80, 255, 160), 1.5));
  p.setBrush(Qt::NoBrush);
  int drawn = 0;
  for (const auto& m : scan_->minima) {
    if (m.distance > threshold_) continue;
    for (const auto& [i, j] : {std::pair{m.i, m.j}, std::pair{m.j, m.i}}) {
      if (!view_.contains(QPointF(j, i))) continue;
      p.drawEllipse(to_widget(i, j), 3.5, 3.5);
      if (++drawn > 20000) return;  // enough to see; zoom in for the rest
    }
  }
}

void DistanceCanvas::wheelEvent(QWheelEvent* e) {
  if (!scan_) return;
  const double factor = std::pow(1.25, -e->angleDelta().y() / 120.0);
  const QPointF pos = e->position();
  const double fj = view_.x() + pos.x() / width() * view_.width(), fi = view_.y() + pos.y() / height() * view_.height();
  const double w = view_.width() * factor, h = view_.height() * factor;
  set_view(QRectF(fj - (fj - view_.x()) * factor, fi - (fi - view_.y()) * factor, w, h));
  e->accept();
}

void DistanceCanvas::mousePressEvent(QMouseEvent* e) {
  press_ = e->position();
  press_view_ = view_;
  dragging_ = false;
}

void DistanceCanvas::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton) || !scan_) return;
  const QPointF d = e->position() - press_;
  if (!dragging_ && std::hypot(d.x(), d.y()) < 4) return;
  dragging_ = true;
  set_view(press_view_.translated(-d.x() / width() * press_view_.width(), -d.y() / height() * press_view_.height()));
}

void DistanceCanvas::mouseReleaseEvent(QMouseEvent* e) {
  if (dragging_ || !scan_) return;
  // A click: the nearest candidate marker within 8 pixels.
  double best = 8.0;
  int bi = -1, bj = -1;
  for (const auto& m : scan_->minima) {
    if (m.distance > threshold_) continue;
    for (const auto& [i, j] : {std::pair{m.i, m.j}, std::pair{m.j, m.i}}) {
      const QPointF w = to_widget(i, j);
      const double d = std::hypot(w.x() - e->position().x(), w.y() - e->position().y());
      if (d < best) best = d, bi = m.i, bj = m.j;
    }
  }
  if (bi >= 0) emit candidate_activated(bi, bj);
}

DistanceView::DistanceView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  canvas_ = new DistanceCanvas(this);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, 1000);
  slider_->setValue(quantile_to_slider(0.05));
  slider_->setToolTip(tr("Candidate threshold, as the fraction of all frame pairs below it"));
  text_ = new QLabel(this);
  layout->addWidget(canvas_, 1);
  layout->addWidget(slider_);
  layout->addWidget(text_);
  connect(slider_, &QSlider::valueChanged, this, [this]() { update_text(); });
  update_text();
}

double DistanceView::quantile() const { return slider_to_quantile(slider_->value()); }

void DistanceView::set_quantile(double q) { slider_->setValue(quantile_to_slider(q)); }

void DistanceView::set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                            std::vector<int> take_starts) {
  scan_ = scan;
  canvas_->set_data(std::move(scan), std::move(engine), std::move(take_starts));
  update_text();
}

void DistanceView::clear() {
  scan_.reset();
  canvas_->clear();
  update_text();
}

void DistanceView::update_text() {
  if (!scan_) {
    text_->setText(tr("No distances yet"));
    return;
  }
  const double q = quantile();
  canvas_->set_threshold(scan_->histogram.quantile(q));
  text_->setText(tr("%1 candidates at D <= %2 (%3 % of %4 pairs)")
                     .arg(canvas_->candidate_count())
                     .arg(canvas_->threshold(), 0, 'g', 4)
                     .arg(100 * q, 0, 'g', 3)
                     .arg(static_cast<qulonglong>(scan_->histogram.total)));
}

}  // namespace mg::editor
