#pragma once
// The live loop below any GUI: samples of the worn controllers go in one at a time (per database
// sensor site), the streaming frame assembler turns them into search frames, and each frame runs
// the online search and the synthesizer. What `mgtool live`, `mgtool bench live` and the editor's
// live mode run; `play_stream` is the same search over frames assembled from a whole recording.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/devices/imu_sample.h"
#include "core/runtime/local_search.h"
#include "core/runtime/search_settings.h"
#include "core/runtime/synthesizer.h"
#include "core/sensors/frame_assembler.h"

namespace mg {

struct LiveStep {
  int frame = 0;      ///< frames since the start
  double time_s = 0;  ///< the frame's time on the session's clock
  SearchStep search;
  /// The labels of the clip playing (empty: a clip of no action, rest or a default pose).
  const std::vector<std::string>* labels = nullptr;
  bool held = false;  ///< some site sent nothing for this frame (emitted at a deadline)
  /// When the frame became complete on the session's clock: the arrival of the last site's first
  /// sample at or after the frame's time (the frame's time itself for a held site). Latency is
  /// the moment the pose is ready minus this.
  double completed_s = 0;
  /// What the search was given for this frame: the acceleration per site (g, after the causal
  /// low-pass, on the database's clock).
  std::vector<Eigen::Vector3f> input;
  /// The pose made for this frame (one frame: local rotations and root), when the runner
  /// synthesizes; empty otherwise.
  Motion pose;
};

class LiveRunner {
 public:
  /// One assembler site per database sensor site, at `site_rates_hz` (the controllers' rates),
  /// clock offsets `offsets_s` (empty: none); angular rates go to the search when `gyro` (every
  /// controller has one). Throws InvalidArgument when the counts differ from the database's sites.
  LiveRunner(const MotionGraph& graph, const Database& db, const SearchSettings& settings,
             const std::vector<double>& site_rates_hz, const std::vector<double>& offsets_s, bool gyro,
             bool synthesize);

  /// One sample of database site `site`.
  void push(int site, const ImuSample& sample);
  /// Runs every frame all sites have passed; returns their steps.
  std::vector<LiveStep> run_ready();
  /// Also the frames up to `session_time_s` that a lagging site holds up (live mode's deadline).
  std::vector<LiveStep> run_until(double session_time_s);

  const Synthesizer* synthesizer() const { return synth_ ? &*synth_ : nullptr; }
  const FrameAssembler& assembler() const { return assembler_; }

 private:
  LiveStep run(const AssembledFrame& f);

  const MotionGraph& graph_;
  std::unique_ptr<LocalSearch> search_;
  std::vector<std::deque<double>> arrivals_;  // per site: times of recent samples
  std::optional<Synthesizer> synth_;
  FrameAssembler assembler_;
  bool gyro_;
};

}  // namespace mg
