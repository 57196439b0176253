#pragma once
// Building a motion graph from a database, stage by stage: candidates from the distance scan,
// the graph, pruning, merging similar nodes and the default-pose rings. Each stage is its own
// function so that the editor can re-run one (after a threshold change, a deletion, a new
// default pose) and tests can check its invariants.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/database/database.h"
#include "core/graph/approximate_search.h"
#include "core/graph/distance.h"
#include "core/graph/motion_graph.h"

namespace mg {

struct Candidate {
  int i = 0, j = 0;     ///< window starts, i < j
  Alignment alignment;  ///< exact, maps window j onto window i; alignment.distance = D(i, j)
};

/// The scan's local minima at or below the threshold, each with its exact distance and
/// alignment (a minimum whose exact distance is above the threshold is dropped), thinned best
/// first so that no two lie within `spacing` frames of each other in both i and j. Sorted by (i, j).
std::vector<Candidate> select_candidates(const DistanceEngine& engine, const DistanceScan& scan, double threshold,
                                         int spacing);

/// Cuts the takes at the candidates and links them: clips, two transitions per candidate (both
/// directions: D is symmetric) and a self loop at every node with an outgoing clip.
MotionGraph make_graph(const Database& db, const std::vector<Candidate>& candidates, const GraphParams& params,
                       double threshold);

struct PruneReport {
  int above_threshold = 0;  ///< transitions removed for their distance
  int dead_end_nodes = 0;   ///< nodes removed as dead ends (iterated until none is left)
  int outside_scc_nodes = 0;
  int scc_nodes = 0;  ///< nodes kept
  int sccs_kept = 0;
};

/// Removes transitions above `threshold`, then dead ends, then everything outside the largest
/// strongly connected part (per_label: also the largest part holding each label). Iterative
/// Tarjan; self loops do not count as cycles. Ring elements are never removed here.
PruneReport prune_graph(MotionGraph& g, double threshold, bool per_label);

/// The strongly connected components of the alive graph without self loops (iterative Tarjan).
/// comp[node] is the component index or -1 for removed nodes.
std::vector<int> strongly_connected_components(const MotionGraph& g, int* count = nullptr);

struct MergeReport {
  int nodes_before = 0, nodes_after = 0, edges_before = 0, edges_after = 0;
  int merged_nodes = 0;  ///< nodes folded into a neighbour
};

/// Folds runs of nodes of one take that are at most `radius` frames apart and whose windows are
/// within `tolerance` (D) into one node that keeps every transition of the run (with its
/// distance recomputed from the new cut); clips inside a run and duplicate transitions are
/// marked merged.
MergeReport merge_similar_nodes(MotionGraph& g, const DistanceEngine& engine, int radius, double tolerance);

/// Folds the given nodes (consecutive alive nodes of one take, not its first or last, not in a
/// ring) into one, as merge_similar_nodes does for a run. Returns the node kept. Throws
/// InvalidArgument saying why a selection cannot merge.
int merge_nodes(MotionGraph& g, const DistanceEngine& engine, std::vector<int> nodes);

/// Marks an alive transition removed by the user. Throws InvalidArgument for other edges.
void delete_transition(MotionGraph& g, int edge);
/// Marks an alive transition removed as rejected by review; restore_transition puts a rejected
/// one back. Both throw InvalidArgument for an edge they do not apply to.
void reject_transition(MotionGraph& g, int edge);
void restore_transition(MotionGraph& g, int edge);

/// Single-frame pose distance (k = 1), the measure of "close to the default pose".
class PoseDistance {
 public:
  explicit PoseDistance(const Database& db) : engine_(db, 1) {}
  double operator()(int a, int b) const { return engine_.pair(a, b).distance; }
  /// Distances of frame a to every frame.
  std::vector<float> row(int a) const { return engine_.block(a, a + 1, 0, engine_.frames()); }
  const DistanceEngine& engine() const { return engine_; }

 private:
  DistanceEngine engine_;
};

/// Single-frame distance of an RMS point distance (metres): sum of weights x rms^2.
double pose_tolerance(const Database& db, double rms_m);

/// Default poses picked automatically: still frames (RMS point speed below 0.1 m/s after
/// aligning neighbouring frames, so swaying or turning on the spot is still, for at least
/// default_run_s), sampled every quarter run, grouped greedily around the sample that the
/// most other samples are close to (within `tolerance`); one pose per group of at least a tenth
/// of the samples, at most three. Without still frames: the middle of the slowest run.
std::vector<int> pick_default_poses(const Database& db, const PoseDistance& pose, double default_run_s,
                                    double tolerance);

/// Adds a ring for one default pose: the run of round(default_run_s x rate) frames of one take
/// whose worst distance to the pose is least; ring clips between its frames and a closing
/// transition; transitions into the gateway (ring node 0) from every clip end close to the
/// pose (and, for a take with none, from its clip end closest to the pose); transitions from the gateway to the nodes
/// close to the pose that have a clip on (the closest of each run-length stretch of a take; the closest three if none
/// is close), and to the closest node of every take that has none of those, copied to every ring node. Throws
/// InvalidArgument when no take is long enough.
DefaultRing add_default_ring(MotionGraph& g, const Database& db, const PoseDistance& pose, int default_pose,
                             double run_s, double tolerance);

/// Replaces every default ring (old ring elements are marked replaced) by rings for `poses`.
void rebuild_default_rings(MotionGraph& g, const Database& db, const PoseDistance& pose, const std::vector<int>& poses);

struct BuildStats {
  int frames = 0, joints = 0, window = 0;
  std::uint64_t pairs = 0;  ///< non-trivial pairs of valid windows compared
  int candidates = 0, transitions = 0, nodes = 0, edges = 0;
  int dead_ends_removed = 0, scc_nodes = 0, merged_nodes = 0, default_nodes = 0;
  double threshold = 0;
  struct Seconds {
    double distance = 0, candidates = 0, graph = 0, prune = 0, merge = 0, default_ = 0, total = 0;
  } seconds;
  MergeReport merge;
  PruneReport prune;
  ApproximateStats approximate;  ///< when params.approximate: the search's own figures
};

struct BuildResult {
  MotionGraph graph;
  BuildStats stats;
  DistanceScan scan;
  /// The engine the build measured with (at params.window; it refers to the database, which
  /// must outlive it): the editor keeps it for merges and the distance view.
  std::shared_ptr<const DistanceEngine> engine;
};

/// The whole pipeline. `progress(stage, fraction)` may return false to cancel (throws
/// Cancelled); it is called from worker threads during the distance stage.
BuildResult build_motion_graph(const Database& db, const GraphParams& params,
                               const std::function<bool(std::string_view, double)>& progress = {});

}  // namespace mg
