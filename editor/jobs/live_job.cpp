#include "editor/jobs/live_job.h"

#include <cmath>

#include <fmt/format.h>

namespace mg::editor {

namespace {
// The skeleton the synthesizer poses: the database's takes' (all of them skeletal), else none
// and no poses, only the walk.
std::unique_ptr<Skeleton> skeleton_of(const Database& db) {
  if (db.takes.empty()) return nullptr;
  for (const auto& t : db.takes)
    if (!t.skeleton || !t.motion) return nullptr;
  return std::make_unique<Skeleton>(*db.takes.front().skeleton);
}
}  // namespace

LiveJob::LiveJob(std::shared_ptr<const MotionGraph> graph, std::shared_ptr<const Database> db,
                 const SearchSettings& settings, std::shared_ptr<DeviceManager> manager,
                 const std::map<int, int>& slot_site, std::chrono::steady_clock::time_point origin, bool end_when_gone,
                 bool keep_walk, std::vector<Eigen::Quaterniond> mounting)
    : graph_(std::move(graph)),
      db_(std::move(db)),
      manager_(std::move(manager)),
      skeleton_(skeleton_of(*db_)),
      origin_(origin),
      end_when_gone_(end_when_gone),
      keep_walk_(keep_walk),
      session_(*graph_, *db_, settings, *manager_, slot_site,
               {.probe_s = 0.5, .synthesize = skeleton_ != nullptr, .mounting = std::move(mounting)}) {
  thread_ = std::thread([this] { loop(); });
}

LiveJob::~LiveJob() { stop(); }

void LiveJob::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  const std::lock_guard lock(mutex_);
  snapshot_.running = false;
}

LiveSnapshot LiveJob::snapshot() const {
  const std::lock_guard lock(mutex_);
  return snapshot_;
}

std::vector<LiveFrame> LiveJob::take_frames() {
  const std::lock_guard lock(mutex_);
  std::vector<LiveFrame> out(frames_.begin(), frames_.end());
  frames_.clear();
  return out;
}

void LiveJob::loop() {
  using clock = std::chrono::steady_clock;
  const auto now_s = [this] { return std::chrono::duration<double>(clock::now() - origin_).count(); };
  std::vector<LiveFrame> made;
  while (!stop_) {
    std::vector<LiveStep> steps;
    try {
      steps = session_.poll(now_s());
    } catch (const std::exception& e) {
      const std::lock_guard lock(mutex_);
      snapshot_.error = e.what();
      snapshot_.running = false;
      return;
    }
    const double done = now_s();
    made.clear();
    for (const LiveStep& s : steps) {
      if (first_time_ < 0) first_time_ = s.time_s;
      if (keep_walk_ && s.pose.frames > 0) append_pose(walk_, s.pose);
      LiveFrame f;
      f.time_s = s.time_s - first_time_;
      if (s.labels) f.label = fmt::format("{}", fmt::join(*s.labels, "+"));
      f.clip = s.search.clip;
      f.node = s.search.clip >= 0 ? graph_->edge(s.search.clip).to : -1;
      f.frame = s.search.frame;
      f.d_min = s.search.d_min;
      f.threshold = s.search.threshold;
      f.held = s.held;
      f.why = s.search.why;
      f.left_by = s.search.transition ? s.search.chosen : -1;
      f.latency_ms = session_.latency_ms(s, done);
      for (std::size_t site = 0; site < s.input.size(); ++site) {
        f.input_g.push_back(s.input[site]);
        const bool played = s.search.frame >= 0 && s.search.frame < db_->frames;
        f.database_g.push_back(played ? db_->sensor(s.search.frame, static_cast<int>(site)) : Eigen::Vector3f::Zero());
      }
      made.push_back(std::move(f));
    }
    std::shared_ptr<const WorldPose> pose;
    if (!steps.empty() && skeleton_ && steps.back().pose.frames > 0)
      pose = std::make_shared<const WorldPose>(forward_kinematics(*skeleton_, steps.back().pose, 0));
    const bool connected = session_.any_connected();
    {
      const std::lock_guard lock(mutex_);
      snapshot_.started = session_.started();
      snapshot_.connected = connected;
      if (!made.empty()) {
        snapshot_.frames += static_cast<int>(made.size());
        snapshot_.last = made.back();
        if (pose) snapshot_.pose = std::move(pose);
        for (auto& f : made) frames_.push_back(std::move(f));
        while (frames_.size() > kKeptFrames) frames_.pop_front();
      }
      if (!connected && end_when_gone_ && session_.started()) {
        snapshot_.running = false;
        return;
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

}  // namespace mg::editor
