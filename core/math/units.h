#pragma once
// Units and axes at the edges. Inside Motion Graph Studio every length is in metres and the
// world is right-handed with +Y up (the convention of BVH and Acclaim files). Formats that
// store Z-up data (C3D, Vicon Nexus CSV) are turned at import.
#include <optional>
#include <string_view>

#include <Eigen/Core>

namespace mg {

/// Metres per unit for "mm", "cm", "m", "in", "ft" (case-insensitive). nullopt if unknown.
std::optional<double> length_unit_metres(std::string_view unit);

/// Standard gravity, m/s^2 (used to convert accelerometer data between g and m/s^2).
inline constexpr double kStandardGravity = 9.80665;

/// Right-handed Z-up to right-handed Y-up: a -90 degree turn about X, (x, y, z) -> (x, z, -y).
inline Eigen::Vector3d z_up_to_y_up(const Eigen::Vector3d& p) { return {p.x(), p.z(), -p.y()}; }

}  // namespace mg
