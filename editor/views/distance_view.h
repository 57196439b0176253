#pragma once
// The distance matrix of the last build as a heat map (log scale, viridis: dark blue is
// similar, yellow different), with the candidate transitions as markers, the take boundaries
// as lines and the take names (with seconds once zoomed into a take) along the top and left. Wheel zooms about the
// cursor, dragging pans; zoomed in to at most kFullResolution frames a side, the visible block
// is computed at full resolution from the distance engine (a few milliseconds), otherwise the
// scan's min-pooled image is shown. A threshold slider (quantile of all pairs) updates the
// candidate count at once; clicking a candidate emits candidate_activated. Beside it a legend:
// the colour bar in distance units and the histogram of all pairs' distances on the same
// scale, with the threshold marked.
#include <QImage>
#include <QWidget>
#include <memory>
#include <string>
#include <vector>

#include "core/graph/distance.h"

class QLabel;
class QSlider;

namespace mg::editor {

class DistanceCanvas : public QWidget {
  Q_OBJECT
 public:
  explicit DistanceCanvas(QWidget* parent = nullptr);
  static constexpr int kFullResolution = 600;

  /// `sorted_minima`: the distances of the scan's minima, ascending, when already made (on a
  /// worker); null: made here.
  void set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                std::vector<int> take_starts, std::shared_ptr<const std::vector<float>> sorted_minima = {});
  /// The takes' names (parallel to the take starts) and the frame rate, for the axes.
  void set_takes(std::vector<std::string> names, double rate_hz);
  void clear();
  void set_threshold(double d);
  /// The colour of distance d, and the log10 range the colours span (below and above: the
  /// end colours).
  QRgb colour(float d) const;
  double log_lo() const { return log_lo_; }
  double log_hi() const { return log_hi_; }
  const DistanceScan* scan() const { return scan_.get(); }
  /// The colour map, t in [0, 1]: viridis (perceptually uniform, readable in grey and by the
  /// colour-blind).
  static QRgb ramp(double t);
  double threshold() const { return threshold_; }
  /// Candidates (local minima at or below the threshold).
  int candidate_count() const;
  /// Visible frame range [x0, x1) x [y0, y1).
  QRectF view() const { return view_; }
  void set_view(const QRectF& frames);
  bool full_resolution() const { return full_res_; }
  /// Widget position of frame pair (i, j) (i down, j across).
  QPointF to_widget(double i, double j) const;

 signals:
  void candidate_activated(int i, int j);
  void view_changed();

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;

 private:
  void rebuild_image();
  void draw_axes(QPainter& p) const;
  std::vector<std::string> names_;
  double rate_hz_ = 0;
  std::shared_ptr<const DistanceScan> scan_;
  std::shared_ptr<const DistanceEngine> engine_;
  std::vector<int> take_starts_;
  std::shared_ptr<const std::vector<float>> sorted_minima_;  ///< distances of the scan's minima, ascending
  double threshold_ = 0;
  double log_lo_ = -6, log_hi_ = 0;
  QRectF view_;
  QImage image_;
  QRectF image_view_;  ///< frames the image covers
  bool full_res_ = false;
  QPointF press_;
  QRectF press_view_;
  bool dragging_ = false;
};

/// The colour bar of a canvas in distance units, with the histogram of every pair's distance
/// on the same scale and the threshold marked.
class DistanceLegend : public QWidget {
  Q_OBJECT
 public:
  explicit DistanceLegend(const DistanceCanvas* canvas, QWidget* parent = nullptr);
  /// The widget row where distance d lies on the bar (d outside the range: its end).
  double y_of(double d) const;
  /// The bar's horizontal extent (widget x), for reading its colours.
  int bar_left() const { return 4; }
  int bar_width() const { return 14; }
  QSize sizeHint() const override { return {118, 200}; }
  QSize minimumSizeHint() const override { return {60, 100}; }  // narrow: the histogram goes first

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  int top() const { return 18; }
  int bottom() const { return height() - 8; }
  const DistanceCanvas* canvas_;
};

/// The canvas with its legend, threshold slider and a line of text.
class DistanceView : public QWidget {
  Q_OBJECT
 public:
  explicit DistanceView(QWidget* parent = nullptr);
  DistanceCanvas* canvas() const { return canvas_; }
  DistanceLegend* legend() const { return legend_; }
  QSlider* slider() const { return slider_; }
  /// The quantile the slider stands at (fraction of all pairs).
  double quantile() const;
  void set_quantile(double q);
  void set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                std::vector<int> take_starts, std::shared_ptr<const std::vector<float>> sorted_minima = {});
  void set_takes(std::vector<std::string> names, double rate_hz) { canvas_->set_takes(std::move(names), rate_hz); }
  void clear();

 private:
  void update_text();
  DistanceCanvas* canvas_;
  DistanceLegend* legend_;
  QSlider* slider_;
  QLabel* text_;
  std::shared_ptr<const DistanceScan> scan_;
};

}  // namespace mg::editor
