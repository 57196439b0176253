#include "editor/jobs/evaluation_job.h"

namespace mg::editor {

void EvaluationJob::start(const Project& project, const EvaluationRequest& request) {
  launch<EvalResult>(
      [this, project, request]() {
        auto report = [this](std::string_view stage, double f) {
          const QString s = QString::fromUtf8(stage.data(), static_cast<qsizetype>(stage.size()));
          QMetaObject::invokeMethod(
              this, [this, s, f]() { emit progress(s, f); }, Qt::QueuedConnection);
          return !cancelled();
        };
        const Protocol p = prepare_protocol(project, parse_row_filter(request.train), parse_row_filter(request.test),
                                            request.options, report);
        report("search", 0);
        return std::make_shared<const EvalResult>(run_evaluation(p.graph, p.db, p.stream, request.options.settings,
                                                                 request.options.actions, request.options.grace_s));
      },
      tr("Evaluation cancelled"),
      [this](const std::shared_ptr<const EvalResult>& result, const QString& error) {
        if (result)
          emit finished(result);
        else
          emit failed(error);
      });
}

}  // namespace mg::editor
