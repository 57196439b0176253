#pragma once
// Resampling of sensor streams onto other sample times, and of motions to another frame rate.
#include <span>
#include <vector>

#include "core/mocap/motion.h"
#include "core/sensors/sensor_stream.h"

namespace mg {

/// Values of `s` at `times` (seconds, increasing) by linear interpolation; times before the
/// first or after the last sample take the end values. When the target spacing is coarser than
/// the stream's, the stream is first low-passed (zero phase, 4th order) at 0.45 of the target
/// rate, so that nothing above the new Nyquist frequency folds back.
SensorStream resample(const SensorStream& s, std::span<const double> times);

/// The same motion at `rate_hz`: rotations by slerp, translations linearly; the duration is kept
/// (frames = round(duration * rate)).
Motion resample(const Motion& m, double rate_hz);

/// Linear interpolation of samples y(t) at times u (both increasing), holding the end values.
std::vector<double> interpolate(std::span<const double> t, std::span<const double> y, std::span<const double> u);

}  // namespace mg
