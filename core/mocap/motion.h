#pragma once
// Joint rotations over time, and forward kinematics.
#include <vector>

#include <Eigen/Geometry>

#include "core/mocap/skeleton.h"

namespace mg {

/// Animation of a Skeleton: per frame and joint a local rotation (relative to the joint's
/// world-aligned rest frame) and a local translation added to the joint's offset (non-zero for
/// the root and for joints with position channels). End sites carry identity / zero.
struct Motion {
  double rate_hz = 120.0;
  int frames = 0;
  int joints = 0;
  std::vector<Eigen::Quaterniond> rotations;  ///< frames * joints, frame-major
  std::vector<Eigen::Vector3d> translations;  ///< frames * joints, metres

  Motion() = default;
  Motion(int frame_count, int joint_count, double rate);

  double duration_s() const { return frames > 0 ? frames / rate_hz : 0.0; }
  Eigen::Quaterniond& rotation(int frame, int joint) { return rotations[index(frame, joint)]; }
  const Eigen::Quaterniond& rotation(int frame, int joint) const { return rotations[index(frame, joint)]; }
  Eigen::Vector3d& translation(int frame, int joint) { return translations[index(frame, joint)]; }
  const Eigen::Vector3d& translation(int frame, int joint) const { return translations[index(frame, joint)]; }

 private:
  std::size_t index(int f, int j) const {
    return static_cast<std::size_t>(f) * static_cast<std::size_t>(joints) + static_cast<std::size_t>(j);
  }
};

/// World rotation and position of every joint (end sites included) for one frame.
struct WorldPose {
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> positions;
};

WorldPose forward_kinematics(const Skeleton& skeleton, const Motion& motion, int frame);
/// World positions only, appended frame after frame: frames * skeleton.size() entries.
std::vector<Eigen::Vector3d> world_positions(const Skeleton& skeleton, const Motion& motion);
/// Rest-pose world positions.
std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton);

}  // namespace mg
