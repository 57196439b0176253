#include "editor/jobs/build_graph_job.h"

#include <algorithm>
#include <cmath>

#include "core/base/error.h"

namespace mg::editor {
namespace {

std::shared_ptr<const std::vector<float>> sorted_minima(const DistanceScan& scan) {
  return std::make_shared<const std::vector<float>>(scan.sorted_minimum_distances());
}

}  // namespace

void BuildGraphJob::report(const QString& stage, double fraction) {
  // Called on the worker; delivered on the GUI thread (dropped if the job is gone by then).
  QMetaObject::invokeMethod(
      this, [this, stage, fraction]() { emit progress(stage, fraction); }, Qt::QueuedConnection);
}

void BuildGraphJob::start(const Project& project, const GraphParams& params, bool graph_too) {
  launch<BuiltGraph>([this, project, params, graph_too]() { return run(project, params, graph_too); },
                     tr("Build cancelled"),
                     [this](const std::shared_ptr<const BuiltGraph>& built, const QString& error) {
                       if (built)
                         emit finished(built);
                       else if (BackgroundJob::cancelled())
                         emit cancelled();
                       else
                         emit failed(error);
                     });
}

std::shared_ptr<const BuiltGraph> BuildGraphJob::run(const Project& project, const GraphParams& params,
                                                     bool graph_too) {
  auto built = std::make_shared<BuiltGraph>();
  report(QStringLiteral("takes"), 0);
  auto db = std::make_shared<Database>(build_database(project, [&](std::size_t done, std::size_t total) {
    report(QStringLiteral("takes"), static_cast<double>(done) / static_cast<double>(total));
    return !BackgroundJob::cancelled();
  }));
  if (BackgroundJob::cancelled()) throw Cancelled();
  built->database = db;
  if (graph_too) {
    int last = -1;
    std::string last_stage;
    BuildResult r = build_motion_graph(*db, params, [&](std::string_view stage, double f) {
      const int percent = static_cast<int>(f * 100);
      if (percent != last || stage != last_stage) {  // at most one report per percent and stage
        report(QString::fromUtf8(stage.data(), static_cast<qsizetype>(stage.size())), f);
        last = percent;
        last_stage = stage;
      }
      return !BackgroundJob::cancelled();
    });
    built->scan = std::make_shared<DistanceScan>(std::move(r.scan));
    built->sorted_minima = sorted_minima(*built->scan);
    built->engine = std::move(r.engine);
    built->stats = r.stats;
    built->graph = std::make_shared<MotionGraph>(std::move(r.graph));
    return built;
  }
  // A graph loaded from its file: the distances are not stored, so scan them again for the
  // distance view (the same parameters give the same matrix as the build's).
  built->engine = std::make_shared<DistanceEngine>(*db, params.window);
  report(QStringLiteral("distance"), 0);
  ScanParams sp;
  sp.trivial_gap = std::max(0, static_cast<int>(std::lround(params.trivial_gap_s * db->rate_hz)));
  built->scan =
      std::make_shared<DistanceScan>(scan_distances(*built->engine, sp, [&](std::size_t done, std::size_t total) {
        report(QStringLiteral("distance"), static_cast<double>(done) / static_cast<double>(total));
        return !BackgroundJob::cancelled();
      }));
  built->sorted_minima = sorted_minima(*built->scan);
  return built;
}

}  // namespace mg::editor
