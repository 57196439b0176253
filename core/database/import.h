#pragma once
// Format detection and one-call import of any supported file into a Take.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/database/take.h"

namespace mg {

enum class FileFormat { unknown, bvh, asf, amc, c3d, nexus_csv, accel_csv, manifest };

std::string_view format_name(FileFormat f);
/// From the content first (magic bytes, first line), then the extension.
FileFormat detect_format(const std::filesystem::path& path, std::string_view head);
/// Reads the head of the file and calls detect_format. Throws ParseError if unreadable.
FileFormat detect_format(const std::filesystem::path& path);

struct ImportOptions {
  std::optional<std::filesystem::path> skeleton;  ///< ASF for an AMC file; found beside it if unset
  std::optional<double> amc_rate_hz;              ///< AMC stores no rate: default 120 Hz
  std::optional<double> bvh_metres_per_unit;      ///< BVH stores no unit: guessed if unset
  std::optional<double> sensor_rate_hz;           ///< for sensor files without a time column
  std::string sensor_site;                        ///< site for imported sensor streams
};

/// The ASF beside an AMC file whose name shares the longest prefix with it (at least two
/// characters, and unique), e.g. 07-walk.asf for 07_05-walk.amc. nullopt if none fits.
std::optional<std::filesystem::path> find_skeleton_for(const std::filesystem::path& amc);

/// Imports a motion file (BVH, ASF+AMC, C3D, Nexus CSV) or an accelerometer CSV (a take with
/// sensors only). An ASF alone gives a take with its skeleton in the rest pose (1 frame).
/// Throws ParseError naming the file and the place.
Take import_take(const std::filesystem::path& path, const ImportOptions& options = {});

/// Adds the streams of an accelerometer CSV to a take.
void attach_sensor_file(Take& take, const std::filesystem::path& path, const ImportOptions& options = {});

}  // namespace mg
