#pragma once
// The built-in demo: a procedural performer, made by our own code because no recorded data may
// be shipped. A 21-joint humanoid performs the paper's actions (right and left dumbbell curl,
// right and left arm lift, tennis forehand, tennis serve, basketball dribble, basketball shot,
// golf swing) several times each with natural variation (tempo, amplitude, timing), and holds
// three neutral default poses. Two forearm sensors behave like Wii Remotes: 100 Hz, +-3 g
// clipping, 9-bit quantisation, noise, and a small clock offset. Deterministic for a seed on
// every platform (our own random numbers, not std:: distributions).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/database/take.h"

namespace mg::demo {

/// Names of the demo's actions, in the order takes are generated.
const std::vector<std::string>& action_names();
/// Names of the three default-pose takes.
const std::vector<std::string>& default_pose_names();

/// The demo performer's skeleton (lower_snake joint names; sensors sit on left_forearm and
/// right_forearm), metres, Y up, facing +Z, T pose at rest.
Skeleton performer();

struct DemoOptions {
  std::uint64_t seed = 1;
  int repetitions = 5;          ///< per action
  double motion_rate_hz = 60;   ///< of the written motion
  double sensor_rate_hz = 100;  ///< of the written sensors
  /// write_demo: one take per repetition (with the still moments around it) instead of one per
  /// action, and a `repetition` column (1..N; 0 for the default poses), so that repetitions can
  /// be split into train and test (mgtool eval --train repetition=1,2,3).
  bool split_repetitions = false;
  /// write_demo: replace files in the folder that differ from what the demo writes (an edited
  /// manifest, a take of the same name). Without it such a folder is refused untouched.
  bool replace_changed = false;
};

struct DemoTake {
  Take take;                   ///< skeleton + motion + two sensor streams, labels per repetition
  double sensor_offset_s = 0;  ///< the injected clock offset (seconds to add to sensor times)
};

/// Generates every take (actions, then default poses).
std::vector<DemoTake> generate(const DemoOptions& options = {});
/// Each repetition of an action take as its own take: its frames and up to `margin_s` of the
/// still moments on either side (never more than half the pause to the next repetition).
std::vector<DemoTake> split_repetitions(const DemoTake& take, double margin_s = 0.4);

/// Writes the demo as ordinary files into `dir`: one BVH and one accelerometer CSV per take and
/// `manifest.csv` (take, action, motion, sensor, sensor_site, performer, repetitions,
/// true_offset_s). Returns the manifest path. Throws ParseError when a file cannot be written,
/// and InvalidArgument, writing nothing, when the folder holds files of those names that differ
/// from what would be written (unless `replace_changed`).
std::filesystem::path write_demo(const std::filesystem::path& dir, const DemoOptions& options = {});

}  // namespace mg::demo
