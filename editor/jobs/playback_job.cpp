#include "editor/jobs/playback_job.h"

#include <QtConcurrent/QtConcurrentRun>

#include "core/base/error.h"

namespace mg::editor {

PlaybackJob::PlaybackJob(QObject* parent) : QObject(parent) {}

PlaybackJob::~PlaybackJob() {
  cancel_ = true;
  future_.waitForFinished();
}

void PlaybackJob::start(const TakeEntry& entry, std::shared_ptr<const MotionGraph> graph, std::shared_ptr<const Database> db,
                        const QString& mode) {
  if (running_) return;
  running_ = true;
  cancel_ = false;
  const std::string m = mode.toStdString();
  future_ = QtConcurrent::run([this, entry, graph, db, m]() {
    std::shared_ptr<const Playback> result;
    QString error;
    try {
      const Take take = load_take(entry);
      const LiveFrames input = to_live_frames(streams_for_sites(take.sensors, db->sensor_sites), db->rate_hz);
      result = std::make_shared<const Playback>(play_stream(*graph, *db, input, m, {}, true, [this](int done, int total) {
        QMetaObject::invokeMethod(this, [this, done, total]() { emit progress(static_cast<double>(done) / std::max(1, total)); },
                                  Qt::QueuedConnection);
        return !cancel_;
      }));
    } catch (const Cancelled&) {
      error = tr("Playback cancelled");
    } catch (const std::exception& e) {
      error = QString::fromStdString(entry.name + ": " + e.what());
    }
    QMetaObject::invokeMethod(
        this,
        [this, result, error]() {
          running_ = false;
          if (result) emit finished(result);
          else emit failed(error);
        },
        Qt::QueuedConnection);
  });
}

}  // namespace mg::editor
