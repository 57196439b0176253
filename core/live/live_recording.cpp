#include "core/live/live_recording.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/base/index.h"

namespace mg {

namespace {
// `s` at time t: linear between the samples around it, held beyond the ends.
ImuSample at(const std::vector<ImuSample>& s, double t) {
  if (t <= s.front().time_s) return s.front();
  if (t >= s.back().time_s) return s.back();
  const auto hi = std::lower_bound(s.begin(), s.end(), t, [](const ImuSample& x, double v) { return x.time_s < v; });
  const auto lo = hi - 1;
  const double span = hi->time_s - lo->time_s;
  const double u = span > 0 ? (t - lo->time_s) / span : 0.0;
  ImuSample out = *lo;
  out.time_s = t;
  out.acc_g = lo->acc_g + u * (hi->acc_g - lo->acc_g);
  if (lo->gyro_dps && hi->gyro_dps) out.gyro_dps = *lo->gyro_dps + u * (*hi->gyro_dps - *lo->gyro_dps);
  return out;
}
}  // namespace

std::string sites_csv(const std::vector<std::string>& sites, const std::vector<std::vector<ImuSample>>& samples,
                      double t0_s, bool gyro) {
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < sites.size() && i < samples.size(); ++i)
    if (!samples[i].empty()) used.push_back(i);
  std::string out = "time_s";
  for (const std::size_t i : used) {
    out += fmt::format(",{0}_acc_x_g,{0}_acc_y_g,{0}_acc_z_g", sites[i]);
    if (gyro) out += fmt::format(",{0}_gyro_x_dps,{0}_gyro_y_dps,{0}_gyro_z_dps", sites[i]);
  }
  out += '\n';
  if (used.empty()) return out;
  for (const ImuSample& first : samples[used.front()]) {
    out += fmt::format("{:.6f}", first.time_s - t0_s);
    for (const std::size_t i : used) {
      const ImuSample s = i == used.front() ? first : at(samples[i], first.time_s);
      // + 0.0 turns a negative zero into a zero, as samples_csv does.
      out += fmt::format(",{:.6f},{:.6f},{:.6f}", s.acc_g.x() + 0.0, s.acc_g.y() + 0.0, s.acc_g.z() + 0.0);
      if (gyro) {
        const Eigen::Vector3d g = s.gyro_dps.value_or(Eigen::Vector3d::Zero());
        out += fmt::format(",{:.5f},{:.5f},{:.5f}", g.x() + 0.0, g.y() + 0.0, g.z() + 0.0);
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace mg
