#pragma once
// Measured and virtual acceleration magnitude of one sensor over its take, on a common time axis
// (the measured curve shifted by the sync offset). Dragging the measured curve sideways changes
// the offset; a vertical line marks the frame shown in the viewport.
#include <QWidget>
#include <vector>

#include "core/sensors/sensor_stream.h"

namespace mg::editor {

class SignalPlot : public QWidget {
  Q_OBJECT
 public:
  explicit SignalPlot(QWidget* parent = nullptr);

  void set_signals(const SensorStream& measured, const SensorStream& reference, double offset_s, double rate_ratio);
  void clear();
  void set_offset(double offset_s);
  double offset() const { return offset_; }
  void set_cursor(double time_s);
  /// Seconds per pixel of the time axis (for dragging).
  double seconds_per_pixel() const;
  QSize sizeHint() const override { return {800, 160}; }

 signals:
  /// While dragging: the offset the user is pulling the measured curve to.
  void offset_dragged(double offset_s);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 private:
  QPointF to_pixel(double t, double v) const;
  std::vector<double> mt_, mv_, rt_, rv_;
  double offset_ = 0, ratio_ = 1, cursor_ = -1;
  double t0_ = 0, t1_ = 1, v0_ = -1, v1_ = 3;
  bool dragging_ = false;
  double drag_x_ = 0, drag_offset_ = 0;
};

}  // namespace mg::editor
