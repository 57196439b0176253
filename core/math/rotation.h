#pragma once
// Euler angles <-> quaternions for the axis orders found in mocap files.
//
// Convention: an EulerOrder lists axes outermost first, so order {Z, X, Y} with angles
// (a, b, c) is the rotation Rz(a) * Rx(b) * Ry(c) acting on column vectors. BVH channel lists
// use exactly this reading; Acclaim "axis XYZ" means X is applied first, i.e. order {Z, Y, X}
// (see acclaim_order()).
#include <array>
#include <optional>
#include <string_view>

#include <Eigen/Geometry>

namespace mg {

enum class Axis : std::uint8_t { X = 0, Y = 1, Z = 2 };
using EulerOrder = std::array<Axis, 3>;

inline constexpr double kDegToRad = 0.017453292519943295769;
inline constexpr double kRadToDeg = 57.295779513082320877;

Eigen::Vector3d axis_vector(Axis a);

/// Rotation from angles in radians, outermost axis first.
Eigen::Quaterniond euler_to_quat(const EulerOrder& order, const Eigen::Vector3d& angles_rad);

/// Angles in radians for `order` such that euler_to_quat(order, result) == q. Of the
/// equivalent solutions, returns the one closest to `hint` (angles may leave [-pi, pi] to
/// stay continuous along a motion). Axes must be pairwise distinct.
Eigen::Vector3d quat_to_euler(const EulerOrder& order, const Eigen::Quaterniond& q,
                              const Eigen::Vector3d& hint = Eigen::Vector3d::Zero());

/// Parses "XYZ", "zyx", ... (three distinct axes). Returns nullopt otherwise.
std::optional<EulerOrder> parse_axis_order(std::string_view s);

/// Acclaim reads "XYZ" as X applied first: the outermost-first order is the reverse.
inline EulerOrder acclaim_order(const EulerOrder& written) { return {written[2], written[1], written[0]}; }
/// Acclaim rotation: angles (radians) in the written order, the first written applied first.
inline Eigen::Quaterniond acclaim_rotation(const EulerOrder& written, const Eigen::Vector3d& angles) {
  return euler_to_quat(acclaim_order(written), Eigen::Vector3d(angles[2], angles[1], angles[0]));
}

/// Smallest angle (radians) between two orientations.
double angular_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace mg
