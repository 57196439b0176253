#include "core/review/pruning_summary.h"

#include <algorithm>

#include "core/base/index.h"

namespace mg {

std::vector<const LabelLoss*> PruningSummary::labels_that_lost_clips() const {
  std::vector<const LabelLoss*> out;
  for (const auto& l : labels)
    if (!l.removed_clips.empty()) out.push_back(&l);
  return out;
}

PruningSummary pruning_summary(const MotionGraph& graph) {
  PruningSummary s;
  constexpr int kReasons = static_cast<int>(Removal::rejected) + 1;
  std::vector<PruningGroup> groups(kReasons);
  for (int r = 0; r < kReasons; ++r) groups[ix(r)].reason = static_cast<Removal>(r);
  auto group = [&](Removal r) -> PruningGroup& { return groups[static_cast<std::size_t>(r)]; };
  for (int v = 0; v < static_cast<int>(graph.nodes.size()); ++v) {
    const GraphNode& n = graph.node(v);
    if (n.alive())
      ++s.kept_nodes;
    else
      group(n.removed).nodes.push_back(v);
  }
  for (int i = 0; i < static_cast<int>(graph.edges.size()); ++i) {
    const GraphEdge& e = graph.edge(i);
    // A clip folded into another by a merge or a ring rebuild lost no frames: not counted.
    if (e.kind == EdgeKind::clip && e.removed != Removal::merged && e.removed != Removal::replaced)
      for (const auto& name : e.labels) {
        auto it = std::find_if(s.labels.begin(), s.labels.end(), [&](const LabelLoss& l) { return l.label == name; });
        if (it == s.labels.end()) it = s.labels.insert(s.labels.end(), LabelLoss{name, 0, {}});
        ++it->clips;
        if (!e.alive()) it->removed_clips.push_back(i);
      }
    if (e.alive()) {
      (e.kind == EdgeKind::clip         ? s.kept_clips
       : e.kind == EdgeKind::transition ? s.kept_transitions
                                        : s.kept_self_loops) += 1;
      continue;
    }
    PruningGroup& g = group(e.removed);
    (e.kind == EdgeKind::clip ? g.clips : e.kind == EdgeKind::transition ? g.transitions : g.self_loops).push_back(i);
  }
  for (auto& g : groups)
    if (g.reason != Removal::none && g.total() > 0) s.reasons.push_back(std::move(g));
  return s;
}

}  // namespace mg
