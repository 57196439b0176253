#include "editor/jobs/measure_job.h"

#include "core/base/index.h"

namespace mg::editor {

void MeasureJob::start(std::shared_ptr<const Database> db, const std::shared_ptr<const MotionGraph>& graph) {
  launch<TransitionMeasures>(
      [this, db = std::move(db), graph]() {
        auto out = std::make_shared<TransitionMeasures>();
        out->graph = graph;
        out->quality.resize(graph->edges.size());
        out->measured.assign(graph->edges.size(), false);
        const auto measured = measure_transitions(
            *db, *graph, 0,
            [this](std::size_t done, std::size_t total) {
              QMetaObject::invokeMethod(
                  this, [this, done, total]() { emit progress(static_cast<int>(done), static_cast<int>(total)); },
                  Qt::QueuedConnection);
              return !BackgroundJob::cancelled();
            },
            true);
        for (const auto& m : measured) {
          out->quality[ix(m.edge)] = m.quality;
          out->measured[ix(m.edge)] = true;
        }
        return std::shared_ptr<const TransitionMeasures>(std::move(out));
      },
      tr("cancelled"),
      [this](const std::shared_ptr<const TransitionMeasures>& m, const QString& error) {
        if (m)
          emit finished(m);
        else if (!BackgroundJob::cancelled())
          emit failed(error);
      });
}

}  // namespace mg::editor
