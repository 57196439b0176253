#pragma once
// Builds the database and the motion graph of a project on a worker thread (a BackgroundJob).
// Progress arrives on the GUI thread as signals; cancel() stops the work at the next check (a
// tile of the distance stage, a take of the import) and nothing of it is kept.
#include <QObject>
#include <QString>
#include <memory>

#include "core/database/database.h"
#include "core/graph/graph_build.h"
#include "editor/jobs/background.h"

namespace mg::editor {

/// What a build leaves: the graph and what the views need to inspect it.
struct BuiltGraph {
  std::shared_ptr<const Database> database;
  std::shared_ptr<const DistanceEngine> engine;  ///< at the graph's window, the one the build used
  std::shared_ptr<const DistanceScan> scan;
  /// The distances of the scan's minima, ascending (for the distance view's candidate count; a
  /// million minima take a tenth of a second to sort, so the worker does it).
  std::shared_ptr<const std::vector<float>> sorted_minima;
  std::shared_ptr<const MotionGraph> graph;  ///< null when only the database was asked for
  BuildStats stats;
};

class BuildGraphJob : public BackgroundJob {
  Q_OBJECT
 public:
  using BackgroundJob::BackgroundJob;

  /// Starts a build of `project` with `params` (both copied). `graph_too` false: the database, its
  /// distance engine and the distance scan only (for a graph loaded from a file: to edit it and to
  /// show its distance matrix). Ignored while running.
  void start(const Project& project, const GraphParams& params, bool graph_too = true);

 signals:
  void progress(const QString& stage, double fraction);
  void finished(std::shared_ptr<const mg::editor::BuiltGraph> result);
  void failed(const QString& message);
  void cancelled();

 private:
  std::shared_ptr<const BuiltGraph> run(const Project& project, const GraphParams& params, bool graph_too);
  void report(const QString& stage, double fraction);
};

}  // namespace mg::editor
