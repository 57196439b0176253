#include "editor/jobs/build_graph_job.h"

#include <QFutureWatcher>
#include <QtConcurrent/QtConcurrentRun>
#include <cmath>

#include "core/base/error.h"

namespace mg::editor {

BuildGraphJob::BuildGraphJob(QObject* parent) : QObject(parent) {}

BuildGraphJob::~BuildGraphJob() {
  cancel_ = true;
  future_.waitForFinished();
}

void BuildGraphJob::cancel() { cancel_ = true; }

void BuildGraphJob::report(const QString& stage, double fraction) {
  // Called on the worker; delivered on the GUI thread (dropped if the job is gone by then).
  QMetaObject::invokeMethod(this, [this, stage, fraction]() { emit progress(stage, fraction); }, Qt::QueuedConnection);
}

void BuildGraphJob::start(const Project& project, const GraphParams& params, bool graph_too) {
  if (running_) return;
  running_ = true;
  cancel_ = false;
  auto* watcher = new QFutureWatcher<Outcome>(this);
  connect(watcher, &QFutureWatcher<Outcome>::finished, this, [this, watcher]() {
    const Outcome r = watcher->result();
    watcher->deleteLater();
    running_ = false;
    if (r.cancelled) emit cancelled();
    else if (r.built) emit finished(r.built);
    else emit failed(r.error);
  });
  future_ = QtConcurrent::run([this, project, params, graph_too]() { return run(project, params, graph_too); });
  watcher->setFuture(future_);
}

BuildGraphJob::Outcome BuildGraphJob::run(const Project& project, const GraphParams& params, bool graph_too) {
  try {
    auto built = std::make_shared<BuiltGraph>();
    report(QStringLiteral("takes"), 0);
    auto db = std::make_shared<Database>(build_database(project, [&](std::size_t done, std::size_t total) {
      report(QStringLiteral("takes"), static_cast<double>(done) / static_cast<double>(total));
      return !cancel_;
    }));
    if (cancel_) return {nullptr, {}, true};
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
        return !cancel_;
      });
      built->scan = std::make_shared<DistanceScan>(std::move(r.scan));
      built->stats = r.stats;
      built->graph = std::make_shared<MotionGraph>(std::move(r.graph));
    }
    built->engine = std::make_shared<DistanceEngine>(*db, params.window);
    if (!graph_too) {
      // A graph loaded from its file: the distances are not stored, so scan them again for the
      // distance view (the same parameters give the same matrix as the build's).
      report(QStringLiteral("distance"), 0);
      ScanParams sp;
      sp.trivial_gap = std::max(0, static_cast<int>(std::lround(params.trivial_gap_s * db->rate_hz)));
      built->scan = std::make_shared<DistanceScan>(scan_distances(*built->engine, sp, [&](std::size_t done, std::size_t total) {
        report(QStringLiteral("distance"), static_cast<double>(done) / static_cast<double>(total));
        return !cancel_;
      }));
    }
    return {built, {}, false};
  } catch (const Cancelled&) {
    return {nullptr, {}, true};
  } catch (const std::exception& e) {
    return {nullptr, QString::fromUtf8(e.what()), false};
  }
}

}  // namespace mg::editor
