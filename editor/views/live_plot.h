#pragma once
// The Live dock's plot: the last 5 s of each controller's signal (the three axes of what the
// search sees, per sensor site, in blue) against the database's signal at the frames being
// played (orange), one band per site, scrolling as frames come. Where the curves part, the
// avatar is not doing what the performer does. Axes rather than |a|: a slow motion turns the
// sensor without changing |a| much, and it is the turn that tells the motions apart.
#include <QStringList>
#include <QWidget>
#include <deque>
#include <vector>

#include <Eigen/Core>

namespace mg::editor {

struct LiveFrame;

class LivePlot : public QWidget {
  Q_OBJECT
 public:
  explicit LivePlot(QWidget* parent = nullptr);
  /// The sites, one band each (clears the plot).
  void set_sites(const QStringList& sites);
  /// Adds a frame (its time, and per site the input's and the database's acceleration).
  void add(const LiveFrame& frame);
  void clear();
  /// Seconds shown.
  static constexpr double kSpanS = 5.0;
  /// Points kept per site (input, database), for tests.
  std::size_t points() const { return times_.size(); }
  QSize sizeHint() const override { return {420, 34 + 60 * std::max<int>(1, static_cast<int>(sites_.size()))}; }
  QSize minimumSizeHint() const override { return {240, 80}; }

  static constexpr QRgb kInput = 0xff50c8f0, kDatabase = 0xffff9632;

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  QStringList sites_;
  std::deque<double> times_;
  std::deque<std::vector<Eigen::Vector3f>> input_, database_;  // per frame: per site
};

}  // namespace mg::editor
