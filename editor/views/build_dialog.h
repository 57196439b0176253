#pragma once
// Graph > Build motion graph: the build parameters, then the build itself on a worker thread
// with its stage and progress; Cancel stops it and keeps the graph that was there. The window
// stays usable meanwhile (the dialog is not modal to the application).
#include <QDialog>
#include <QElapsedTimer>
#include <QTimer>
#include <memory>
#include <vector>

#include "core/graph/motion_graph.h"
#include "editor/jobs/build_graph_job.h"
#include "editor/jobs/build_progress.h"

class QCheckBox;
class QDoubleSpinBox;
class QGridLayout;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace mg::editor {

class Document;

class BuildDialog : public QDialog {
  Q_OBJECT
 public:
  BuildDialog(Document* doc, QWidget* parent = nullptr);

  /// Parameters from the fields (default poses: those of the current graph, if any).
  GraphParams params() const;
  void set_quantile(double q);
  /// Starts the build (the Build button does this).
  void start();
  BuildGraphJob* job() const { return job_; }
  QPushButton* cancel_button() const { return cancel_; }
  QProgressBar* progress_bar() const { return bar_; }
  /// The stages of the last build as shown (each stage's state and times).
  const BuildProgress& stages() const { return stages_; }
  /// The text of a stage's row (its title, then what it shows: waiting, a fraction and the time
  /// left, or the time it took).
  QString stage_text(int stage) const;

 signals:
  void built();

 private:
  Document* doc_;
  BuildGraphJob* job_;
  QSpinBox* window_;
  QDoubleSpinBox* quantile_;
  QDoubleSpinBox* absolute_;
  QCheckBox* use_absolute_;
  QCheckBox* per_label_;
  QCheckBox* keep_poses_;
  QProgressBar* bar_;
  QLabel* stage_;
  QGridLayout* stage_rows_;
  std::vector<std::pair<QLabel*, QLabel*>> stage_labels_;  ///< per stage: its title, its state
  BuildProgress stages_;
  QElapsedTimer clock_;
  QTimer tick_;  ///< brings the running stage's time up while it reports nothing
  void show_stages();
  QPushButton* build_;
  QPushButton* cancel_;
};

}  // namespace mg::editor
