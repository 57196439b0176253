#pragma once
// Low-pass filters for sensor signals and trajectories: Butterworth designs as cascades of
// second-order sections, applied causally (live input) or forward and backward (recorded takes:
// no phase lag, so filtering never shifts a signal in time, which synchronisation relies on).
//
// Defaults (kDefaultCutoffHz, kDefaultOrder): 4th order at 10 Hz. Voluntary human movement has
// almost all of its energy below 10 Hz (arm gestures, sports swings); a worn accelerometer's
// content above that is sensor noise, strap wobble and impacts. The zero-phase version runs the
// filter twice, so its magnitude response is the square of the causal one (-6 dB at the cut-off
// instead of -3 dB) at the same cut-off frequency.
#include <span>
#include <vector>

#include <Eigen/Core>

namespace mg {

inline constexpr double kDefaultCutoffHz = 10.0;
inline constexpr int kDefaultOrder = 4;

/// y = (b0 x + b1 x' + b2 x'') - a1 y' - a2 y'' (a0 normalised to 1).
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

struct LowPass {
  double cutoff_hz = kDefaultCutoffHz;
  double rate_hz = 0;
  int order = kDefaultOrder;
  std::vector<Biquad> sections;
  /// Magnitude of the (single-pass) frequency response at `hz`.
  double gain(double hz) const;
};

/// Butterworth low-pass of even order (2, 4, 6, 8) by the bilinear transform with prewarping.
/// Throws InvalidArgument unless 0 < cutoff < rate / 2.
LowPass butterworth_lowpass(double cutoff_hz, double rate_hz, int order = kDefaultOrder);

std::vector<double> filter_causal(const LowPass& f, std::span<const double> x);
/// Forward-backward filtering with odd-reflection padding at both ends and steady-state
/// initial conditions, so that edges do not ring.
std::vector<double> filter_zero_phase(const LowPass& f, std::span<const double> x);
std::vector<Eigen::Vector3d> filter_causal(const LowPass& f, const std::vector<Eigen::Vector3d>& x);
std::vector<Eigen::Vector3d> filter_zero_phase(const LowPass& f, const std::vector<Eigen::Vector3d>& x);

/// Sample-by-sample causal filter for live 3-axis input (controllers), same design as above.
class StreamingLowPass3 {
 public:
  explicit StreamingLowPass3(LowPass design);
  Eigen::Vector3d step(const Eigen::Vector3d& x);
  void reset();

 private:
  LowPass f_;
  std::vector<Eigen::Vector3d> s1_, s2_;
  bool primed_ = false;
};

}  // namespace mg
