#include "core/sensors/live_input.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/limits.h"
#include "core/sensors/filter.h"
#include "core/sensors/resample.h"

namespace mg {

LiveFrames to_live_frames(const std::vector<SensorStream>& streams, double rate_hz) {
  if (streams.empty()) throw InvalidArgument("no sensor stream");
  if (!(rate_hz > 0)) throw InvalidArgument("the frame rate must be positive");
  const SensorStream& first = streams.front();
  for (const auto& s : streams)
    if (s.samples() < 2 || s.samples() != first.samples() || !(s.rate_hz > 0))
      throw InvalidArgument("sensor " + s.name +
                            ": the streams of one recording must have the same samples (at least two)");
  const bool gyro = std::all_of(streams.begin(), streams.end(), [](const SensorStream& s) { return s.has_gyro(); });
  const double rate = first.rate_hz;
  const double cutoff = std::min(kDefaultCutoffHz, 0.45 * std::min(rate, rate_hz));
  const LowPass lp = butterworth_lowpass(cutoff, rate, kDefaultOrder);
  LiveFrames out;
  out.rate_hz = rate_hz;
  out.sites = static_cast<int>(streams.size());
  if (!(first.duration_s() <= kMaxRecordingSeconds))
    throw InvalidArgument(fmt::format("sensor {}: a stream of {:.0f} s is longer than a recording can be ({} s)",
                                      first.name, first.duration_s(), kMaxRecordingSeconds));
  const double t0 = first.times_s.front();
  out.frames = static_cast<int>(std::floor(first.duration_s() * rate_hz));
  std::vector<double> ft(static_cast<std::size_t>(out.frames));
  for (int f = 0; f < out.frames; ++f) ft[ix(f)] = t0 + f / rate_hz;
  out.acc.assign(static_cast<std::size_t>(out.frames) * streams.size(), Eigen::Vector3f::Zero());
  if (gyro) out.gyro.assign(out.acc.size(), Eigen::Vector3f::Zero());
  if (out.frames == 0) return out;
  for (std::size_t s = 0; s < streams.size(); ++s) {
    SensorStream st = streams[s];
    st.acc_g = filter_causal(lp, st.acc_g);
    if (gyro)
      st.gyro_dps = filter_causal(lp, st.gyro_dps);
    else
      st.gyro_dps.clear();
    const SensorStream r = resample(st, ft);
    for (int f = 0; f < out.frames; ++f) {
      const std::size_t k = static_cast<std::size_t>(f) * streams.size() + s;
      out.acc[k] = r.acc_g[ix(f)].cast<float>();
      if (gyro) out.gyro[k] = (r.gyro_dps[ix(f)] * (std::numbers::pi / 180.0)).cast<float>();
    }
  }
  return out;
}

}  // namespace mg
