#pragma once
// A take: one recorded performance. It holds a skeletal motion or a marker set (or both, when
// a skeleton was solved from the markers), the sensor streams worn during it, labels (named
// frame ranges) and free metadata such as subject and trial.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/mocap/marker_set.h"
#include "core/mocap/motion.h"
#include "core/mocap/skeleton.h"
#include "core/sensors/sensor_stream.h"

namespace mg {

/// A named range of frames [begin, end) of a take's motion or marker set.
struct Label {
  std::string name;
  int begin = 0;
  int end = 0;
};

struct Take {
  std::string name;
  std::string format;                   ///< of the motion source: bvh, asf_amc, c3d, nexus_csv
  std::filesystem::path motion_path;    ///< source files (absolute or as given)
  std::filesystem::path skeleton_path;  ///< ASF for asf_amc takes
  std::vector<std::filesystem::path> sensor_paths;
  std::optional<std::int64_t> first_frame;  ///< frame number of frame 0 in the source, if stored

  std::optional<Skeleton> skeleton;  ///< set together with motion
  std::optional<Motion> motion;
  std::optional<MarkerSet> markers;
  std::vector<SensorStream> sensors;
  std::vector<Label> labels;
  std::map<std::string, std::string> metadata;

  /// Frames of the motion, else of the marker set, else 0.
  int frames() const;
  /// Rate of the motion, else of the marker set, else of the first sensor, else 0.
  double rate_hz() const;
  double duration_s() const;
};

}  // namespace mg
