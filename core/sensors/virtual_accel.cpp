#include "core/sensors/virtual_accel.h"

#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/math/units.h"
#include "core/sensors/filter.h"

namespace mg {
namespace {
double auto_cutoff(double rate_hz, double requested) {
  return requested > 0 ? requested : std::min(kDefaultCutoffHz, 0.35 * rate_hz);
}
}  // namespace

std::vector<Eigen::Vector3d> specific_force_g(const std::vector<Eigen::Vector3d>& positions, double rate_hz,
                                              double smoothing_hz) {
  const std::size_t n = positions.size();
  std::vector<Eigen::Vector3d> p = positions;
  const double cutoff = auto_cutoff(rate_hz, smoothing_hz);
  if (n > 3 && cutoff < 0.5 * rate_hz) p = filter_zero_phase(butterworth_lowpass(cutoff, rate_hz, 4), positions);
  std::vector<Eigen::Vector3d> a(n, Eigen::Vector3d::Zero());
  const double r2 = rate_hz * rate_hz;
  for (std::size_t i = 1; i + 1 < n; ++i) a[i] = (p[i + 1] - 2.0 * p[i] + p[i - 1]) * r2;
  if (n >= 3) {
    a[0] = a[1];
    a[n - 1] = a[n - 2];
  }
  for (auto& v : a) v = (v - gravity()) / kStandardGravity;
  return a;
}

SensorStream virtual_accelerometer(const Skeleton& skeleton, const Motion& motion, const VirtualSensorSpec& spec) {
  const int j = skeleton.find(spec.site);
  if (j < 0) throw InvalidArgument("virtual accelerometer: no joint named '" + spec.site + "'");
  std::vector<Eigen::Vector3d> pos(static_cast<std::size_t>(motion.frames));
  std::vector<Eigen::Quaterniond> rot(static_cast<std::size_t>(motion.frames));
  for (int f = 0; f < motion.frames; ++f) {
    const WorldPose pose = forward_kinematics(skeleton, motion, f);
    rot[ix(f)] = pose.rotations[ix(j)];
    pos[ix(f)] = pose.positions[ix(j)] + rot[ix(f)] * spec.offset;
  }
  const auto force = specific_force_g(pos, motion.rate_hz, spec.smoothing_hz);
  SensorStream s;
  s.name = "virtual_" + spec.site;
  s.site = spec.site;
  s.rate_hz = motion.rate_hz;
  s.regular = true;
  for (int f = 0; f < motion.frames; ++f) {
    s.times_s.push_back(f / motion.rate_hz);
    const Eigen::Quaterniond sensor = rot[ix(f)] * spec.orientation;
    s.acc_g.push_back(sensor.conjugate() * force[ix(f)]);
  }
  return s;
}

SensorStream virtual_accelerometer(const MarkerSet& markers, const std::string& marker, double smoothing_hz) {
  const int m = markers.find(marker);
  if (m < 0) throw InvalidArgument("virtual accelerometer: no marker named '" + marker + "'");
  std::vector<Eigen::Vector3d> pos(static_cast<std::size_t>(markers.frames));
  // Bridge gaps linearly between valid samples; hold the first/last valid value at the ends.
  int last = -1;
  for (int f = 0; f < markers.frames; ++f) {
    if (!markers.valid(f, m)) continue;
    pos[ix(f)] = markers.at(f, m);
    for (int g = last + 1; g < f; ++g) {
      const double w = last < 0 ? 1.0 : static_cast<double>(g - last) / (f - last);
      pos[ix(g)] = last < 0 ? markers.at(f, m) : Eigen::Vector3d((1 - w) * markers.at(last, m) + w * markers.at(f, m));
    }
    last = f;
  }
  if (last < 0) throw InvalidArgument("virtual accelerometer: marker '" + marker + "' has no valid sample");
  for (int g = last + 1; g < markers.frames; ++g) pos[ix(g)] = markers.at(last, m);
  SensorStream s;
  s.name = "virtual_" + marker;
  s.site = marker;
  s.rate_hz = markers.rate_hz;
  s.regular = true;
  s.acc_g = specific_force_g(pos, markers.rate_hz, smoothing_hz);
  for (int f = 0; f < markers.frames; ++f) s.times_s.push_back(f / markers.rate_hz);
  return s;
}

}  // namespace mg
