#include "core/database/import.h"

#include <fmt/format.h>
#include <fstream>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/text.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/c3d.h"
#include "core/mocap/nexus_csv.h"
#include "core/sensors/accel_csv.h"

namespace mg {

std::string_view format_name(FileFormat f) {
  switch (f) {
    case FileFormat::bvh:
      return "bvh";
    case FileFormat::asf:
      return "asf";
    case FileFormat::amc:
      return "asf_amc";
    case FileFormat::c3d:
      return "c3d";
    case FileFormat::nexus_csv:
      return "nexus_csv";
    case FileFormat::accel_csv:
      return "accel_csv";
    case FileFormat::manifest:
      return "manifest";
    case FileFormat::unknown:
      break;
  }
  return "unknown";
}

FileFormat detect_format(const std::filesystem::path& path, std::string_view head) {
  if (head.size() >= 2 && static_cast<unsigned char>(head[1]) == 0x50 && static_cast<unsigned char>(head[0]) >= 2 &&
      static_cast<unsigned char>(head[0]) < 0x20)
    return FileFormat::c3d;
  text::LineReader r(head);
  std::string_view line;
  while (r.next(line)) {
    const std::string_view t = text::trim(text::strip_utf8_bom(line));
    if (t.empty()) continue;
    if (text::iequals(t, "HIERARCHY")) return FileFormat::bvh;
    if (text::istarts_with(t, ":FULLY-SPECIFIED") || text::istarts_with(t, ":DEGREES") ||
        text::istarts_with(t, ":RADIANS"))
      return FileFormat::amc;
    if (text::istarts_with(t, ":version") || text::istarts_with(t, ":name") || text::istarts_with(t, ":units") ||
        text::istarts_with(t, ":root") || text::istarts_with(t, ":bonedata"))
      return FileFormat::asf;
    if (t.front() == '#') continue;
    const auto cells = text::split_csv(t);
    if (!cells.empty() && (text::iequals(cells[0], "Trajectories") || text::iequals(cells[0], "Devices")))
      return FileFormat::nexus_csv;
    bool has_take = false, has_motion = false;
    for (const auto& c : cells) {
      has_take = has_take || text::iequals(c, "take");
      has_motion = has_motion || text::iequals(c, "motion");
    }
    if (has_take && has_motion) return FileFormat::manifest;
    if (looks_like_accel_csv(t)) return FileFormat::accel_csv;
    break;
  }
  const std::string ext = text::to_lower(path.extension().string());
  if (ext == ".bvh") return FileFormat::bvh;
  if (ext == ".asf") return FileFormat::asf;
  if (ext == ".amc") return FileFormat::amc;
  if (ext == ".c3d") return FileFormat::c3d;
  return FileFormat::unknown;
}

FileFormat detect_format(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ParseError(path.string(), {}, "file not found or not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path.string(), {}, "cannot open the file for reading");
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return detect_format(path, head);
}

std::optional<std::filesystem::path> find_skeleton_for(const std::filesystem::path& amc) {
  const std::filesystem::path dir = amc.has_parent_path() ? amc.parent_path() : std::filesystem::path(".");
  const std::string stem = amc.stem().string();
  std::error_code ec;
  std::optional<std::filesystem::path> best;
  std::size_t best_len = 1;
  bool tie = false;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec) || text::to_lower(e.path().extension().string()) != ".asf") continue;
    const std::string s = e.path().stem().string();
    std::size_t n = 0;
    while (n < s.size() && n < stem.size() && s[n] == stem[n]) ++n;
    if (n > best_len) {
      best_len = n;
      best = e.path();
      tie = false;
    } else if (n == best_len && best) {
      tie = true;
    }
  }
  if (tie) return std::nullopt;
  return best;
}

namespace {
std::string stem_of(const std::filesystem::path& p) {
  std::string s = p.stem().string();
  // "a01_s1_t1.trajectories.csv" -> "a01_s1_t1"
  const auto dot = s.find('.');
  return dot == std::string::npos ? s : s.substr(0, dot);
}
}  // namespace

void attach_sensor_file(Take& take, const std::filesystem::path& path, const ImportOptions& options) {
  AccelCsvOptions ao;
  ao.rate_hz = options.sensor_rate_hz;
  ao.site = options.sensor_site;
  auto streams = read_accel_csv(path, ao);
  for (auto& s : streams) {
    // A file with one unprefixed sensor names it after the take: "a01_s1_t1", not "a01_s1_t1.accel".
    if (streams.size() == 1 && s.name == path.stem().string()) s.name = stem_of(path);
    take.sensors.push_back(std::move(s));
  }
  take.sensor_paths.push_back(path);
}

Take import_take(const std::filesystem::path& path, const ImportOptions& options) {
  const FileFormat fmt = detect_format(path);
  Take take;
  take.name = stem_of(path);
  take.format = std::string(format_name(fmt));
  take.motion_path = path;
  switch (fmt) {
    case FileFormat::bvh: {
      BvhOptions bo;
      bo.metres_per_unit = options.bvh_metres_per_unit;
      BvhData d = read_bvh(path, bo);
      take.skeleton = std::move(d.skeleton);
      take.motion = std::move(d.motion);
      take.metadata["bvh_unit"] = d.unit_name;
      break;
    }
    case FileFormat::asf: {
      AsfData a = read_asf(path);
      take.skeleton = a.skeleton;
      take.motion = Motion(1, a.skeleton.size(), options.amc_rate_hz.value_or(120.0));
      take.skeleton_path = path;
      break;
    }
    case FileFormat::amc: {
      std::optional<std::filesystem::path> asf = options.skeleton;
      if (!asf) asf = find_skeleton_for(path);
      if (!asf)
        throw ParseError(path.string(), {},
                         "AMC motion needs its ASF skeleton: none found beside it (give it with --skeleton)");
      AcclaimOptions ao;
      if (options.amc_rate_hz) ao.rate_hz = *options.amc_rate_hz;
      AcclaimData d = read_asf_amc(*asf, path, ao);
      take.skeleton = std::move(d.asf.skeleton);
      take.motion = std::move(d.motion);
      take.first_frame = d.first_frame;
      take.skeleton_path = *asf;
      break;
    }
    case FileFormat::c3d: {
      C3dData d = read_c3d(path);
      take.first_frame = d.markers.first_frame;
      take.metadata["up_axis"] =
          d.up_axis + (d.up_axis_from_data ? " (from the markers; the file says otherwise)" : "");
      take.markers = std::move(d.markers);
      break;
    }
    case FileFormat::nexus_csv: {
      NexusData d = read_nexus_csv(path);
      if (!d.has_trajectories) throw ParseError(path.string(), {}, "Nexus export has no Trajectories section");
      take.first_frame = d.markers.first_frame;
      take.markers = std::move(d.markers);
      break;
    }
    case FileFormat::accel_csv:
      take.motion_path.clear();
      attach_sensor_file(take, path, options);
      break;
    case FileFormat::manifest:
      throw ParseError(path.string(), {}, "a manifest lists several takes: read it with read_manifest");
    case FileFormat::unknown:
      throw ParseError(path.string(), FileLocation::at_byte(0),
                       "unknown format (expected BVH, ASF/AMC, C3D, Vicon Nexus CSV, accelerometer CSV or a manifest)");
  }
  return take;
}

}  // namespace mg
