#pragma once
// The recognition evaluation (core/eval) of the open project on a worker thread: the protocol
// (train database and graph, the test stream) and the search over it. Progress arrives as
// signals; cancel() stops it at the next check.
#include <QString>
#include <memory>

#include "core/eval/evaluation.h"
#include "editor/jobs/background.h"

namespace mg::editor {

struct EvaluationRequest {
  std::string train, test;  ///< row filters ("repetition=1,2,3")
  EvalOptions options;
};

class EvaluationJob : public BackgroundJob {
  Q_OBJECT
 public:
  using BackgroundJob::BackgroundJob;
  /// Ignored while running.
  void start(const Project& project, const EvaluationRequest& request);

 signals:
  void progress(const QString& stage, double fraction);
  void finished(std::shared_ptr<const mg::EvalResult> result);
  void failed(const QString& message);
};

}  // namespace mg::editor
