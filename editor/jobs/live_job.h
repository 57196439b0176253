#pragma once
// Live mode's worker: a LiveSession polled on a thread of its own (every half millisecond), so
// that neither the search nor a long first step (the first frame sums every window) waits for
// painting, and painting never waits for them. The GUI reads the newest pose and step with
// snapshot() at the display rate, and the frames made since its last look with take_frames().
// No Qt: a std::thread, one mutex for what the two threads share.
#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/live/live_session.h"
#include "core/mocap/motion.h"

namespace mg::editor {

/// One frame of the live walk, as the dock shows and keeps it.
struct LiveFrame {
  double time_s = 0;  ///< on the session's clock, from the first frame
  std::string label;  ///< the labels of the clip playing joined by '+', "" for none
  int clip = -1, node = -1, frame = -1;
  double d_min = 0, threshold = 0;  ///< d_min is infinite when nothing was compared
  bool held = false;                ///< a controller sent nothing for it
  double latency_ms = 0;            ///< its last sample's arrival to its pose; NaN for the probe's backlog
  /// Per database site: the acceleration the search was given, and the database's sensor at
  /// the frame played (zero when none), g, in the database's frame.
  std::vector<Eigen::Vector3f> input_g, database_g;
  SearchWhy why;     ///< why the search did what it did (the Search trace dock rewinds it)
  int left_by = -1;  ///< the clip is left through this edge after this frame (-1: it plays on)
};

struct LiveSnapshot {
  bool started = false;   ///< the rate probe is over and frames are being made
  bool running = true;    ///< false once stopped (stop(), an error, or every replay ended)
  bool connected = true;  ///< some controller of the session is connected
  int frames = 0;
  LiveFrame last;
  std::shared_ptr<const WorldPose> pose;  ///< the newest pose (null before the first)
  std::string error;                      ///< why it stopped, when it failed
};

class LiveJob {
 public:
  /// Starts at once. Throws InvalidArgument (from LiveSession) when a site has no controller.
  /// `end_when_gone`: stop once no controller of the session is connected (a replay's end);
  /// live controllers may come back, so live mode runs on without them.
  LiveJob(std::shared_ptr<const MotionGraph> graph, std::shared_ptr<const Database> db, const SearchSettings& settings,
          std::shared_ptr<DeviceManager> manager, const std::map<int, int>& slot_site,
          std::chrono::steady_clock::time_point origin, bool end_when_gone, bool keep_walk = false,
          std::vector<Eigen::Quaterniond> mounting = {});
  ~LiveJob();
  LiveJob(const LiveJob&) = delete;
  LiveJob& operator=(const LiveJob&) = delete;

  /// Stops the thread (idempotent); what was made stays readable.
  void stop();
  LiveSnapshot snapshot() const;
  /// The frames made since the last call (at most the last kKeptFrames).
  std::vector<LiveFrame> take_frames();
  /// The skeleton the poses are of (the database's takes'), or null when they are not all
  /// skeletal (then there are no poses, only the walk).
  const Skeleton* skeleton() const { return skeleton_.get(); }

  /// With keep_walk: the synthesized motion of every frame made (read after stop()), empty
  /// when the database is not skeletal; and the session time of its first frame.
  const Motion& walk() const { return walk_; }
  double first_time_s() const { return first_time_; }

  static constexpr std::size_t kKeptFrames = 60 * 120;  ///< two minutes at 60 Hz

 private:
  void loop();
  std::shared_ptr<const MotionGraph> graph_;
  std::shared_ptr<const Database> db_;
  std::shared_ptr<DeviceManager> manager_;
  std::unique_ptr<Skeleton> skeleton_;
  std::chrono::steady_clock::time_point origin_;
  bool end_when_gone_, keep_walk_;
  Motion walk_;
  LiveSession session_;
  mutable std::mutex mutex_;
  LiveSnapshot snapshot_;
  std::deque<LiveFrame> frames_;
  double first_time_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace mg::editor
