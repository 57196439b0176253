#include "editor/jobs/playback_job.h"

namespace mg::editor {

void PlaybackJob::start(const TakeEntry& entry, const std::shared_ptr<const MotionGraph>& graph,
                        const std::shared_ptr<const Database>& db, const SearchSettings& settings) {
  launch<Playback>(
      [this, entry, graph, db, settings]() {
        try {
          const Take take = load_take(entry);
          const LiveFrames input = to_live_frames(streams_for_sites(take.sensors, db->sensor_sites), db->rate_hz);
          return std::make_shared<const Playback>(
              play_stream(*graph, *db, input, settings, true, [this](int done, int total) {
                QMetaObject::invokeMethod(
                    this, [this, done, total]() { emit progress(static_cast<double>(done) / std::max(1, total)); },
                    Qt::QueuedConnection);
                return !cancelled();
              }));
        } catch (const InvalidArgument& e) {
          throw InvalidArgument(entry.name + ": " + e.what());
        }
      },
      tr("Playback cancelled"),
      [this](const std::shared_ptr<const Playback>& result, const QString& error) {
        if (result)
          emit finished(result);
        else
          emit failed(error);
      });
}

}  // namespace mg::editor
