#pragma once
// Plays a recorded sensor take through the graph on a worker thread: loads the take, turns its
// sensors into live input at the database rate, runs the chosen search mode and synthesizes the
// motion (play_stream). The result arrives on the GUI thread; cancel() stops it.
#include <QFuture>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>

#include "core/database/project.h"
#include "core/runtime/playback.h"

namespace mg::editor {

class PlaybackJob : public QObject {
  Q_OBJECT
 public:
  explicit PlaybackJob(QObject* parent = nullptr);
  ~PlaybackJob() override;
  /// Starts unless running; the graph and database must outlive the job's run.
  void start(const TakeEntry& entry, std::shared_ptr<const MotionGraph> graph, std::shared_ptr<const Database> db, const QString& mode,
             const SearchSettings& settings = {});
  void cancel() { cancel_ = true; }
  bool running() const { return running_; }

 signals:
  void progress(double fraction);
  void finished(std::shared_ptr<const mg::Playback> playback);
  void failed(const QString& message);

 private:
  std::atomic<bool> cancel_{false};
  bool running_ = false;
  QFuture<void> future_;
};

}  // namespace mg::editor
