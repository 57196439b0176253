#pragma once
// Plays and measures every transition of a graph on a worker (core measure_transitions, removed
// ones too, so a rejected transition keeps its figures), for the transition inspector.
#include <QObject>
#include <memory>
#include <vector>

#include "core/review/transition_quality.h"
#include "editor/jobs/background.h"

namespace mg::editor {

/// Per edge id of the graph measured; edges that are no transitions are left at zero.
struct TransitionMeasures {
  std::shared_ptr<const MotionGraph> graph;  ///< the graph they are of
  std::vector<TransitionQuality> quality;    ///< per edge
  std::vector<bool> measured;                ///< per edge
};

class MeasureJob : public BackgroundJob {
  Q_OBJECT
 public:
  using BackgroundJob::BackgroundJob;
  /// Starts on `graph` built from `db` (both kept alive by the caller's shared pointers).
  void start(std::shared_ptr<const Database> db, const std::shared_ptr<const MotionGraph>& graph);

 signals:
  void progress(int done, int total);
  void finished(std::shared_ptr<const mg::editor::TransitionMeasures> measures);
  void failed(const QString& message);
};

}  // namespace mg::editor
