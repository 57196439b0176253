#pragma once
// Cao and Kumar's online local search over a motion graph, as published (the `paper` mode):
// a sliding window of the last CSW input sensor frames is compared, with weights 1/CSW, against
// the first CSW stored sensor frames of the destination clip of every way out of the node the
// current clip ends at (its transitions and its self loop). The search runs while the first
// half of the current clip plays, keeping the minimum d_min; at the middle frame the best way
// is taken if d_min is under the threshold, else a jump into a default ring if the node has
// one, else the self loop. The chosen way is followed when the clip ends.
//
// Time runs in database frames: one input frame per step (sensor sites in the database's
// order, g), one frame of the graph played per step.
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "core/runtime/local_search.h"

namespace mg {

class PaperSearch final : public LocalSearch {
 public:
  /// The graph and the database it was built from (sensor frames per database frame).
  /// Throws InvalidArgument when they do not match, the graph has no clip to play or a
  /// parameter is out of range.
  PaperSearch(const MotionGraph& graph, const Database& db, PaperParams params = {});

  /// Starts at a node (its outgoing clip plays from its first frame); -1: the first default
  /// ring's gateway, or the first alive clip when there is no ring.
  void reset(int node = -1) override;
  /// Takes one input frame (db.sensor_count() vectors) and plays one frame.
  /// The published search uses accelerations only; `gyro` is ignored.
  SearchStep step(const Eigen::Vector3f* input, const Eigen::Vector3f* gyro = nullptr) override;
  std::string_view mode() const override { return "paper"; }

  /// d of the current input window against the start of the clip leaving `node`.
  double distance_to(int node) const;
  int current_clip() const { return clip_; }
  const PaperParams& params() const { return params_; }

 private:
  int clip_leaving(int node) const { return ways_.clip_leaving(node); }
  int destination_clip(int edge) const;
  void enter(int clip);

  const MotionGraph& g_;
  const Database& db_;
  PaperParams params_;
  GraphWays ways_;
  std::vector<Eigen::Vector3f> window_;  ///< ring buffer, csw x sensor_count
  std::vector<double> way_min_;          ///< per way out of the current node: its least d so far (the trace's)
  int filled_ = 0, head_ = 0;
  int clip_ = -1, frame_ = -1;
  int chosen_ = -1, best_ = -1;
  double d_min_ = std::numeric_limits<double>::infinity();
  bool decided_ = false;
  SearchRule recognised_ = SearchRule::fell_back;  ///< the rule of the decision at the middle
};

}  // namespace mg
