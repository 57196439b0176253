#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/sensors/filter.h"
#include "core/sensors/resample.h"

namespace mg {
namespace {

std::vector<double> sine(double hz, double rate, int n, double amp = 1.0) {
  std::vector<double> x(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) x[ix(i)] = amp * std::sin(2 * M_PI * hz * i / rate);
  return x;
}

double rms(const std::vector<double>& x, std::size_t from, std::size_t to) {
  double s = 0;
  for (std::size_t i = from; i < to; ++i) s += x[i] * x[i];
  return std::sqrt(s / static_cast<double>(to - from));
}

TEST(Filter, ButterworthResponse) {
  const LowPass f = butterworth_lowpass(10, 100, 4);
  EXPECT_NEAR(f.gain(0), 1.0, 1e-12);
  EXPECT_NEAR(f.gain(10), 1 / std::sqrt(2.0), 1e-9);  // -3 dB at the cut-off
  // 4th order: -24 dB per octave well above the cut-off (bilinear warping makes it steeper).
  EXPECT_LT(f.gain(20), 0.07);
  EXPECT_LT(f.gain(40), 0.002);
}

TEST(Filter, CausalMeasuredAttenuationMatchesTheDesign) {
  const LowPass f = butterworth_lowpass(10, 100, 4);
  for (double hz : {2.0, 10.0, 20.0}) {
    const auto y = filter_causal(f, sine(hz, 100, 2000));
    EXPECT_NEAR(rms(y, 1000, 2000) / (1 / std::sqrt(2.0)), f.gain(hz), 0.01) << hz << " Hz";
  }
}

TEST(Filter, ZeroPhaseHasNoLagAndSquaredGain) {
  const LowPass f = butterworth_lowpass(10, 100, 4);
  const auto x = sine(3, 100, 1000);
  const auto y = filter_zero_phase(f, x);
  const auto yc = filter_causal(f, x);
  // Cross-correlation peak at lag 0 for zero phase, and a real delay for the causal filter.
  auto peak_lag = [&](const std::vector<double>& z) {
    int best = 0;
    double bv = -1e9;
    for (int lag = -10; lag <= 10; ++lag) {
      double s = 0;
      for (int i = 100; i < 900; ++i) s += x[ix(i)] * z[ix(i + lag)];
      if (s > bv) bv = s, best = lag;
    }
    return best;
  };
  EXPECT_EQ(peak_lag(y), 0);
  EXPECT_GE(peak_lag(yc), 2);
  EXPECT_NEAR(rms(y, 100, 900) / (1 / std::sqrt(2.0)), f.gain(3) * f.gain(3), 0.01);
  // No ringing at the edges: a constant stays constant.
  const auto c = filter_zero_phase(f, std::vector<double>(50, 0.98));
  for (double v : c) EXPECT_NEAR(v, 0.98, 1e-9);
}

TEST(Filter, StreamingMatchesBatchCausal) {
  const LowPass f = butterworth_lowpass(5, 50, 4);
  std::vector<Eigen::Vector3d> x;
  for (int i = 0; i < 200; ++i) x.emplace_back(std::sin(i * 0.3), std::cos(i * 0.1), i % 7 == 0 ? 1.0 : 0.0);
  const auto batch = filter_causal(f, x);
  StreamingLowPass3 live(f);
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_LT((live.step(x[i]) - batch[i]).norm(), 1e-12);
}

TEST(Filter, RejectsImpossibleDesigns) {
  EXPECT_THROW(butterworth_lowpass(60, 100), InvalidArgument);
  EXPECT_THROW(butterworth_lowpass(10, 100, 3), InvalidArgument);
  EXPECT_THROW(butterworth_lowpass(0, 100), InvalidArgument);
}

TEST(Resample, DownsamplingRemovesWhatWouldAlias) {
  // 40 Hz tone at 200 Hz, resampled to 50 Hz: it would fold to 10 Hz; the anti-alias filter
  // removes it, while a 5 Hz tone passes.
  SensorStream s;
  s.rate_hz = 200;
  for (int i = 0; i < 2000; ++i) {
    const double t = i / 200.0;
    s.times_s.push_back(t);
    s.acc_g.emplace_back(std::sin(2 * M_PI * 40 * t), std::sin(2 * M_PI * 5 * t), 1.0);
  }
  std::vector<double> times;
  for (int k = 0; k < 500; ++k) times.push_back(k / 50.0);
  const SensorStream r = resample(s, times);
  EXPECT_EQ(r.samples(), 500);
  EXPECT_NEAR(r.rate_hz, 50.0, 1e-9);
  std::vector<double> x, y;
  for (const auto& a : r.acc_g) x.push_back(a.x()), y.push_back(a.y());
  EXPECT_LT(rms(x, 50, 450), 0.02);
  EXPECT_NEAR(rms(y, 50, 450), 1 / std::sqrt(2.0), 0.03);
  EXPECT_NEAR(r.acc_g[100].z(), 1.0, 1e-9);
}

TEST(Resample, MotionKeepsDurationAndInterpolatesRotations) {
  Motion m(3, 1, 10.0);
  m.rotation(0, 0) = Eigen::Quaterniond(Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitY()));
  m.rotation(1, 0) = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  m.rotation(2, 0) = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitY()));
  m.translation(2, 0) = Eigen::Vector3d(1, 0, 0);
  const Motion r = resample(m, 20.0);
  EXPECT_EQ(r.frames, 6);  // 0.3 s at 20 Hz
  EXPECT_NEAR(Eigen::AngleAxisd(r.rotation(1, 0)).angle(), 0.2, 1e-12);
  EXPECT_NEAR(r.translation(3, 0).x(), 0.5, 1e-12);
}

}  // namespace
}  // namespace mg
