#pragma once
// Clock synchronisation of a worn sensor with a motion: the time offset (and optionally the
// rate ratio, i.e. clock drift) that lines the measured accelerometer up with a reference,
// usually the virtual accelerometer computed from the motion at the sensor's site.
//
// The compared signal is orientation-free, |a| - 1 g, so it needs no sensor-to-segment
// calibration. Both signals are low-passed (zero phase) to what the slower stream can carry,
// put on a common 100 Hz grid, and cross-correlated with FFTW; every lag is scored by the
// Pearson correlation over the overlapping part (so partial overlaps compare fairly), the peak is
// refined to a fraction of a grid step by a parabola, and the rate ratio is searched coarse to
// fine around 1 (coarse steps small enough that the far end moves by at most 0.1 s per step).
#include <vector>

#include "core/sensors/sensor_stream.h"

namespace mg {

struct SyncOptions {
  double max_offset_s = 2.0;  ///< search offsets in [-max, +max]
  /// Also estimate the rate ratio. Only done when the streams overlap for at least
  /// min_drift_duration_s: over a few seconds a clock error of 1 % moves the far end by less
  /// than one frame, so the ratio cannot be told apart from noise and is left at 1.
  bool estimate_drift = true;
  double min_drift_duration_s = 20.0;
  double max_drift = 0.02;   ///< search ratios in [1 - max, 1 + max]
  double grid_hz = 100.0;    ///< common sampling grid
  double cutoff_hz = 0;      ///< 0: min(8 Hz, 0.35 * the lower of the two rates)
  double min_overlap = 0.5;  ///< of the shorter signal, for a lag to count
};

/// t_reference = rate_ratio * t_sensor + offset_s.
struct SyncResult {
  double offset_s = 0;  ///< seconds to add to the sensor's (ratio-scaled) times
  double rate_ratio = 1;
  bool drift_estimated = false;  ///< false: the ratio was held at 1 (option off, or too short)
  double correlation = 0;        ///< Pearson r of the aligned signals
  double second_peak = 0;        ///< best r at offsets more than 0.25 s away from the chosen one
  double confidence = 0;         ///< correlation - max(0, second_peak), in [0, 1]
  int overlap_samples = 0;       ///< grid samples compared at the chosen offset
};

SyncResult estimate_sync(const SensorStream& measured, const SensorStream& reference, const SyncOptions& options = {});

/// |a| - 1 per sample (g): what estimate_sync compares.
std::vector<double> orientation_free_signal(const SensorStream& s);

/// The stream with its times mapped by t -> rate_ratio * t + offset_s.
SensorStream apply_sync(const SensorStream& s, double offset_s, double rate_ratio = 1.0);

}  // namespace mg
