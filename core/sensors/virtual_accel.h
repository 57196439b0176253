#pragma once
// Virtual accelerometers: what a sensor worn at a site would have measured during a motion.
// The specific force is the site's world acceleration minus gravity (so a still sensor reads
// 1 g pointing up), expressed in the sensor's frame, in g.
#include <string>

#include <Eigen/Geometry>

#include "core/mocap/marker_set.h"
#include "core/mocap/motion.h"
#include "core/sensors/sensor_stream.h"

namespace mg {

/// World gravity in our Y-up frame, m/s^2.
inline Eigen::Vector3d gravity() { return {0.0, -9.80665, 0.0}; }

struct VirtualSensorSpec {
  std::string site;                                                 ///< joint (or marker) name
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< sensor frame in the joint's frame
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();                 ///< sensor position in the joint's frame, metres
  /// Positions are low-passed (zero phase) at this cut-off before differentiating; 0 picks
  /// min(10 Hz, 0.35 * frame rate).
  double smoothing_hz = 0;
};

/// One sample per motion frame. Throws InvalidArgument when the site is not a joint.
SensorStream virtual_accelerometer(const Skeleton& skeleton, const Motion& motion, const VirtualSensorSpec& spec);

/// For a marker (no orientation known): the specific force in world axes, one sample per frame;
/// gaps are bridged linearly. Throws InvalidArgument when the marker does not exist.
SensorStream virtual_accelerometer(const MarkerSet& markers, const std::string& marker, double smoothing_hz = 0);

/// Specific force in g from positions sampled at `rate_hz` (metres): smoothing, then central
/// second differences (one-sided at the ends).
std::vector<Eigen::Vector3d> specific_force_g(const std::vector<Eigen::Vector3d>& positions, double rate_hz,
                                              double smoothing_hz);

}  // namespace mg
