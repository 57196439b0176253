#pragma once
// What pruning (and the edits after it) took out of a motion graph, reason by reason: the nodes,
// clips, transitions and self loops each reason removed, and the labels whose clips were lost.
// The graph view lists it (a click selects the elements), `mgtool review` prints it and the
// review report shows it.
#include <string>
#include <vector>

#include "core/graph/motion_graph.h"

namespace mg {

/// The elements one reason removed (ids into the graph, ascending).
struct PruningGroup {
  Removal reason = Removal::none;
  std::vector<int> nodes, clips, transitions, self_loops;
  std::size_t total() const { return nodes.size() + clips.size() + transitions.size() + self_loops.size(); }
};

/// One label of the graph's clips: how many clips carry it and which of them were removed.
/// Clips folded into others (merged, or a default ring rebuilt) lost no frames and are not
/// counted.
struct LabelLoss {
  std::string label;
  int clips = 0;                   ///< clips carrying the label, kept or lost
  std::vector<int> removed_clips;  ///< ascending edge ids
};

struct PruningSummary {
  int kept_nodes = 0, kept_clips = 0, kept_transitions = 0, kept_self_loops = 0;
  /// One group per reason that removed anything, in the order of the Removal enum.
  std::vector<PruningGroup> reasons;
  /// Every label of a clip (in order of first appearance), kept or not.
  std::vector<LabelLoss> labels;
  /// The labels that lost at least one clip.
  std::vector<const LabelLoss*> labels_that_lost_clips() const;
};

PruningSummary pruning_summary(const MotionGraph& graph);

}  // namespace mg
