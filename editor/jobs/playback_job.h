#pragma once
// Plays a recorded sensor take through the graph on a worker thread: loads the take, turns its
// sensors into live input at the database rate, runs the chosen search mode and synthesizes the
// motion (play_stream). The result arrives on the GUI thread; cancel() stops it.
#include <QString>
#include <memory>

#include "core/database/project.h"
#include "core/runtime/playback.h"
#include "editor/jobs/background.h"

namespace mg::editor {

class PlaybackJob : public BackgroundJob {
  Q_OBJECT
 public:
  using BackgroundJob::BackgroundJob;
  /// Starts unless running (the graph and the database are kept alive by the run).
  void start(const TakeEntry& entry, const std::shared_ptr<const MotionGraph>& graph,
             const std::shared_ptr<const Database>& db, const SearchSettings& settings = {});

 signals:
  void progress(double fraction);
  void finished(std::shared_ptr<const mg::Playback> playback);
  void failed(const QString& message);
};

}  // namespace mg::editor
