#pragma once
// The input of an evaluation: recorded sensor takes played one after another, as a live user
// would produce them, with real rest between them.
//
// Rest is made from the still parts of the test takes themselves (a take starts and ends with
// the performer standing in the rest pose): every still head and tail of at least
// kMinStillPiece_s is a piece; a rest of R seconds is pieces drawn at random (seeded) among
// those that begin within kRestJoin_g of where the last one ended, joined with a 0.1 s linear
// cross-fade, until R is filled. No sample is invented: what the search sees
// during rest is the sensor noise, tremor and posture of real still standing.
//
// The stream is assembled at the sensors' own rate, low-passed causally (as the live path does,
// kDefaultCutoffHz) and interpolated to the database rate.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/sensors/live_input.h"
#include "core/sensors/sensor_stream.h"

namespace mg {

inline constexpr double kMinStillPiece_s = 0.1;
inline constexpr double kRestJoin_g = 0.05;

/// Still: over a window of window_s around a sample, every acceleration axis stays within
/// acc_range_g of its window mean and the angular rate (when measured) under gyro_dps.
struct StillParams {
  double window_s = 0.2;
  double acc_range_g = 0.05;
  double gyro_dps = 30;
};

/// Samples still at the start and at the end of a stream (0 when it starts or ends moving).
struct StillEnds {
  int head = 0;
  int tail = 0;
};
StillEnds still_ends(const SensorStream& s, const StillParams& p = {});

enum class SegmentKind { action, unknown, rest };

struct StreamSegment {
  SegmentKind kind = SegmentKind::rest;
  std::string take;   ///< test take (empty for rest)
  std::string label;  ///< its action
  int first = 0;      ///< first stream frame
  int frames = 0;
};

struct TestTake {
  std::string name;
  std::string label;
  bool unknown = false;               ///< an action that is not in the database
  std::vector<SensorStream> sensors;  ///< one per database sensor site, in the database's order
};

/// The test takes joined by rest, as the live path sees them (LiveFrames: frames at the stream
/// rate, per site), and which take or rest each stretch of frames is.
struct TestStream : LiveFrames {
  std::vector<StreamSegment> segments;
};

struct StreamParams {
  double rate_hz = 60;     ///< of the stream (the database rate)
  double rest_s = 3.0;     ///< between takes, and before the first
  std::uint64_t seed = 1;  ///< order of the takes and choice of rest pieces
  StillParams still;
};

/// Takes in a seeded random order, rest before each. Throws InvalidArgument when there are no
/// takes, a take lacks a sensor for some site, the sensors' rates differ, or no take has a still
/// piece to make rest from.
TestStream make_test_stream(const std::vector<TestTake>& takes, const StreamParams& params);

}  // namespace mg
