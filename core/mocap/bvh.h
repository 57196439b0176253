#pragma once
// Biovision Hierarchy (BVH) reading and writing. Hand-written: no Debian library reads BVH, and
// we need byte offsets/lines in errors and bounded memory on hostile input.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "core/mocap/motion.h"
#include "core/mocap/skeleton.h"

namespace mg {

struct BvhOptions {
  /// Metres per file unit. BVH stores no unit; when unset the reader picks the unit among
  /// m, cm, mm, inch and CMU's "inch / 0.45" that makes the rest pose closest to a 1.75 m
  /// tall figure (see docs/file-formats.md).
  std::optional<double> metres_per_unit;
};

struct BvhData {
  Skeleton skeleton;
  Motion motion;
  double metres_per_unit = 1.0;
  std::string unit_name;  ///< "m", "cm", "mm", "in", "cmu" or "given"
};

/// Parses BVH text; `file` names the source in errors. Throws ParseError.
BvhData parse_bvh(std::string_view text, const std::string& file, const BvhOptions& options = {});
BvhData read_bvh(const std::filesystem::path& path, const BvhOptions& options = {});

/// BVH text for a skeleton and motion; lengths divided by `metres_per_unit`. Joints keep their
/// channel layout when it has three distinct rotation axes, otherwise get Z, Y, X rotations;
/// roots always get position channels.
std::string format_bvh(const Skeleton& skeleton, const Motion& motion, double metres_per_unit = 1.0);
void write_bvh(const std::filesystem::path& path, const Skeleton& skeleton, const Motion& motion,
               double metres_per_unit = 1.0);

}  // namespace mg
