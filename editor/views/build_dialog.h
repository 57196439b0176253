#pragma once
// Graph > Build motion graph: the build parameters, then the build itself on a worker thread
// with its stage and progress; Cancel stops it and keeps the graph that was there. The window
// stays usable meanwhile (the dialog is not modal to the application).
#include <QDialog>
#include <memory>

#include "core/graph/motion_graph.h"
#include "editor/jobs/build_graph_job.h"

class QCheckBox;
class QDoubleSpinBox;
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
  QPushButton* build_;
  QPushButton* cancel_;
};

}  // namespace mg::editor
