#pragma once
// A joint hierarchy in its rest pose. Every joint's rest frame is aligned with the world
// (BVH convention), so a joint's offset is the vector from its parent in world axes at rest,
// and a Motion's local rotations are relative to that rest frame. Lengths are in metres.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/math/rotation.h"

namespace mg {

/// One value of a BVH-style channel list.
enum class Channel : std::uint8_t { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

std::string_view channel_name(Channel c);
inline bool is_rotation(Channel c) { return c >= Channel::Xrotation; }
inline Axis channel_axis(Channel c) { return static_cast<Axis>(static_cast<int>(c) % 3); }

struct Joint {
  std::string name;
  int parent = -1;                                   ///< index into Skeleton::joints, -1 for a root
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< from the parent at rest, metres
  /// Animated channels in file order (empty for end sites). Rotation channels in this list
  /// define the Euler order used when the joint is written to BVH.
  std::vector<Channel> channels;
  bool end_site = false;  ///< a leaf that only marks where the last bone ends
};

struct Skeleton {
  std::string name;
  std::vector<Joint> joints;  ///< parents always come before their children

  int size() const { return static_cast<int>(joints.size()); }
  /// Joints that are not end sites.
  int joint_count() const;
  /// Index of the joint with this name, or -1.
  int find(std::string_view name) const;
  std::vector<int> children(int joint) const;
  /// Throws InvalidArgument when parents do not precede children or names repeat.
  void validate() const;
};

}  // namespace mg
