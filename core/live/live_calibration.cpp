#include "core/live/live_calibration.h"

#include <cmath>

#include <fmt/format.h>

namespace mg {

MountingCalibration calibrate_mounting(const std::vector<ImuSample>& samples, const Eigen::Vector3d& expected_g) {
  MountingCalibration out;
  if (samples.size() < kCalibrationMinSamples) {
    out.why = fmt::format("{} samples in the 2 s, at least {} needed", samples.size(), kCalibrationMinSamples);
    return out;
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& s : samples) mean += s.acc_g;
  mean /= static_cast<double>(samples.size());
  double var = 0;
  for (const auto& s : samples) var += (s.acc_g - mean).squaredNorm();
  out.rms_g = std::sqrt(var / static_cast<double>(samples.size()));
  out.mean_g = mean.norm();
  if (out.rms_g > kCalibrationStillG) {
    out.why = fmt::format("moved during the 2 s: RMS {:.3f} g, at most {:.2f}", out.rms_g, kCalibrationStillG);
    return out;
  }
  if (out.mean_g < 0.8 || out.mean_g > 1.2) {
    out.why = fmt::format("reads {:.2f} g at rest, not about 1 g", out.mean_g);
    return out;
  }
  if (expected_g.norm() < 0.5) {
    out.why = fmt::format(
        "the database's sensor at this site reads {:.2f} g in the default pose: no gravity to "
        "turn onto",
        expected_g.norm());
    return out;
  }
  std::vector<Eigen::Vector3d> measured, expected;
  for (const auto& s : samples) {
    measured.push_back(s.acc_g);
    expected.push_back(expected_g);
  }
  out.calibration = calibrate_still(measured, expected);
  out.ok = true;
  return out;
}

}  // namespace mg
