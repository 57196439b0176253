#include "editor/jobs/evaluation_job.h"

#include "editor/jobs/background.h"

namespace mg::editor {

EvaluationJob::EvaluationJob(QObject* parent) : QObject(parent) {}

EvaluationJob::~EvaluationJob() {
  cancel_ = true;
  future_.waitForFinished();
}

void EvaluationJob::start(const Project& project, const EvaluationRequest& request) {
  if (running_) return;
  running_ = true;
  cancel_ = false;
  future_ = run_in_background<EvalResult>(
      this,
      [this, project, request]() {
        auto report = [this](std::string_view stage, double f) {
          const QString s = QString::fromUtf8(stage.data(), static_cast<qsizetype>(stage.size()));
          QMetaObject::invokeMethod(this, [this, s, f]() { emit progress(s, f); }, Qt::QueuedConnection);
          return !cancel_;
        };
        const Protocol p = prepare_protocol(project, parse_row_filter(request.train), parse_row_filter(request.test), request.options, report);
        report("search", 0);
        return std::make_shared<const EvalResult>(run_evaluation(p.graph, p.db, p.stream, request.options.mode, request.options.actions,
                                                                 request.options.grace_s, nullptr, request.options.settings));
      },
      tr("Evaluation cancelled"),
      [this](std::shared_ptr<const EvalResult> result, QString error) {
        running_ = false;
        if (result) emit finished(result);
        else emit failed(error);
      });
}

}  // namespace mg::editor
