#include "core/mocap/motion.h"

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {

Motion::Motion(int frame_count, int joint_count, double rate)
    : rate_hz(rate),
      frames(frame_count),
      joints(joint_count),
      rotations(static_cast<std::size_t>(frame_count) * static_cast<std::size_t>(joint_count),
                Eigen::Quaterniond::Identity()),
      translations(static_cast<std::size_t>(frame_count) * static_cast<std::size_t>(joint_count),
                   Eigen::Vector3d::Zero()) {}

WorldPose forward_kinematics(const Skeleton& skeleton, const Motion& motion, int frame) {
  if (motion.joints != skeleton.size()) throw InvalidArgument("motion and skeleton differ in joint count");
  if (frame < 0 || frame >= motion.frames) throw InvalidArgument("frame out of range");
  WorldPose pose;
  const auto n = static_cast<std::size_t>(skeleton.size());
  pose.rotations.resize(n);
  pose.positions.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    const int ji = static_cast<int>(j);
    const Eigen::Vector3d local = joint.offset + motion.translation(frame, ji);
    if (joint.parent < 0) {
      pose.positions[j] = local;
      pose.rotations[j] = motion.rotation(frame, ji);
    } else {
      const auto p = static_cast<std::size_t>(joint.parent);
      pose.positions[j] = pose.positions[p] + pose.rotations[p] * local;
      pose.rotations[j] = pose.rotations[p] * motion.rotation(frame, ji);
    }
  }
  return pose;
}

std::vector<Eigen::Vector3d> world_positions(const Skeleton& skeleton, const Motion& motion) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(motion.frames) * static_cast<std::size_t>(skeleton.size()));
  for (int f = 0; f < motion.frames; ++f) {
    WorldPose p = forward_kinematics(skeleton, motion, f);
    out.insert(out.end(), p.positions.begin(), p.positions.end());
  }
  return out;
}

std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton) {
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(skeleton.size()));
  for (std::size_t j = 0; j < out.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    out[j] = joint.parent < 0 ? joint.offset : out[ix(joint.parent)] + joint.offset;
  }
  return out;
}

}  // namespace mg
