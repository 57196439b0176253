#pragma once
// The Evaluation dock's controller: it owns the report view and the evaluation job, fills the
// view from what the project stores (its evaluation setup and search settings), and on Run
// stores what the view holds in the project (undoable) and evaluates with the project's own
// database parameters and its graph's build parameters.
#include <QObject>

namespace mg::editor {

class Document;
class EvaluationJob;
class EvaluationView;

class EvaluationController : public QObject {
  Q_OBJECT
 public:
  /// The view is made with `view_parent` as its parent (the main window, which docks it).
  EvaluationController(Document* doc, QWidget* view_parent);
  EvaluationView* view() const { return view_; }
  EvaluationJob* job() const { return job_; }

 private:
  void fill_from_project();
  void run();

  Document* doc_;
  EvaluationView* view_;
  EvaluationJob* job_;
};

}  // namespace mg::editor
