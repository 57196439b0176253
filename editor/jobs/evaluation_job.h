#pragma once
// The recognition evaluation (core/eval) of the open project on a worker thread: the protocol
// (train database and graph, the test stream) and the search over it. Progress arrives as
// signals; cancel() stops it at the next check.
#include <QFuture>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>

#include "core/eval/evaluation.h"

namespace mg::editor {

struct EvaluationRequest {
  std::string train, test;  ///< row filters ("repetition=1,2,3")
  EvalOptions options;
};

class EvaluationJob : public QObject {
  Q_OBJECT
 public:
  explicit EvaluationJob(QObject* parent = nullptr);
  ~EvaluationJob() override;
  void start(const Project& project, const EvaluationRequest& request);
  void cancel() { cancel_ = true; }
  bool running() const { return running_; }

 signals:
  void progress(const QString& stage, double fraction);
  void finished(std::shared_ptr<const mg::EvalResult> result);
  void failed(const QString& message);

 private:
  std::atomic<bool> cancel_{false};
  bool running_ = false;
  QFuture<void> future_;
};

}  // namespace mg::editor
