#include "editor/jobs/playback_job.h"

#include "editor/jobs/background.h"

namespace mg::editor {

PlaybackJob::PlaybackJob(QObject* parent) : QObject(parent) {}

PlaybackJob::~PlaybackJob() {
  cancel_ = true;
  future_.waitForFinished();
}

void PlaybackJob::start(const TakeEntry& entry, std::shared_ptr<const MotionGraph> graph, std::shared_ptr<const Database> db,
                        const QString& mode, const SearchSettings& settings) {
  if (running_) return;
  running_ = true;
  cancel_ = false;
  const std::string m = mode.toStdString();
  future_ = run_in_background<Playback>(
      this,
      [this, entry, graph, db, m, settings]() {
        try {
          const Take take = load_take(entry);
          const LiveFrames input = to_live_frames(streams_for_sites(take.sensors, db->sensor_sites), db->rate_hz);
          return std::make_shared<const Playback>(play_stream(*graph, *db, input, m, settings, true, [this](int done, int total) {
            QMetaObject::invokeMethod(this, [this, done, total]() { emit progress(static_cast<double>(done) / std::max(1, total)); },
                                      Qt::QueuedConnection);
            return !cancel_;
          }));
        } catch (const InvalidArgument& e) {
          throw InvalidArgument(entry.name + ": " + e.what());
        }
      },
      tr("Playback cancelled"),
      [this](std::shared_ptr<const Playback> result, QString error) {
        running_ = false;
        if (result) emit finished(result);
        else emit failed(error);
      });
}

}  // namespace mg::editor
