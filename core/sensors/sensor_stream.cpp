#include "core/sensors/sensor_stream.h"

#include <algorithm>
#include <cmath>

namespace mg {

void classify_sample_times(SensorStream& s) {
  if (s.times_s.size() < 2) {
    s.regular = true;
    return;
  }
  std::vector<double> dt(s.times_s.size() - 1);
  for (std::size_t i = 1; i < s.times_s.size(); ++i) dt[i - 1] = s.times_s[i] - s.times_s[i - 1];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  bool regular = median > 0;
  for (double d : dt) regular = regular && std::abs(d - median) <= 0.01 * median;
  s.regular = regular;
  const double span = s.times_s.back() - s.times_s.front();
  s.rate_hz = regular ? 1.0 / median : static_cast<double>(dt.size()) / span;
}

}  // namespace mg
