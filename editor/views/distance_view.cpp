#include "editor/views/distance_view.h"

#include <QHBoxLayout>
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

constexpr QRgb kNoWindow = 0xff2a2b30;
// Candidates and the threshold: a red that no colour of the map comes near.
constexpr QRgb kCandidate = 0xffff4060;

// Quantile slider: 0..1000 maps to 0.1 % .. 20 % of pairs, logarithmically.
double slider_to_quantile(int v) { return 0.001 * std::pow(200.0, v / 1000.0); }
int quantile_to_slider(double q) {
  return static_cast<int>(std::lround(1000 * std::log(std::max(q, 0.001) / 0.001) / std::log(200.0)));
}

}  // namespace

QRgb DistanceCanvas::ramp(double t) {
  // Viridis at eleven even steps (matplotlib's colour map, as published by van der Walt and
  // Smith), linearly between them.
  static const int stops[][3] = {{68, 1, 84},    {72, 36, 117},  {65, 68, 135},  {53, 95, 141},
                                 {42, 120, 142}, {33, 145, 140}, {34, 168, 132}, {68, 191, 112},
                                 {122, 209, 81}, {189, 223, 38}, {253, 231, 37}};
  constexpr int last = 10;
  t = std::clamp(t, 0.0, 1.0) * last;
  const int a = std::min(last - 1, static_cast<int>(t));
  const double u = t - a;
  auto mix = [&](int c) { return static_cast<int>(std::lround(stops[a][c] + u * (stops[a + 1][c] - stops[a][c]))); };
  return qRgb(mix(0), mix(1), mix(2));
}

DistanceCanvas::DistanceCanvas(QWidget* parent) : QWidget(parent) {
  setMinimumSize(100, 100);
  setMouseTracking(false);
}

void DistanceCanvas::clear() {
  scan_.reset();
  engine_.reset();
  sorted_minima_.reset();
  image_ = QImage();
  update();
}

void DistanceCanvas::set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                              std::vector<int> take_starts, std::shared_ptr<const std::vector<float>> sorted_minima) {
  scan_ = std::move(scan);
  engine_ = std::move(engine);
  take_starts_ = std::move(take_starts);
  sorted_minima_ = std::move(sorted_minima);
  if (!scan_) return clear();
  if (!sorted_minima_) sorted_minima_ = std::make_shared<const std::vector<float>>(scan_->sorted_minimum_distances());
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
  if (!sorted_minima_) return 0;
  return static_cast<int>(
      std::upper_bound(sorted_minima_->begin(), sorted_minima_->end(), static_cast<float>(threshold_)) -
      sorted_minima_->begin());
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

void DistanceCanvas::set_takes(std::vector<std::string> names, double rate_hz) {
  names_ = std::move(names);
  rate_hz_ = rate_hz;
  update();
}

void DistanceCanvas::draw_axes(QPainter& p) const {
  if (names_.size() != take_starts_.size() || !scan_) return;
  // A band along the top (takes across, j) and one down the left (takes down, i).
  const int band = p.fontMetrics().height() + 4;
  p.fillRect(QRectF(0, 0, width(), band), QColor(20, 20, 24, 170));
  p.fillRect(QRectF(0, band, band, height() - band), QColor(20, 20, 24, 170));
  p.setPen(QColor(235, 235, 235));
  const int n = scan_->frames;
  for (std::size_t t = 0; t < take_starts_.size(); ++t) {
    const int b = take_starts_[t], e = t + 1 < take_starts_.size() ? take_starts_[t + 1] : n;
    const double x0 = std::max(0.0, to_widget(0, b).x()), x1 = std::min<double>(width(), to_widget(0, e).x());
    const double y0 = std::max<double>(band, to_widget(b, 0).y()), y1 = std::min<double>(height(), to_widget(e, 0).y());
    const QString name = QString::fromStdString(names_[t]);
    if (x1 - x0 > 24) {
      const QRectF r(x0 + 3, 0, x1 - x0 - 6, band);
      p.drawText(r, Qt::AlignLeft | Qt::AlignVCenter,
                 p.fontMetrics().elidedText(name, Qt::ElideMiddle, static_cast<int>(r.width())));
    }
    if (y1 - y0 > 24) {
      p.save();
      p.translate(0, y1);
      p.rotate(-90);
      const QRectF r(3, 0, y1 - y0 - 6, band);
      p.drawText(r, Qt::AlignLeft | Qt::AlignVCenter,
                 p.fontMetrics().elidedText(name, Qt::ElideMiddle, static_cast<int>(r.width())));
      p.restore();
    }
  }
  // Seconds into the take, once a take spans most of the view across: ticks under the band.
  if (rate_hz_ <= 0) return;
  const double seconds = view_.width() / rate_hz_;
  const double step = seconds > 60 ? 10 : seconds > 20 ? 5 : seconds > 8 ? 2 : seconds > 3 ? 1 : 0.5;
  for (std::size_t t = 0; t < take_starts_.size(); ++t) {
    const int b = take_starts_[t], e = t + 1 < take_starts_.size() ? take_starts_[t + 1] : n;
    if ((e - b) < view_.width() * 0.3 || e < view_.left() || b > view_.right()) continue;
    for (double s = 0; b + s * rate_hz_ < e; s += step) {
      const double x = to_widget(0, b + s * rate_hz_).x();
      if (x < 0 || x > width()) continue;
      p.drawLine(QPointF(x, band), QPointF(x, band + 4));
      p.drawText(QPointF(x + 2, band + 4 + p.fontMetrics().ascent()), QStringLiteral("%1 s").arg(s, 0, 'g', 3));
    }
  }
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
  // Rings where frames are a few pixels wide; zoomed out, dots that leave the matrix readable.
  const double per_frame = width() / std::max(1.0, view_.width());
  const double radius = std::clamp(per_frame * 2, 1.0, 3.5);
  p.setPen(QPen(QColor(kCandidate), radius < 2 ? 1.0 : 1.5));
  p.setBrush(Qt::NoBrush);
  int drawn = 0;
  for (const auto& m : scan_->minima) {
    if (m.distance > threshold_) continue;
    for (const auto& [i, j] : {std::pair{m.i, m.j}, std::pair{m.j, m.i}}) {
      if (!view_.contains(QPointF(j, i))) continue;
      p.drawEllipse(to_widget(i, j), radius, radius);
      if (++drawn > 20000) break;  // enough to see; zoom in for the rest
    }
    if (drawn > 20000) break;
  }
  draw_axes(p);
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
  legend_ = new DistanceLegend(canvas_, this);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, 1000);
  slider_->setValue(quantile_to_slider(0.05));
  slider_->setToolTip(tr("Candidate threshold, as the fraction of all frame pairs below it"));
  text_ = new QLabel(this);
  auto* row = new QHBoxLayout();
  row->setContentsMargins(0, 0, 0, 0);
  row->addWidget(canvas_, 1);
  row->addWidget(legend_);
  layout->addLayout(row, 1);
  layout->addWidget(slider_);
  layout->addWidget(text_);
  connect(slider_, &QSlider::valueChanged, this, [this]() {
    update_text();
    legend_->update();
  });
  update_text();
}

