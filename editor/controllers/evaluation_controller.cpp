#include "editor/controllers/evaluation_controller.h"

#include <QUndoStack>
#include <algorithm>

#include "core/eval/evaluation.h"
#include "editor/document/document.h"
#include "editor/jobs/evaluation_job.h"
#include "editor/views/evaluation_view.h"

namespace mg::editor {

EvaluationController::EvaluationController(Document* doc, QWidget* view_parent)
    : QObject(view_parent), doc_(doc), view_(new EvaluationView(view_parent)), job_(new EvaluationJob(this)) {
  connect(view_, &EvaluationView::run_requested, this, &EvaluationController::run);
  connect(view_, &EvaluationView::cancel_requested, job_, &EvaluationJob::cancel);
  connect(job_, &EvaluationJob::progress, view_,
          [this](const QString& stage, double f) { view_->set_busy(true, stage, f); });
  connect(job_, &EvaluationJob::failed, view_, [this](const QString& m) {
    view_->set_busy(false);
    view_->show_error(m);
  });
  connect(job_, &EvaluationJob::finished, view_, [this](std::shared_ptr<const EvalResult> r) {
    view_->set_busy(false);
    view_->show_result(std::move(r));
  });
  connect(doc_, &Document::project_opened, this, &EvaluationController::fill_from_project);
  connect(doc_, &Document::settings_changed, this, &EvaluationController::fill_from_project);
}

void EvaluationController::fill_from_project() {
  const Project& p = doc_->project();
  EvaluationSetup setup = p.evaluation;
  if (setup.actions.empty())  // a project never evaluated: every label it has is an action
    for (const auto& t : p.takes)
      for (const auto& l : t.labels)
        if (std::find(setup.actions.begin(), setup.actions.end(), l.name) == setup.actions.end())
          setup.actions.push_back(l.name);
  view_->set_setup(setup, p.search);
}

void EvaluationController::run() {
  if (job_->running()) return;
  SearchSettings search;
  QString error;
  if (!view_->search_settings(&search, &error, doc_->project().search)) {
    view_->show_error(error);
    return;
  }
  // What is run is what the project stores from now on (one undo step for both).
  const EvaluationSetup setup = view_->setup();
  const bool new_setup = !(setup == doc_->project().evaluation), new_search = !(search == doc_->project().search);
  if (new_setup && new_search) doc_->undo_stack()->beginMacro(tr("Change evaluation settings"));
  doc_->set_evaluation(setup);
  doc_->set_search_settings(search);
  if (new_setup && new_search) doc_->undo_stack()->endMacro();
  EvaluationRequest r;
  r.train = doc_->project().evaluation.train;
  r.test = doc_->project().evaluation.test;
  r.options = evaluation_options(doc_->project(), doc_->graph().get());
  view_->set_busy(true, tr("import"), 0);
  job_->start(doc_->project(), r);
}

}  // namespace mg::editor
