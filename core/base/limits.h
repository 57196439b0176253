#pragma once
// What a recording can plausibly be. Each reader refuses a file outside these bounds where it
// reads the value, naming the file and the place, so that a small file cannot ask for gigabytes
// later: a rate of 1e-3 Hz, or two samples a million seconds apart, would otherwise make the
// resampling to the database rate allocate frames by the billion.
#include <cstddef>

namespace mg {

/// Frame and sample rates of motion capture and worn sensors (mocap runs at 30 to 2000 Hz,
/// accelerometers up to a few kHz).
inline constexpr double kMinCaptureRateHz = 1.0;
inline constexpr double kMaxCaptureRateHz = 10000.0;

/// Longest take, and longest sensor recording, in seconds (a studio take lasts minutes; a day's
/// session is split into takes).
inline constexpr double kMaxRecordingSeconds = 6 * 3600.0;

/// Longest pause between two samples of a sensor stream (a radio dropout lasts a second or two;
/// longer is another recording in the same file).
inline constexpr double kMaxSensorGapSeconds = 10.0;

/// Most takes a manifest or a project may list (an hour of mocap is a few hundred takes).
inline constexpr std::size_t kMaxTakes = 20000;
/// Transition reviews one project may hold (a graph of an hour of capture has some 10^5 transitions).
inline constexpr std::size_t kMaxReviews = 2000000;
/// Largest frame a label may name (a take of six hours at 4.6 kHz).
inline constexpr int kMaxLabelFrame = 100'000'000;

/// Most frames a motion graph may span (six hours at 1000 Hz, with room to spare).
inline constexpr int kMaxGraphFrames = 1 << 30;

/// Most columns of a manifest (each one a metadata key of every take).
inline constexpr std::size_t kMaxManifestColumns = 1000;

}  // namespace mg