double DistanceView::quantile() const { return slider_to_quantile(slider_->value()); }

void DistanceView::set_quantile(double q) { slider_->setValue(quantile_to_slider(q)); }

void DistanceView::set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                            std::vector<int> take_starts, std::shared_ptr<const std::vector<float>> sorted_minima) {
  scan_ = scan;
  canvas_->set_data(std::move(scan), std::move(engine), std::move(take_starts), std::move(sorted_minima));
  update_text();
  legend_->update();
}

void DistanceView::clear() {
  scan_.reset();
  canvas_->clear();
  update_text();
  legend_->update();
}

DistanceLegend::DistanceLegend(const DistanceCanvas* canvas, QWidget* parent) : QWidget(parent), canvas_(canvas) {
  setToolTip(
      tr("Distance D of the windows at each pair of frames: the colour bar (log scale), the number of frame "
         "pairs at each distance (grey bars), and the candidate threshold (red, as the candidates)"));
}

double DistanceLegend::y_of(double d) const {
  const double l = std::log10(std::max(1e-12, d));
  const double t = std::clamp((l - canvas_->log_lo()) / (canvas_->log_hi() - canvas_->log_lo()), 0.0, 1.0);
  return bottom() - t * (bottom() - top());  // similar at the bottom
}

void DistanceLegend::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  const DistanceScan* scan = canvas_->scan();
  if (!scan) return;
  p.setPen(palette().windowText().color());
  p.drawText(QRectF(0, 0, width(), top()), Qt::AlignLeft | Qt::AlignVCenter, tr("D (log)"));
  // The bar: one line of colour per pixel row.
  for (int y = top(); y <= bottom(); ++y) {
    const double t = static_cast<double>(bottom() - y) / std::max(1, bottom() - top());
    p.setPen(QColor(DistanceCanvas::ramp(t)));
    p.drawLine(bar_left(), y, bar_left() + bar_width() - 1, y);
  }
  // The histogram: pairs per band of rows, as grey bars right of the ticks.
  const int h0 = bar_left() + bar_width() + 52, hw = width() - h0 - 2;
  const int bands = std::max(1, (bottom() - top()) / 3);
  std::vector<double> share(static_cast<std::size_t>(bands));
  double most = 0;
  const double span = canvas_->log_hi() - canvas_->log_lo();
  for (int b = 0; b < bands; ++b) {
    const double lo = std::pow(10.0, canvas_->log_lo() + span * b / bands);
    const double hi = std::pow(10.0, canvas_->log_lo() + span * (b + 1) / bands);
    share[ix(b)] = scan->histogram.fraction_below(hi) - scan->histogram.fraction_below(lo);
    most = std::max(most, share[ix(b)]);
  }
  if (most > 0 && hw > 4)
    for (int b = 0; b < bands; ++b) {
      const double y1 = bottom() - static_cast<double>(b) / bands * (bottom() - top());
      const double y0 = bottom() - static_cast<double>(b + 1) / bands * (bottom() - top());
      p.fillRect(QRectF(h0, y0, hw * share[ix(b)] / most, std::max(1.0, y1 - y0 - 0.5)), QColor(150, 150, 150));
    }
  // Ticks at the decades (and halves of them when few fit), in distance units.
  p.setPen(palette().windowText().color());
  const int first = static_cast<int>(std::ceil(canvas_->log_lo())),
            last = static_cast<int>(std::floor(canvas_->log_hi()));
  for (int e = first; e <= last; ++e) {
    const double y = y_of(std::pow(10.0, e));
    p.drawLine(QPointF(bar_left() + bar_width(), y), QPointF(bar_left() + bar_width() + 4, y));
    p.drawText(QRectF(bar_left() + bar_width() + 6, y - 8, 46, 16), Qt::AlignLeft | Qt::AlignVCenter,
               QStringLiteral("1e%1").arg(e));
  }
  // The threshold across the bar and the histogram.
  const double y = y_of(canvas_->threshold());
  p.setPen(QPen(QColor(kCandidate), 2));
  p.drawLine(QPointF(bar_left() - 2, y), QPointF(width() - 1, y));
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
