#pragma once
// Synchronises the sensors of some takes of the project on a worker (a BackgroundJob):
// core synchronise_project over a copy of those takes, reporting each sensor as it is done.
// Manual offsets are kept. A copy of only the takes chosen is synchronised, so an unsure
// estimate falls back to the median of the confident ones among them (the takes of one
// session share a clock relation). cancel() stops at the next sensor; nothing is kept then.
#include <QObject>
#include <QString>
#include <memory>
#include <vector>

#include "core/database/project.h"
#include "core/database/take_sync.h"
#include "editor/jobs/background.h"

namespace mg::editor {

struct SyncRun {
  std::vector<int> takes;               ///< project indices synchronised
  std::vector<TakeEntry> entries;       ///< their entries with the offsets found, parallel
  std::vector<TakeSyncReport> reports;  ///< one per sensor
};

class SyncJob : public BackgroundJob {
  Q_OBJECT
 public:
  using BackgroundJob::BackgroundJob;
  /// Starts on takes `takes` of `project` (copied). Ignored while running.
  void start(const Project& project, std::vector<int> takes);

 signals:
  void progress(int done, int total);
  void finished(std::shared_ptr<const mg::editor::SyncRun> run);
  void failed(const QString& message);
  void cancelled();
};

/// One line for the user: how many sensors were synchronised, kept manual, unsure, failed.
QString sync_summary(const SyncRun& run);

}  // namespace mg::editor
