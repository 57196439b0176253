#pragma once
// The Live dock's Calibrate: the performer stands still in the default pose for two seconds and
// each controller's mounting on its site (how it is turned there) comes from its still reading:
// the rotation that turns the gravity it measures onto the gravity the database's sensor at that
// site reads in the default pose (calibrate_still; gravity fixes two of the three angles, the
// turn about gravity is left at its smallest). Live mode then turns every sample by it.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/devices/imu_sample.h"
#include "core/sensors/calibration.h"

namespace mg {

struct MountingCalibration {
  bool ok = false;
  Calibration calibration;  ///< orientation: the controller's frame in the site's (database) frame
  double rms_g = 0;         ///< RMS deviation of the readings from their mean: how still it was
  double mean_g = 0;        ///< |mean reading|: about 1 g when it reads gravity alone
  std::string why;          ///< why it failed ("moved during the 2 s: RMS 0.21 g, at most 0.05")
};

/// Below this RMS deviation (g) the controller counts as still.
inline constexpr double kCalibrationStillG = 0.05;
/// The fewest samples a calibration uses.
inline constexpr std::size_t kCalibrationMinSamples = 20;

/// The mounting from `samples` of a controller held still, against `expected_g` (the database
/// site's reading in the default pose). Fails, saying why, with too few samples, when it moved
/// (RMS deviation over kCalibrationStillG), or when it does not read about 1 g (0.8-1.2 g) or
/// the database expects no gravity there.
MountingCalibration calibrate_mounting(const std::vector<ImuSample>& samples, const Eigen::Vector3d& expected_g);

}  // namespace mg
