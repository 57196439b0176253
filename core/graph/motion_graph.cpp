#include "core/graph/motion_graph.h"

#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {

const char* to_string(EdgeKind k) {
  switch (k) {
    case EdgeKind::clip:
      return "clip";
    case EdgeKind::transition:
      return "transition";
    case EdgeKind::self_loop:
      return "self_loop";
  }
  return "clip";
}

const char* to_string(Removal r) {
  switch (r) {
    case Removal::none:
      return "";
    case Removal::above_threshold:
      return "above_threshold";
    case Removal::dead_end:
      return "dead_end";
    case Removal::outside_scc:
      return "outside_scc";
    case Removal::merged:
      return "merged";
    case Removal::user:
      return "user";
    case Removal::replaced:
      return "replaced";
    case Removal::rejected:
      return "rejected";
  }
  return "";
}

EdgeKind edge_kind_from_string(const std::string& s) {
  for (EdgeKind k : {EdgeKind::clip, EdgeKind::transition, EdgeKind::self_loop})
    if (s == to_string(k)) return k;
  throw InvalidArgument("unknown edge kind '" + s + "'");
}

Removal removal_from_string(const std::string& s) {
  for (Removal r : {Removal::none, Removal::above_threshold, Removal::dead_end, Removal::outside_scc, Removal::merged,
                    Removal::user, Removal::replaced, Removal::rejected})
    if (s == to_string(r)) return r;
  throw InvalidArgument("unknown removal reason '" + s + "'");
}

int MotionGraph::add_node(int take, int frame) {
  GraphNode n;
  n.take = take;
  n.frame = frame;
  n.merged_frames = {frame};
  nodes.push_back(std::move(n));
  return static_cast<int>(nodes.size()) - 1;
}

int MotionGraph::add_edge(GraphEdge e) {
  edges.push_back(std::move(e));
  return static_cast<int>(edges.size()) - 1;
}

int MotionGraph::alive_nodes() const {
  return static_cast<int>(std::count_if(nodes.begin(), nodes.end(), [](const GraphNode& n) { return n.alive(); }));
}

int MotionGraph::alive_edges() const {
  return static_cast<int>(std::count_if(edges.begin(), edges.end(), [](const GraphEdge& e) { return e.alive(); }));
}

int MotionGraph::alive_edges(EdgeKind k) const {
  return static_cast<int>(
      std::count_if(edges.begin(), edges.end(), [k](const GraphEdge& e) { return e.alive() && e.kind == k; }));
}

int MotionGraph::take_of(int frame) const {
  const auto it =
      std::upper_bound(takes.begin(), takes.end(), frame, [](int f, const GraphTake& t) { return f < t.first; });
  return static_cast<int>(it - takes.begin()) - 1;
}

int MotionGraph::global_frame(std::string_view take, int frame, double take_rate_hz) const {
  const double rate = take_rate_hz > 0 ? take_rate_hz : rate_hz;
  for (const auto& t : takes)
    if (t.name == take && t.frames > 0)
      return t.first + std::clamp(static_cast<int>(std::lround(frame * rate_hz / rate)), 0, t.frames - 1);
  return -1;
}

TakeFrame MotionGraph::take_frame(int frame, double take_rate_hz) const {
  if (takes.empty()) return {};
  const GraphTake& last = takes.back();
  const int f = std::clamp(frame, takes.front().first, std::max(takes.front().first, last.first + last.frames - 1));
  const int t = std::max(take_of(f), 0);
  const double rate = take_rate_hz > 0 ? take_rate_hz : rate_hz;
  return {t, static_cast<int>(std::lround((f - takes[ix(t)].first) * rate / rate_hz))};
}

int MotionGraph::representative(int node) const {
  int n = node;
  for (std::size_t guard = 0; guard <= nodes.size(); ++guard) {
    const auto& g = nodes[ix(n)];
    if (g.removed != Removal::merged || g.merged_into < 0) return n;
    n = g.merged_into;
  }
  throw InvalidArgument("merge chain of node " + std::to_string(node) + " is a cycle");
}

}  // namespace mg
