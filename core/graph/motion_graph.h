#pragma once
// The motion graph (Kovar, Gleicher and Pighin 2002, with Cao and Kumar's self loops and
// default-pose ring).
//
// Frames are global database frames. A node sits at a cut of a take: the clip before it ends
// at frame cut - 1, the clip after it starts at cut (cuts run from the take's first frame to
// one past its last). Edges:
//  - clip: the original motion [first, last) of one take, from the node at `first` to the node
//    at `last`, with the labels it overlaps;
//  - transition: from the node at cut s of take A to the node at cut t of take B, blending
//    A[s + m] into B[t - k + m] for m = 0..k-1 (frames clamped to their take), then playing B
//    from t. `source` = s and `target` = t - k are the window starts of the distance D, and the
//    alignment maps window B onto window A;
//  - self_loop: "keep playing the next clip of this take", one per node that has an outgoing
//    clip (Cao and Kumar's local loop, so the search treats it like any other transition).
// Ids are indices and stay stable: pruning, merging and deleting mark elements removed with
// the reason instead of erasing them, so the editor can show what happened and undo it.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/index.h"
#include "core/graph/alignment.h"

namespace mg {

enum class EdgeKind : std::uint8_t { clip, transition, self_loop };

/// Why an element is no longer part of the graph (none: it is).
enum class Removal : std::uint8_t {
  none,
  above_threshold,  ///< transition distance above the quality threshold
  dead_end,         ///< node without a way on, or an edge into or out of one
  outside_scc,      ///< not in a kept strongly connected part
  merged,           ///< node folded into a neighbour, or clip / transition made redundant by that
  user,             ///< deleted in the editor
  replaced,         ///< part of a default ring that was rebuilt
  rejected,         ///< transition rejected by a supervisor's review
};

const char* to_string(EdgeKind k);
const char* to_string(Removal r);
EdgeKind edge_kind_from_string(const std::string& s);
Removal removal_from_string(const std::string& s);

struct GraphNode {
  int take = 0;   ///< index into MotionGraph::takes
  int frame = 0;  ///< global cut frame
  int ring = -1;  ///< default-pose ring it belongs to, -1 for none, -2 for a replaced ring
  bool gateway = false;
  Removal removed = Removal::none;
  int merged_into = -1;            ///< when removed == merged
  std::vector<int> merged_frames;  ///< cuts of the nodes folded into this one (its own first)
  bool alive() const { return removed == Removal::none; }
};

struct GraphEdge {
  EdgeKind kind = EdgeKind::clip;
  int from = 0, to = 0;             ///< node ids
  int first = 0, last = 0;          ///< clip: frames [first, last)
  int source = 0, target = 0;       ///< transition: window starts of D (see above)
  int blend = 0;                    ///< transition: frames blended
  double distance = 0;              ///< transition: D(source, target)
  Alignment alignment;              ///< transition: maps the target window onto the source window
  bool ring = false;                ///< part of a default-pose ring
  std::vector<std::string> labels;  ///< clip: labels it overlaps
  Removal removed = Removal::none;
  bool alive() const { return removed == Removal::none; }
};

struct GraphTake {
  std::string name;
  int first = 0, frames = 0;
};

/// A frame of one of a graph's takes, at the rate the take was recorded.
struct TakeFrame {
  int take = -1;  ///< index into MotionGraph::takes; -1: not a frame of the graph
  int frame = 0;
};

/// The parameters a graph was built with (stored in the graph file).
struct GraphParams {
  int window = 10;                   ///< k, frames at the database rate
  double threshold = 0;              ///< candidate and quality threshold on D; <= 0: use threshold_quantile
  double threshold_quantile = 0.05;  ///< fraction of non-trivial pairs below the threshold
  double trivial_gap_s = 0.5;        ///< same-take pairs closer than this are not candidates
  int candidate_spacing = 0;         ///< candidates closer than this in both frames are thinned; <= 0: window
  bool prune_per_label = true;       ///< also keep the largest strongly connected part holding each label
  /// Candidates from the nearest windows by pose features, the exact D only on those
  /// (approximate_search.h), instead of every pair: for databases too large for N^2.
  bool approximate = false;
  int approximate_neighbours = 64;  ///< at most this many neighbours per window start descents, when approximate
  int merge_radius = 0;             ///< nodes of a take at most this many frames apart may merge; <= 0: window / 2
  double merge_tolerance = 0;       ///< ... when D of their windows is at most this; <= 0: threshold / 2
  double default_run_s = 0.5;       ///< length of the default-pose ring
  /// "Close to the default pose": weighted RMS point distance after alignment, metres.
  double default_tolerance_m = 0.05;
  std::vector<int> default_poses;  ///< global frames; empty: picked automatically
};

struct DefaultRing {
  int pose = 0;               ///< the default pose frame it was built for
  int first = 0, length = 0;  ///< the run of frames [first, first + length)
  double worst_distance = 0;  ///< largest single-frame distance of the run to the pose
  std::vector<int> nodes;     ///< ring nodes in order; nodes[0] is the gateway
};

struct MotionGraph {
  double rate_hz = 60;
  std::vector<std::string> points;
  std::vector<GraphTake> takes;
  GraphParams params;
  double threshold = 0;  ///< the threshold in effect (resolved from the quantile)
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  std::vector<DefaultRing> rings;

  /// Node and edge by id (ids are ints throughout; these spare every caller the cast).
  GraphNode& node(int v) { return nodes[ix(v)]; }
  const GraphNode& node(int v) const { return nodes[ix(v)]; }
  GraphEdge& edge(int e) { return edges[ix(e)]; }
  const GraphEdge& edge(int e) const { return edges[ix(e)]; }

  int add_node(int take, int frame);
  int add_edge(GraphEdge e);
  int alive_nodes() const;
  int alive_edges() const;
  int alive_edges(EdgeKind k) const;
  /// Take index of a global frame.
  int take_of(int frame) const;
  /// The global frame nearest to frame `frame` of the take named `take` recorded at
  /// `take_rate_hz` (the graph's rate when not positive), clamped into the take; -1 when the
  /// graph has no take of that name.
  int global_frame(std::string_view take, int frame, double take_rate_hz) const;
  /// The take of global frame `frame` (clamped into the graph) and the frame of it, at
  /// `take_rate_hz` (the graph's rate when not positive), that shows it; take -1 for a graph
  /// without takes.
  TakeFrame take_frame(int frame, double take_rate_hz) const;
  /// The alive node a node was merged into (following chains), or the node itself.
  int representative(int node) const;
};

}  // namespace mg
