#pragma once
// Acclaim skeleton (ASF) and motion (AMC) files, as written by Vicon BodyLanguage (CMU, HDM05).
//
// Each ASF bone becomes a joint placed at the bone's start (the end of its parent bone), whose
// rotation turns the bone and everything below it; a bone without children also gets an end
// site at its tip. Rest frames are world aligned: a bone's local rotation is C M C^-1, with C
// from the bone's `axis` line and M from its AMC values in `dof` order (first listed applied
// first). Lengths are scaled by `:units length` (file units are inches / length) into metres.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/mocap/motion.h"
#include "core/mocap/skeleton.h"

namespace mg {

/// One degree of freedom of an Acclaim bone or root, in AMC value order.
enum class AcclaimDof : std::uint8_t { rx, ry, rz, tx, ty, tz, l };

struct AsfBone {
  Eigen::Quaterniond axis = Eigen::Quaterniond::Identity();  ///< C: bone frame in world axes
  std::vector<AcclaimDof> dofs;
};

struct AsfData {
  Skeleton skeleton;
  std::vector<AsfBone> bones;  ///< parallel to skeleton.joints (end sites have no dofs)
  double metres_per_unit = 0.0254 / 0.45;
  bool radians = false;
  std::string version;
};

struct AcclaimOptions {
  double rate_hz = 120.0;  ///< AMC stores no rate
};

struct AcclaimData {
  AsfData asf;
  Motion motion;
  std::int64_t first_frame = 1;  ///< frame number of the first AMC frame
};

AsfData parse_asf(std::string_view text, const std::string& file);
AsfData read_asf(const std::filesystem::path& path);
/// Parses AMC text against a parsed ASF. Throws ParseError.
AcclaimData parse_amc(std::string_view text, const std::string& file, const AsfData& asf,
                      const AcclaimOptions& options = {});
AcclaimData read_asf_amc(const std::filesystem::path& asf, const std::filesystem::path& amc,
                         const AcclaimOptions& options = {});

}  // namespace mg
