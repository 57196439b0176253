#pragma once
// Vicon Nexus CSV export: "Trajectories" (markers) and "Devices" (analog) sections, each a
// title line, a rate line, a names line ("Subject:Marker" or device names), a component line
// ("Frame,Sub Frame,X,Y,Z,..."), a units line and data rows, sections separated by a blank
// line. Empty cells are gaps. Trajectories are converted from Z-up to Y-up and to metres.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/mocap/marker_set.h"

namespace mg {

/// One "Devices" section: named channels with units, sampled at `rate_hz`.
struct NexusDevices {
  double rate_hz = 0;
  std::vector<std::string> channels;  ///< "Device - Component", e.g. "Force Plate 1 - Fx"
  std::vector<std::string> units;
  std::vector<std::vector<double>> samples;  ///< one row per sample; NaN = empty cell
};

struct NexusData {
  MarkerSet markers;  ///< empty (0 markers) when the file has no Trajectories
  bool has_trajectories = false;
  std::vector<NexusDevices> devices;
  std::vector<std::string> skipped_sections;  ///< other sections (Model Outputs, Joints, ...)
};

NexusData parse_nexus_csv(std::string_view text, const std::string& file);
NexusData read_nexus_csv(const std::filesystem::path& path);
/// True when the text starts like a Nexus export (first line "Trajectories" or "Devices").
bool looks_like_nexus_csv(std::string_view text);

}  // namespace mg
