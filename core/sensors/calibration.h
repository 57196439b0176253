#pragma once
// Sensor-to-segment calibration: how a worn sensor is turned on its segment, so that measured
// and virtual accelerations can be compared axis by axis (not only by magnitude).
#include <vector>

#include <Eigen/Geometry>

namespace mg {

struct Calibration {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< sensor frame in the segment frame
  double residual_g = 0;                                            ///< RMS of |R m - v| over the samples used, g
  int samples = 0;
};

/// From a still pose: the rotation that turns the measured gravity reaction (sensor frame)
/// onto the expected one (segment frame). Gravity fixes two of the three angles; the turn about
/// the gravity direction is left at its smallest value. Samples are averaged.
Calibration calibrate_still(const std::vector<Eigen::Vector3d>& measured_g,
                            const std::vector<Eigen::Vector3d>& expected_g);

/// From motion: the rotation R minimising sum |R m_i - v_i|^2 (Kabsch / Wahba, by SVD), where m
/// are measured samples in the sensor frame and v the virtual specific force in the segment
/// frame at the same (synchronised) times. Needs motion that excites at least two directions.
Calibration calibrate_motion(const std::vector<Eigen::Vector3d>& measured_g,
                             const std::vector<Eigen::Vector3d>& virtual_g);

}  // namespace mg
