#pragma once
// What the match search knows of every database frame before the first input arrives: the
// motion class it belongs to (its action label, else its take; -1 rest), whether it is a
// filler's, whether its window is still, the variance of its window (the novelty gate's scale),
// and its time since the onset of the recorded motion it belongs to (the phase rule's clock).
// A free function of the graph, the database and the parameters, so it can be tested alone.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/database/database.h"
#include "core/graph/motion_graph.h"
#include "core/runtime/search_settings.h"

namespace mg {

struct FrameTable {
  int classes = 0;                   ///< motion classes: the labels that are not fillers, else the takes
  std::vector<int> motion;           ///< per frame: motion class, -1 rest (unlabelled, ring, filler)
  std::vector<int> take;             ///< per frame: its take
  std::vector<int> take_first;       ///< per frame: first frame of its take
  std::vector<std::uint8_t> filler;  ///< per frame: a filler motion's (never in a ring)
  std::vector<std::uint8_t> moving;  ///< per frame: its window's RMS deviation reaches still_g
  /// per frame: variance of its window about the window's mean, in the units of d (accelerations
  /// only, and with the rates weighted by gyro_weight)
  std::vector<float> variance_acc, variance_full;
  /// per frame: seconds since the onset of its recorded motion (where the window reaches
  /// onset_g, the input's rule); below the level the time to the next onset in its take,
  /// negative (minus infinity after the last)
  std::vector<float> since_onset;
  std::vector<Eigen::Vector3f> rest_gravity;  ///< per site: the mean over the first ring (else all frames)
};

/// `window` is the input window in database frames. Throws InvalidArgument for a filler that is
/// not a label of the database, or when every label is a filler.
FrameTable make_frame_table(const MotionGraph& graph, const Database& db, const MatchParams& params, int window);
/// Per sensor site: the database's mean reading over the first default-pose ring (every frame
/// when the graph has none), g: what a sensor worn there reads in the default pose.
std::vector<Eigen::Vector3f> rest_gravity(const MotionGraph& graph, const Database& db);

}  // namespace mg
