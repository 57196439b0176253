#pragma once
// The rewind view of a playback's search: for the frame on the timeline, why the search did what
// it did (the rule that fired, in words, with d_min, the threshold, the rival and the streak),
// the input against what the clip shown expects (one worn site's three axes, the last seconds),
// and the candidate table (the best way into each motion, with its distance against the
// threshold and the rival), each row coloured by its cost. A click on a candidate asks to show
// its pose beside the frame shown; Export trace writes the records mgtool play --trace writes.
#include <QWidget>
#include <memory>

#include "core/database/database.h"
#include "core/graph/motion_graph.h"
#include "core/runtime/playback.h"
#include "core/runtime/search_trace.h"

class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace mg::editor {

/// The input (solid) and the database's reading at the frames shown (dashed), one site's x, y
/// and z, over the seconds before the frame on screen.
class TracePlot : public QWidget {
  Q_OBJECT
 public:
  explicit TracePlot(QWidget* parent = nullptr);
  void set_data(std::shared_ptr<const Playback> playback, std::shared_ptr<const Database> db);
  void set_site(int site);
  void set_time(int t);
  QSize sizeHint() const override { return {600, 150}; }
  static constexpr double kSeconds = 3.0;

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  std::shared_ptr<const Playback> playback_;
  std::shared_ptr<const Database> db_;
  int site_ = 0, t_ = 0;
};

class SearchTraceView : public QWidget {
  Q_OBJECT
 public:
  explicit SearchTraceView(QWidget* parent = nullptr);
  /// A playback to rewind (null: none), of `graph` built from `db`.
  void set_trace(std::shared_ptr<const Playback> playback, std::shared_ptr<const MotionGraph> graph,
                 std::shared_ptr<const Database> db, TraceSource source);
  /// Shows input frame `t` of the playback (clamped).
  void show_frame(int t);
  int frame() const { return t_; }
  QTableWidget* candidates() const { return table_; }
  QString header_text() const;
  TracePlot* plot() const { return plot_; }
  /// The colour a candidate of distance d is drawn in, against threshold `threshold`.
  static QColor cost_colour(double d, double threshold);
  /// A rule in words.
  static QString explain(SearchRule rule);
  /// Writes the trace as mgtool play --trace does; false with `error` when it could not.
  bool export_trace(const QString& path, QString* error) const;

 signals:
  /// Show the pose of database frame `candidate` beside `shown`, the frame on screen.
  void candidate_activated(int shown, int candidate);

 private:
  std::shared_ptr<const Playback> playback_;
  std::shared_ptr<const MotionGraph> graph_;
  std::shared_ptr<const Database> db_;
  TraceSource source_;
  int t_ = 0;
  QLabel* header_;
  QComboBox* site_;
  TracePlot* plot_;
  QTableWidget* table_;
  QPushButton* export_;
};

}  // namespace mg::editor
