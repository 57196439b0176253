#include "core/sensors/resample.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/sensors/filter.h"

namespace mg {
namespace {

template <typename T>
std::vector<T> interp(std::span<const double> t, const std::vector<T>& y, std::span<const double> u) {
  std::vector<T> out;
  out.reserve(u.size());
  std::size_t i = 0;
  for (double x : u) {
    if (x <= t.front()) {
      out.push_back(y.front());
      continue;
    }
    if (x >= t.back()) {
      out.push_back(y.back());
      continue;
    }
    while (i + 1 < t.size() && t[i + 1] < x) ++i;
    while (i > 0 && t[i] > x) --i;
    const double w = (x - t[i]) / (t[i + 1] - t[i]);
    out.push_back((1.0 - w) * y[i] + w * y[i + 1]);
  }
  return out;
}

}  // namespace

std::vector<double> interpolate(std::span<const double> t, std::span<const double> y, std::span<const double> u) {
  if (t.size() != y.size() || t.empty()) throw InvalidArgument("interpolate: times and values differ in length");
  return interp(t, std::vector<double>(y.begin(), y.end()), u);
}

SensorStream resample(const SensorStream& s, std::span<const double> times) {
  if (s.times_s.empty()) throw InvalidArgument("cannot resample an empty sensor stream");
  SensorStream out;
  out.name = s.name;
  out.site = s.site;
  out.times_s.assign(times.begin(), times.end());
  SensorStream tmp = s;
  if (times.size() >= 2 && s.rate_hz > 0) {
    const double target_rate = static_cast<double>(times.size() - 1) / (times.back() - times.front());
    const double cutoff = 0.45 * target_rate;
    if (target_rate < s.rate_hz && cutoff < 0.5 * s.rate_hz && s.samples() > 3) {
      const LowPass lp = butterworth_lowpass(cutoff, s.rate_hz, 4);
      tmp.acc_g = filter_zero_phase(lp, s.acc_g);
      if (s.has_gyro()) tmp.gyro_dps = filter_zero_phase(lp, s.gyro_dps);
    }
  }
  out.acc_g = interp(s.times_s, tmp.acc_g, times);
  if (s.has_gyro()) out.gyro_dps = interp(s.times_s, tmp.gyro_dps, times);
  classify_sample_times(out);
  return out;
}

Motion resample(const Motion& m, double rate_hz) {
  if (!(rate_hz > 0)) throw InvalidArgument("motion rate must be positive");
  if (m.frames == 0) return Motion(0, m.joints, rate_hz);
  if (!(m.duration_s() <= kMaxRecordingSeconds))
    throw InvalidArgument(
        fmt::format("a motion of {:.0f} s is longer than a take can be ({} s)", m.duration_s(), kMaxRecordingSeconds));
  const int frames = std::max(1, static_cast<int>(std::lround(m.duration_s() * rate_hz)));
  Motion out(frames, m.joints, rate_hz);
  for (int f = 0; f < frames; ++f) {
    const double src = std::min(static_cast<double>(m.frames - 1), f * m.rate_hz / rate_hz);
    const int a = static_cast<int>(std::floor(src));
    const int b = std::min(a + 1, m.frames - 1);
    const double w = src - a;
    for (int j = 0; j < m.joints; ++j) {
      out.rotation(f, j) = m.rotation(a, j).slerp(w, m.rotation(b, j)).normalized();
      out.translation(f, j) = (1.0 - w) * m.translation(a, j) + w * m.translation(b, j);
    }
  }
  return out;
}

}  // namespace mg
