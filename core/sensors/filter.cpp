#include "core/sensors/filter.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include "core/base/error.h"

namespace mg {

LowPass butterworth_lowpass(double cutoff_hz, double rate_hz, int order) {
  if (!(rate_hz > 0) || !(cutoff_hz > 0) || !(cutoff_hz < 0.5 * rate_hz))
    throw InvalidArgument("low-pass cut-off must lie between 0 and half the sample rate");
  if (order < 2 || order > 8 || order % 2 != 0) throw InvalidArgument("low-pass order must be 2, 4, 6 or 8");
  LowPass f;
  f.cutoff_hz = cutoff_hz;
  f.rate_hz = rate_hz;
  f.order = order;
  const double w0 = 2.0 * M_PI * cutoff_hz / rate_hz;
  const double cw = std::cos(w0), sw = std::sin(w0);
  for (int k = 0; k < order / 2; ++k) {
    // Butterworth pole pairs: Q_k = 1 / (2 cos((2k + 1) pi / (2N))).
    const double q = 1.0 / (2.0 * std::cos((2 * k + 1) * M_PI / (2.0 * order)));
    const double alpha = sw / (2.0 * q);
    const double a0 = 1.0 + alpha;
    Biquad b;
    b.b0 = (1.0 - cw) / 2.0 / a0;
    b.b1 = (1.0 - cw) / a0;
    b.b2 = b.b0;
    b.a1 = -2.0 * cw / a0;
    b.a2 = (1.0 - alpha) / a0;
    f.sections.push_back(b);
  }
  return f;
}

double LowPass::gain(double hz) const {
  const std::complex<double> z = std::polar(1.0, -2.0 * M_PI * hz / rate_hz);  // z^-1
  std::complex<double> h = 1.0;
  for (const Biquad& b : sections) h *= (b.b0 + b.b1 * z + b.b2 * z * z) / (1.0 + b.a1 * z + b.a2 * z * z);
  return std::abs(h);
}

namespace {

// Direct form II transposed, state initialised to the steady state of a constant input x0
// (each section has unit gain at DC).
template <typename T>
void run(const LowPass& f, std::vector<T>& x, const T& x0) {
  for (const Biquad& b : f.sections) {
    T s1 = (1.0 - b.b0) * x0, s2 = (b.b2 - b.a2) * x0;
    for (T& v : x) {
      const T in = v;
      const T y = b.b0 * in + s1;
      s1 = b.b1 * in - b.a1 * y + s2;
      s2 = b.b2 * in - b.a2 * y;
      v = y;
    }
  }
}

template <typename T>
std::vector<T> zero_phase(const LowPass& f, const std::vector<T>& x) {
  if (x.size() < 2) return x;
  // Pad with an odd reflection about each end: continues the signal's slope instead of
  // jumping, so the start-up transient of each pass lies outside the signal.
  const auto settle = static_cast<std::size_t>(std::ceil(3.0 * f.rate_hz / f.cutoff_hz));
  const std::size_t pad = std::min(x.size() - 1, settle);
  std::vector<T> y;
  y.reserve(x.size() + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) y.push_back(2.0 * x.front() - x[i]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) y.push_back(2.0 * x.back() - x[x.size() - 1 - i]);
  run(f, y, T(y.front()));
  std::reverse(y.begin(), y.end());
  run(f, y, T(y.front()));
  std::reverse(y.begin(), y.end());
  return {y.begin() + static_cast<std::ptrdiff_t>(pad), y.begin() + static_cast<std::ptrdiff_t>(pad + x.size())};
}

}  // namespace

std::vector<double> filter_causal(const LowPass& f, std::span<const double> x) {
  std::vector<double> y(x.begin(), x.end());
  if (!y.empty()) run(f, y, y.front());
  return y;
}

std::vector<double> filter_zero_phase(const LowPass& f, std::span<const double> x) {
  return zero_phase(f, std::vector<double>(x.begin(), x.end()));
}

std::vector<Eigen::Vector3d> filter_causal(const LowPass& f, const std::vector<Eigen::Vector3d>& x) {
  std::vector<Eigen::Vector3d> y = x;
  if (!y.empty()) run(f, y, Eigen::Vector3d(y.front()));
  return y;
}

std::vector<Eigen::Vector3d> filter_zero_phase(const LowPass& f, const std::vector<Eigen::Vector3d>& x) {
  return zero_phase(f, x);
}

StreamingLowPass3::StreamingLowPass3(LowPass design)
    : f_(std::move(design)), s1_(f_.sections.size()), s2_(f_.sections.size()) {}

void StreamingLowPass3::reset() { primed_ = false; }

Eigen::Vector3d StreamingLowPass3::step(const Eigen::Vector3d& x) {
  if (!primed_) {
    for (std::size_t k = 0; k < f_.sections.size(); ++k) {
      s1_[k] = (1.0 - f_.sections[k].b0) * x;
      s2_[k] = (f_.sections[k].b2 - f_.sections[k].a2) * x;
    }
    primed_ = true;
  }
  Eigen::Vector3d v = x;
  for (std::size_t k = 0; k < f_.sections.size(); ++k) {
    const Biquad& b = f_.sections[k];
    const Eigen::Vector3d y = b.b0 * v + s1_[k];
    s1_[k] = b.b1 * v - b.a1 * y + s2_[k];
    s2_[k] = b.b2 * v - b.a2 * y;
    v = y;
  }
  return v;
}

}  // namespace mg
