#pragma once
// The distance matrix of the last build as a heat map (log scale; dark is similar), with the
// candidate transitions as markers and the take boundaries as lines. Wheel zooms about the
// cursor, dragging pans; zoomed in to at most kFullResolution frames a side, the visible block
// is computed at full resolution from the distance engine (a few milliseconds), otherwise the
// scan's min-pooled image is shown. A threshold slider (quantile of all pairs) updates the
// candidate count at once; clicking a candidate emits candidate_activated.
#include <QImage>
#include <QWidget>
#include <memory>

#include "core/graph/distance.h"

class QLabel;
class QSlider;

namespace mg::editor {

class DistanceCanvas : public QWidget {
  Q_OBJECT
 public:
  explicit DistanceCanvas(QWidget* parent = nullptr);
  static constexpr int kFullResolution = 600;

  void set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                std::vector<int> take_starts);
  void clear();
  void set_threshold(double d);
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
  QRgb colour(float d) const;
  std::shared_ptr<const DistanceScan> scan_;
  std::shared_ptr<const DistanceEngine> engine_;
  std::vector<int> take_starts_;
  std::vector<float> sorted_minima_;  ///< distances of the scan's minima, ascending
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

/// The canvas with its threshold slider and a line of text.
class DistanceView : public QWidget {
  Q_OBJECT
 public:
  explicit DistanceView(QWidget* parent = nullptr);
  DistanceCanvas* canvas() const { return canvas_; }
  QSlider* slider() const { return slider_; }
  /// The quantile the slider stands at (fraction of all pairs).
  double quantile() const;
  void set_quantile(double q);
  void set_data(std::shared_ptr<const DistanceScan> scan, std::shared_ptr<const DistanceEngine> engine,
                std::vector<int> take_starts);
  void clear();

 private:
  void update_text();
  DistanceCanvas* canvas_;
  QSlider* slider_;
  QLabel* text_;
  std::shared_ptr<const DistanceScan> scan_;
};

}  // namespace mg::editor
