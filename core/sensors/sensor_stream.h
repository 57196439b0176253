#pragma once
// Samples of one worn inertial sensor: acceleration in g (specific force, so a still sensor reads
// 1 g pointing up) and optionally angular rate in deg/s, both in the sensor's own frame.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace mg {

struct SensorStream {
  std::string name;                       ///< sensor name (file stem or column prefix)
  std::string site;                       ///< joint or marker the sensor is worn on ("" if unknown)
  double rate_hz = 0.0;                   ///< nominal rate; for irregular streams the mean rate
  bool regular = true;                    ///< sample times are start + i / rate_hz (within 1 % of a period)
  std::vector<double> times_s;            ///< one per sample, strictly increasing
  std::vector<Eigen::Vector3d> acc_g;     ///< one per sample
  std::vector<Eigen::Vector3d> gyro_dps;  ///< empty, or one per sample

  int samples() const { return static_cast<int>(times_s.size()); }
  bool has_gyro() const { return !gyro_dps.empty(); }
  double duration_s() const {
    return times_s.size() < 2 ? 0.0 : times_s.back() - times_s.front() + (rate_hz > 0 ? 1.0 / rate_hz : 0.0);
  }
};

/// Sets rate_hz and regular from times_s (median period; regular when every period is within
/// 1 % of it).
void classify_sample_times(SensorStream& s);

}  // namespace mg
