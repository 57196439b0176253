#include "core/graph/graph_build.h"

#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/parallel.h"

namespace mg {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The inverse rigid map: T(b) = R b + t  =>  T^-1(a) = R^T (a - t).
Alignment inverse(const Alignment& a) {
  Alignment r;
  r.theta = -a.theta;
  const double c = std::cos(r.theta), s = std::sin(r.theta);
  r.dx = -(c * a.dx + s * a.dz);
  r.dz = -(-s * a.dx + c * a.dz);
  r.distance = a.distance;
  return r;
}

// D between the k-frame windows starting at s (in take ts) and t (in take tt), frames clamped
// to their takes (where a transition starts or ends at a take boundary: ring and gateway jumps).
Alignment clamped_window(const Database& db, int k, int s, int ts, int t, int tt) {
  const int J = db.point_count();
  const auto& A = db.takes[ix(ts)];
  const auto& B = db.takes[ix(tt)];
  std::vector<Eigen::Vector3f> a, b;
  std::vector<float> w;
  for (int m = 0; m < k; ++m) {
    const int fa = std::clamp(s + m, A.first, A.first + A.frames - 1);
    const int fb = std::clamp(t + m, B.first, B.first + B.frames - 1);
    for (int p = 0; p < J; ++p) {
      a.push_back(db.point(fa, p));
      b.push_back(db.point(fb, p));
      w.push_back(db.weights[ix(p)]);
    }
  }
  return align_point_clouds(a.data(), b.data(), w.data(), static_cast<int>(w.size()));
}

std::vector<std::string> labels_over(const Database& db, int first, int last) {
  std::vector<std::string> out;
  for (const auto& l : db.labels)
    if (l.begin < last && l.end > first && std::find(out.begin(), out.end(), l.name) == out.end())
      out.push_back(l.name);
  return out;
}

// Alive out-edges per node, self loops left out (what cycles are made of).
std::vector<std::vector<int>> successors(const MotionGraph& g) {
  std::vector<std::vector<int>> out(g.nodes.size());
  for (const auto& e : g.edges)
    if (e.alive() && e.kind != EdgeKind::self_loop && e.from != e.to && g.node(e.from).alive() && g.node(e.to).alive())
      out[ix(e.from)].push_back(e.to);
  return out;
}

void remove_edges_of_removed_nodes(MotionGraph& g) {
  for (auto& e : g.edges)
    if (e.alive()) {
      const auto& a = g.node(e.from);
      const auto& b = g.node(e.to);
      if (!a.alive())
        e.removed = a.removed;
      else if (!b.alive())
        e.removed = b.removed;
    }
}

void add_self_loop(MotionGraph& g, int node) {
  GraphEdge e;
  e.kind = EdgeKind::self_loop;
  e.from = e.to = node;
  e.ring = g.node(node).ring >= 0;
  g.add_edge(std::move(e));
}

}  // namespace

std::vector<Candidate> select_candidates(const DistanceEngine& engine, const DistanceScan& scan, double threshold,
                                         int spacing) {
  std::vector<LocalMinimum> below;
  for (const auto& m : scan.minima)
    if (m.distance <= threshold * (1 + 1e-4)) below.push_back(m);
  std::sort(below.begin(), below.end(), [](const LocalMinimum& a, const LocalMinimum& b) {
    return a.distance != b.distance ? a.distance < b.distance : (a.i != b.i ? a.i < b.i : a.j < b.j);
  });
  // Best first; a minimum within `spacing` frames of a kept one in both frames is dropped (flat
  // valleys, such as two still stretches, are full of minima that differ only by noise).
  const int cell = std::max(1, spacing);
  // The kept candidates by grid cell (cell i, cell j packed in 64 bits).
  std::unordered_map<std::uint64_t, std::vector<std::pair<int, int>>> grid;
  const auto key = [](int ci, int cj) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ci)) << 32) | static_cast<std::uint32_t>(cj);
  };
  auto near_kept = [&](const LocalMinimum& m) {
    const int ci = m.i / cell, cj = m.j / cell;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const auto it = grid.find(key(ci + di, cj + dj));
        if (it == grid.end()) continue;
        for (const auto& [a, b] : it->second)
          if (std::abs(a - m.i) < spacing && std::abs(b - m.j) < spacing) return true;
      }
    return false;
  };
  // In batches: the next minima not near a kept one are measured exactly over the threads, then
  // taken in order, each checked again against those kept before it in the batch. The same
  // decisions as taking them one at a time; a few are measured in vain.
  constexpr std::size_t kBatch = 4096;
  std::vector<Candidate> out;
  std::vector<std::size_t> batch;
  std::vector<Alignment> exact;
  for (std::size_t next = 0; next < below.size();) {
    batch.clear();
    for (; next < below.size() && batch.size() < kBatch; ++next)
      if (!near_kept(below[next])) batch.push_back(next);
    exact.resize(batch.size());
    parallel_for(batch.size(), [&](std::size_t b) { exact[b] = engine.pair(below[batch[b]].i, below[batch[b]].j); });
    for (std::size_t b = 0; b < batch.size(); ++b) {
      const LocalMinimum& m = below[batch[b]];
      if (near_kept(m) || exact[b].distance > threshold) continue;
      grid[key(m.i / cell, m.j / cell)].push_back({m.i, m.j});
      out.push_back({m.i, m.j, exact[b]});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Candidate& a, const Candidate& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  return out;
}

MotionGraph make_graph(const Database& db, const std::vector<Candidate>& candidates, const GraphParams& params,
                       double threshold) {
  MotionGraph g;
  g.rate_hz = db.rate_hz;
  g.points = db.points;
  g.params = params;
  g.threshold = threshold;
  for (const auto& t : db.takes) g.takes.push_back({t.name, t.first, t.frames});
  const int k = params.window;

  struct Jump {
    int s, t;  // source cut, target cut
    int source, target;
    Alignment a;
  };
  std::vector<Jump> jumps;
  for (const auto& c : candidates) {
    jumps.push_back({c.i, c.j + k, c.i, c.j, c.alignment});
    jumps.push_back({c.j, c.i + k, c.j, c.i, inverse(c.alignment)});
  }
  std::vector<std::set<int>> cuts(db.takes.size());
  for (std::size_t t = 0; t < db.takes.size(); ++t)
    cuts[t] = {db.takes[t].first, db.takes[t].first + db.takes[t].frames};
  for (const auto& j : jumps) {
    cuts[ix(db.take_of(j.source))].insert(j.s);
    cuts[ix(db.take_of(j.target))].insert(j.t);
  }
  std::vector<std::map<int, int>> node_at(db.takes.size());
  for (std::size_t t = 0; t < db.takes.size(); ++t) {
    int prev = -1;
    for (int c : cuts[t]) {
      const int n = g.add_node(static_cast<int>(t), c);
      node_at[t][c] = n;
      if (prev >= 0) {
        GraphEdge e;
        e.kind = EdgeKind::clip;
        e.from = prev;
        e.to = n;
        e.first = g.node(prev).frame;
        e.last = c;
        e.labels = labels_over(db, e.first, e.last);
        g.add_edge(std::move(e));
        add_self_loop(g, prev);
      }
      prev = n;
    }
  }
  for (const auto& j : jumps) {
    GraphEdge e;
    e.kind = EdgeKind::transition;
    e.from = node_at[ix(db.take_of(j.source))].at(j.s);
    e.to = node_at[ix(db.take_of(j.target))].at(j.t);
    e.source = j.source;
    e.target = j.target;
    e.blend = k;
    e.distance = j.a.distance;
    e.alignment = j.a;
    g.add_edge(std::move(e));
  }
  return g;
}

std::vector<int> strongly_connected_components(const MotionGraph& g, int* count) {
  const auto succ = successors(g);
  const int n = static_cast<int>(g.nodes.size());
  std::vector<int> index(static_cast<std::size_t>(n), -1), low(static_cast<std::size_t>(n), 0),
      comp(static_cast<std::size_t>(n), -1);
  std::vector<char> on_stack(static_cast<std::size_t>(n), 0);
  std::vector<int> stack;
  std::vector<std::pair<int, std::size_t>> call;  // (node, next successor) instead of recursion
  int next_index = 0, components = 0;
  for (int root = 0; root < n; ++root) {
    if (!g.node(root).alive() || index[ix(root)] >= 0) continue;
    call.push_back({root, 0});
    while (!call.empty()) {
      auto& [v, it] = call.back();
      const auto uv = static_cast<std::size_t>(v);
      if (it == 0 && index[uv] < 0) {
        index[uv] = low[uv] = next_index++;
        stack.push_back(v);
        on_stack[uv] = 1;
      }
      if (it < succ[uv].size()) {
        const int w = succ[uv][it++];
        const auto uw = static_cast<std::size_t>(w);
        if (index[uw] < 0)
          call.push_back({w, 0});
        else if (on_stack[uw])
          low[uv] = std::min(low[uv], index[uw]);
        continue;
      }
      if (low[uv] == index[uv]) {
        for (;;) {
          const int w = stack.back();
          stack.pop_back();
          on_stack[ix(w)] = 0;
          comp[ix(w)] = components;
          if (w == v) break;
        }
        ++components;
      }
      const int done = v;
      call.pop_back();
      if (!call.empty()) {
        const auto up = static_cast<std::size_t>(call.back().first);
        low[up] = std::min(low[up], low[ix(done)]);
      }
    }
  }
  if (count) *count = components;
  return comp;
}

PruneReport prune_graph(MotionGraph& g, double threshold, bool per_label) {
  PruneReport r;
  for (auto& e : g.edges)
    if (e.alive() && e.kind == EdgeKind::transition && !e.ring && e.distance > threshold) {
      e.removed = Removal::above_threshold;
      ++r.above_threshold;
    }
  // Dead ends, repeatedly: a node whose every way on is gone.
  const auto succ_of = [&g] {
    std::vector<int> out_degree(g.nodes.size(), 0);
    std::vector<std::vector<int>> pred(g.nodes.size());
    for (const auto& e : g.edges)
      if (e.alive() && e.kind != EdgeKind::self_loop && e.from != e.to && g.node(e.from).alive() &&
          g.node(e.to).alive()) {
        ++out_degree[ix(e.from)];
        pred[ix(e.to)].push_back(e.from);
      }
    return std::pair{out_degree, pred};
  };
  auto [out_degree, pred] = succ_of();
  std::vector<int> queue;
  for (std::size_t v = 0; v < g.nodes.size(); ++v)
    if (g.nodes[v].alive() && g.nodes[v].ring < 0 && out_degree[v] == 0) queue.push_back(static_cast<int>(v));
  while (!queue.empty()) {
    const int v = queue.back();
    queue.pop_back();
    auto& node = g.node(v);
    if (!node.alive()) continue;
    node.removed = Removal::dead_end;
    ++r.dead_end_nodes;
    for (int u : pred[ix(v)]) {
      const auto uu = static_cast<std::size_t>(u);
      if (g.nodes[uu].alive() && --out_degree[uu] == 0 && g.nodes[uu].ring < 0) queue.push_back(u);
    }
  }
  remove_edges_of_removed_nodes(g);

  // Strongly connected parts: keep the largest, and with per_label the largest holding each label.
  int count = 0;
  const auto comp = strongly_connected_components(g, &count);
  std::vector<int> size(static_cast<std::size_t>(count), 0);
  for (std::size_t v = 0; v < g.nodes.size(); ++v)
    if (comp[v] >= 0) ++size[ix(comp[v])];
  std::set<int> keep;
  if (count > 0) keep.insert(static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin()));
  if (per_label) {
    std::map<std::string, int> best;
    for (const auto& e : g.edges) {
      if (!e.alive() || e.kind != EdgeKind::clip) continue;
      const int c = comp[ix(e.from)];
      if (c < 0 || c != comp[ix(e.to)] || size[ix(c)] < 2) continue;
      for (const auto& l : e.labels) {
        auto it = best.find(l);
        if (it == best.end() || size[ix(c)] > size[ix(it->second)]) best[l] = c;
      }
    }
    for (const auto& [label, c] : best) keep.insert(c);
  }
  for (std::size_t v = 0; v < g.nodes.size(); ++v) {
    auto& node = g.nodes[v];
    if (!node.alive()) continue;
    if (node.ring >= 0 || keep.count(comp[v])) {
      ++r.scc_nodes;
      continue;
    }
    node.removed = Removal::outside_scc;
    ++r.outside_scc_nodes;
  }
  r.sccs_kept = static_cast<int>(keep.size());
  remove_edges_of_removed_nodes(g);
  return r;
}

namespace {

// Which nodes have transitions leaving or arriving (their cuts must keep windows valid).
void transition_ends(const MotionGraph& g, std::vector<char>& departs, std::vector<char>& arrives) {
  departs.assign(g.nodes.size(), 0);
  arrives.assign(g.nodes.size(), 0);
  for (const auto& e : g.edges)
    if (e.alive() && e.kind == EdgeKind::transition) {
      departs[ix(e.from)] = 1;
      arrives[ix(e.to)] = 1;
    }
}

// The node of a run to keep: nearest the middle among those whose cut keeps every window valid.
int pick_representative(const MotionGraph& g, const std::vector<int>& run, const std::vector<char>& departs,
                        const std::vector<char>& arrives, int k) {
  const auto& take = g.takes[ix(g.node(run[0]).take)];
  bool any_departs = false, any_arrives = false;
  for (int v : run) {
    any_departs |= departs[ix(v)] != 0;
    any_arrives |= arrives[ix(v)] != 0;
  }
  const int mid = static_cast<int>(run.size()) / 2;
  for (int off = 0; off <= mid + 1; ++off)
    for (int q : {mid - off, mid + off}) {
      if (q < 0 || q >= static_cast<int>(run.size())) continue;
      const int f = g.node(run[ix(q)]).frame;
      if ((!any_departs || f + k <= take.first + take.frames) && (!any_arrives || f - k >= take.first))
        return run[ix(q)];
    }
  return -1;
}

// The alive edges at each node (an edge at both its ends; a self loop once), so that folding a
// run visits the run's own edges rather than every edge of the graph.
std::vector<std::vector<int>> edges_at_nodes(const MotionGraph& g) {
  std::vector<std::vector<int>> at(g.nodes.size());
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    if (!e.alive()) continue;
    at[ix(e.from)].push_back(static_cast<int>(i));
    if (e.to != e.from) at[ix(e.to)].push_back(static_cast<int>(i));
  }
  return at;
}

// Folds a run of consecutive alive nodes of one take into `rep`: the run's inner clips go, the
// clips into and out of the run meet at rep, every transition moves to rep with its distance
// to be recomputed for the new cut (the transitions moved are added to `moved`;
// measure_moved_transitions measures them once every run is folded); jumps inside the run become
// "stay" (the self loop). `at` is edges_at_nodes of the graph (kept true for the edges that move
// to rep). The edges are visited in index order, each changed on its own, so the result is that
// of visiting every edge.
void fold_run(MotionGraph& g, const DistanceEngine& engine, const std::vector<int>& run, int rep,
              std::vector<std::vector<int>>& at, std::vector<int>& moved) {
  const int k = engine.window();
  const int rf = g.node(rep).frame;
  const std::set<int> group(run.begin(), run.end());
  for (int v : run) {
    if (v == rep) continue;
    auto& n = g.node(v);
    n.removed = Removal::merged;
    n.merged_into = rep;
    g.node(rep).merged_frames.push_back(n.frame);
  }
  std::vector<int> touched;
  for (int v : run) touched.insert(touched.end(), at[ix(v)].begin(), at[ix(v)].end());
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  const int gfirst = run.front(), glast = run.back();
  for (int i : touched) {
    auto& e = g.edge(i);
    if (!e.alive()) continue;
    const bool from_in = group.count(e.from) != 0, to_in = group.count(e.to) != 0;
    if (!from_in && !to_in) continue;
    if (e.kind == EdgeKind::clip) {
      if (from_in && to_in)
        e.removed = Removal::merged;  // inside the run
      else if (to_in && e.to == gfirst)
        e.to = rep, e.last = rf;  // into the run
      else if (from_in && e.from == glast)
        e.from = rep, e.first = rf;  // out of the run
    } else if (e.kind == EdgeKind::self_loop) {
      if (e.from != rep) e.removed = Removal::merged;
    } else {
      if (from_in) e.from = rep, e.source = rf;
      if (to_in) e.to = rep, e.target = rf - k;
      if (e.from == e.to && from_in && to_in) {
        e.removed = Removal::merged;
        continue;
      }
      moved.push_back(i);
    }
  }
  auto& kept = at[ix(rep)];
  kept.clear();
  bool has_loop = false;
  for (int i : touched) {
    const auto& e = g.edge(i);
    if (!e.alive() || (e.from != rep && e.to != rep)) continue;
    kept.push_back(i);
    has_loop |= e.kind == EdgeKind::self_loop && e.from == rep;
  }
  if (!has_loop) {
    add_self_loop(g, rep);
    kept.push_back(static_cast<int>(g.edges.size()) - 1);
  }
}

// The distance and alignment of every transition a fold moved, at its final cuts, over the
// machine's threads (an edge moved by two runs is measured once, at the cuts of both). Each
// pair depends on nothing else, so the result is what measuring at every fold gave.
void measure_moved_transitions(MotionGraph& g, const DistanceEngine& engine, std::vector<int> moved) {
  std::sort(moved.begin(), moved.end());
  moved.erase(std::unique(moved.begin(), moved.end()), moved.end());
  parallel_for(moved.size(), [&](std::size_t m) {
    GraphEdge& e = g.edge(moved[m]);
    if (!e.ring && engine.valid(e.source) && engine.valid(e.target)) {
      e.alignment = engine.pair(e.source, e.target);
      e.distance = e.alignment.distance;
    }
  });
}

void drop_duplicate_transitions(MotionGraph& g) {
  std::map<std::pair<int, int>, int> best;
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    auto& e = g.edges[i];
    if (!e.alive() || e.kind != EdgeKind::transition) continue;
    const auto key = std::pair{e.from, e.to};
    auto it = best.find(key);
    if (it == best.end()) {
      best[key] = static_cast<int>(i);
    } else if (e.distance < g.edge(it->second).distance) {
      g.edge(it->second).removed = Removal::merged;
      it->second = static_cast<int>(i);
    } else {
      e.removed = Removal::merged;
    }
  }
}

// Alive, non-ring nodes of each take in frame order.
std::vector<std::vector<int>> nodes_by_take(const MotionGraph& g) {
  std::vector<std::vector<int>> by_take(g.takes.size());
  for (std::size_t v = 0; v < g.nodes.size(); ++v)
    if (g.nodes[v].alive() && g.nodes[v].ring < 0) by_take[ix(g.nodes[v].take)].push_back(static_cast<int>(v));
  for (auto& list : by_take)
    std::sort(list.begin(), list.end(), [&](int a, int b) { return g.node(a).frame < g.node(b).frame; });
  return by_take;
}

}  // namespace

MergeReport merge_similar_nodes(MotionGraph& g, const DistanceEngine& engine, int radius, double tolerance) {
  MergeReport r;
  r.nodes_before = g.alive_nodes();
  r.edges_before = g.alive_edges();
  const int k = engine.window();
  std::vector<char> departs, arrives;
  transition_ends(g, departs, arrives);
  auto at = edges_at_nodes(g);
  std::vector<int> moved;
  const auto by_take = nodes_by_take(g);
  for (std::size_t t = 0; t < g.takes.size(); ++t) {
    const auto& nodes = by_take[t];
    const int first = g.takes[t].first, end = g.takes[t].first + g.takes[t].frames;
    auto frame = [&](int v) { return g.node(v).frame; };
    // Take boundaries stay where they are; only interior cuts merge.
    std::size_t a = 0;
    while (a < nodes.size()) {
      if (frame(nodes[a]) == first || frame(nodes[a]) == end) {
        ++a;
        continue;
      }
      std::size_t b = a + 1;
      while (b < nodes.size() && frame(nodes[b]) != end && frame(nodes[b]) - frame(nodes[a]) <= radius &&
             frame(nodes[b]) + k <= end && frame(nodes[a]) + k <= end &&
             engine.pair(frame(nodes[a]), frame(nodes[b])).distance <= tolerance)
        ++b;
      if (b - a >= 2) {
        const std::vector<int> run(nodes.begin() + static_cast<std::ptrdiff_t>(a),
                                   nodes.begin() + static_cast<std::ptrdiff_t>(b));
        const int rep = pick_representative(g, run, departs, arrives, k);
        if (rep >= 0) {
          fold_run(g, engine, run, rep, at, moved);
          r.merged_nodes += static_cast<int>(run.size()) - 1;
        }
      }
      a = b;
    }
  }
  measure_moved_transitions(g, engine, std::move(moved));
  drop_duplicate_transitions(g);
  r.nodes_after = g.alive_nodes();
  r.edges_after = g.alive_edges();
  return r;
}

int merge_nodes(MotionGraph& g, const DistanceEngine& engine, std::vector<int> nodes) {
  if (nodes.size() < 2) throw InvalidArgument("select at least two nodes to merge");
  for (int v : nodes) {
    if (v < 0 || v >= static_cast<int>(g.nodes.size()) || !g.node(v).alive())
      throw InvalidArgument("node " + std::to_string(v) + " is not in the graph");
    if (g.node(v).ring >= 0) throw InvalidArgument("default-ring nodes do not merge");
  }
  const int take = g.node(nodes[0]).take;
  for (int v : nodes)
    if (g.node(v).take != take) throw InvalidArgument("nodes to merge must lie in one take");
  const auto by_take = nodes_by_take(g);
  const auto& order = by_take[ix(take)];
  std::sort(nodes.begin(), nodes.end(), [&](int a, int b) { return g.node(a).frame < g.node(b).frame; });
  const auto at = std::find(order.begin(), order.end(), nodes[0]);
  if (at == order.end() || static_cast<std::size_t>(order.end() - at) < nodes.size() ||
      !std::equal(nodes.begin(), nodes.end(), at))
    throw InvalidArgument("nodes to merge must follow one another in their take");
  const auto& t = g.takes[ix(take)];
  for (int v : nodes) {
    const int f = g.node(v).frame;
    if (f == t.first || f == t.first + t.frames)
      throw InvalidArgument("the first and last node of a take stay where they are");
  }
  std::vector<char> departs, arrives;
  transition_ends(g, departs, arrives);
  const int rep = pick_representative(g, nodes, departs, arrives, engine.window());
  if (rep < 0) throw InvalidArgument("no node of the selection keeps every transition window inside the take");
  auto edges_at = edges_at_nodes(g);
  std::vector<int> moved;
  fold_run(g, engine, nodes, rep, edges_at, moved);
  measure_moved_transitions(g, engine, std::move(moved));
  drop_duplicate_transitions(g);
  return rep;
}

namespace {
GraphEdge& alive_transition(MotionGraph& g, int edge) {
  if (edge < 0 || edge >= static_cast<int>(g.edges.size())) throw InvalidArgument("no edge " + std::to_string(edge));
  auto& e = g.edge(edge);
  if (e.kind != EdgeKind::transition || !e.alive())
    throw InvalidArgument("edge " + std::to_string(edge) + " is not a transition in the graph");
  return e;
}
}  // namespace

void delete_transition(MotionGraph& g, int edge) { alive_transition(g, edge).removed = Removal::user; }

void reject_transition(MotionGraph& g, int edge) { alive_transition(g, edge).removed = Removal::rejected; }

void restore_transition(MotionGraph& g, int edge) {
  if (edge < 0 || edge >= static_cast<int>(g.edges.size())) throw InvalidArgument("no edge " + std::to_string(edge));
  auto& e = g.edge(edge);
  if (e.removed != Removal::rejected)
    throw InvalidArgument("edge " + std::to_string(edge) + " was not rejected by review");
  e.removed = Removal::none;
}

double pose_tolerance(const Database& db, double rms_m) {
  double w = 0;
  for (float x : db.weights) w += x;
  return w * rms_m * rms_m;
}

namespace {
/// A frame is still when its RMS point speed (after aligning its neighbours) is below this, m/s:
/// a held pose sways by a few cm/s, the slowest deliberate motion moves faster.
constexpr double kStillSpeedMps = 0.1;
/// Still runs are sampled every this fraction of the ring's length.
constexpr int kSamplesPerRun = 4;
/// At most this many samples are grouped (the grouping compares every pair); more are thinned evenly.
constexpr std::size_t kMaxPoseSamples = 400;
/// At most this many default poses, each of a group holding at least 1 / kMinGroupShare of the samples.
constexpr std::size_t kMaxDefaultPoses = 3;
constexpr int kMinGroupShare = 10;
/// Speed given to frames that have no neighbour to compare with (one-frame takes): never still.
constexpr double kNoSpeed = 1e9;
}  // namespace

std::vector<int> pick_default_poses(const Database& db, const PoseDistance& pose, double default_run_s,
                                    double tolerance) {
  const int L = std::max(2, static_cast<int>(std::lround(default_run_s * db.rate_hz)));
  double weight_sum = 0;
  for (float w : db.weights) weight_sum += w;
  // RMS point speed after aligning the neighbouring frames: a performer who sways or turns on
  // the spot in a held pose is still, whatever the heading does.
  std::vector<double> speed(static_cast<std::size_t>(db.frames), kNoSpeed);
  for (const auto& t : db.takes)
    for (int f = t.first; f < t.first + t.frames; ++f) {
      const int a = std::max(t.first, f - 1), b = std::min(t.first + t.frames - 1, f + 1);
      if (a == b) continue;
      speed[ix(f)] = std::sqrt(pose(a, b) / weight_sum) * db.rate_hz / (b - a);
    }
  std::vector<int> samples;
  int slowest = -1;
  double slowest_speed = std::numeric_limits<double>::infinity();
  for (const auto& t : db.takes) {
    int run = 0;
    double sum = 0;
    std::deque<double> window;
    for (int f = t.first; f < t.first + t.frames; ++f) {
      const double v = speed[ix(f)];
      run = v < kStillSpeedMps ? run + 1 : 0;
      if (run >= L && (run - L) % std::max(1, L / kSamplesPerRun) == 0) samples.push_back(f - L / 2);
      window.push_back(v);
      sum += v;
      if (static_cast<int>(window.size()) > L) sum -= window.front(), window.pop_front();
      if (static_cast<int>(window.size()) == L && sum < slowest_speed) slowest_speed = sum, slowest = f - L / 2;
    }
  }
  if (samples.empty()) return slowest >= 0 ? std::vector<int>{slowest} : std::vector<int>{};
  if (samples.size() > kMaxPoseSamples) {
    std::vector<int> thin;
    for (std::size_t i = 0; i < kMaxPoseSamples; ++i) thin.push_back(samples[i * samples.size() / kMaxPoseSamples]);
    samples.swap(thin);
  }
  const std::size_t n = samples.size();
  std::vector<std::vector<char>> close(n, std::vector<char>(n, 0));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b) close[a][b] = close[b][a] = pose(samples[a], samples[b]) <= tolerance;
  std::vector<char> taken(n, 0);
  std::vector<int> poses;
  while (poses.size() < kMaxDefaultPoses) {
    std::size_t best = n;
    int best_count = 0;
    for (std::size_t a = 0; a < n; ++a) {
      if (taken[a]) continue;
      int c = 0;
      for (std::size_t b = 0; b < n; ++b) c += !taken[b] && close[a][b];
      if (c > best_count) best_count = c, best = a;
    }
    if (best == n || (!poses.empty() && best_count * kMinGroupShare < static_cast<int>(n))) break;
    poses.push_back(samples[best]);
    for (std::size_t b = 0; b < n; ++b)
      if (close[best][b]) taken[b] = 1;
  }
  return poses;
}

DefaultRing add_default_ring(MotionGraph& g, const Database& db, const PoseDistance& pose, int default_pose,
                             double run_s, double tolerance) {
  if (default_pose < 0 || default_pose >= db.frames)
    throw InvalidArgument("default pose frame " + std::to_string(default_pose) + " is outside the database");
  const int L = std::max(2, static_cast<int>(std::lround(run_s * db.rate_hz)));
  const int k = g.params.window;
  const auto row = pose.row(default_pose);
  DefaultRing ring;
  ring.pose = default_pose;
  ring.length = L;
  ring.worst_distance = 1e300;
  ring.first = -1;
  for (const auto& t : db.takes) {
    if (t.frames < L) continue;
    std::deque<int> dq;  // sliding maximum of row over [f - L + 1, f]
    for (int f = t.first; f < t.first + t.frames; ++f) {
      while (!dq.empty() && row[ix(dq.back())] <= row[ix(f)]) dq.pop_back();
      dq.push_back(f);
      if (dq.front() <= f - L) dq.pop_front();
      if (f - t.first + 1 >= L) {
        const double worst = row[ix(dq.front())];
        if (worst < ring.worst_distance) ring.worst_distance = worst, ring.first = f - L + 1;
      }
    }
  }
  if (ring.first < 0) throw InvalidArgument("no take has " + std::to_string(L) + " frames for a default-pose ring");
  const int index = static_cast<int>(g.rings.size());
  const int take = g.take_of(ring.first);
  for (int m = 0; m < L; ++m) {
    const int v = g.add_node(take, ring.first + m);
    g.node(v).ring = index;
    ring.nodes.push_back(v);
  }
  g.node(ring.nodes[0]).gateway = true;
  auto transition = [&](int from, int to, int source, int target, bool in_ring) {
    GraphEdge e;
    e.kind = EdgeKind::transition;
    e.from = from;
    e.to = to;
    e.source = source;
    e.target = target;
    e.blend = k;
    e.alignment = clamped_window(db, k, source, g.node(from).take, target, g.node(to).take);
    e.distance = e.alignment.distance;
    e.ring = in_ring;
    g.add_edge(std::move(e));
  };
  for (int m = 0; m + 1 < L; ++m) {
    GraphEdge e;
    e.kind = EdgeKind::clip;
    e.from = ring.nodes[ix(m)];
    e.to = ring.nodes[ix(m) + 1];
    e.first = ring.first + m;
    e.last = ring.first + m + 1;
    e.ring = true;
    e.labels = labels_over(db, e.first, e.last);
    const int from = e.from;
    g.add_edge(std::move(e));
    add_self_loop(g, from);
  }
  const int gateway = ring.nodes[0];
  transition(ring.nodes.back(), gateway, ring.first + L - 1, ring.first - k, true);  // closes the ring

  // In: every clip whose last frame is close to the pose gets a jump to the gateway; a take none
  // of whose clips ends close gets one from the clip end closest to the pose (so that every
  // motion can return to rest; the blend bridges the difference).
  std::set<int> entered, back;
  const std::size_t edges_now = g.edges.size();
  std::map<int, std::pair<float, std::size_t>> closest_end;  // take -> (distance, clip)
  for (std::size_t i = 0; i < edges_now; ++i) {
    const auto e = g.edges[i];
    if (!e.alive() || e.kind != EdgeKind::clip || e.ring || !g.node(e.to).alive()) continue;
    const int of = g.node(e.to).take;
    const float d = row[ix(e.last - 1)];
    auto [it, added] = closest_end.emplace(of, std::make_pair(d, i));
    if (!added && d < it->second.first) it->second = {d, i};
    if (d > tolerance || !entered.insert(e.to).second) continue;
    transition(e.to, gateway, e.last, ring.first - k, false);
    back.insert(of);
  }
  for (const auto& [of, best] : closest_end) {
    const auto e = g.edges[best.second];
    if (back.count(of) || !entered.insert(e.to).second) continue;
    transition(e.to, gateway, e.last, ring.first - k, false);
  }
  // Out: to every node close to the pose with a clip on; the closest three if none is close.
  std::vector<std::pair<float, int>> exits;
  for (std::size_t i = 0; i < edges_now; ++i) {
    const auto& e = g.edges[i];
    if (!e.alive() || e.kind != EdgeKind::clip || e.ring || !g.node(e.from).alive()) continue;
    exits.push_back({row[ix(e.first)], e.from});
  }
  std::sort(exits.begin(), exits.end());
  // Best first, at most one exit per run length of a take (a still stretch of a take has many
  // close nodes; one way into it is enough).
  std::vector<int> targets;
  for (const auto& [d, v] : exits) {
    if (d > tolerance && targets.size() >= 3) break;
    const auto& n = g.node(v);
    const bool near_one = std::any_of(targets.begin(), targets.end(), [&](int u) {
      const auto& o = g.node(u);
      return o.take == n.take && std::abs(o.frame - n.frame) < L;
    });
    if (!near_one) targets.push_back(v);
  }
  // And every take gets a way in, its closest node even when farther than the tolerance: a
  // motion the default pose cannot reach could never be played from it (live control starts and
  // rests there); the blend into it bridges the difference.
  std::set<int> reached;
  for (int v : targets) reached.insert(g.node(v).take);
  for (const auto& [d, v] : exits)
    if (reached.insert(g.node(v).take).second) targets.push_back(v);
  for (int m = 0; m < L; ++m)
    for (int v : targets) {
      const int f = g.node(v).frame;
      transition(ring.nodes[ix(m)], v, ring.first + m, f - k, false);
    }
  g.rings.push_back(ring);
  return ring;
}

void rebuild_default_rings(MotionGraph& g, const Database& db, const PoseDistance& pose,
                           const std::vector<int>& poses) {
  for (auto& n : g.nodes)
    if (n.ring >= 0 && n.alive()) n.removed = Removal::replaced;
  for (auto& e : g.edges)
    if (e.alive() && (e.ring || !g.node(e.from).alive() || !g.node(e.to).alive())) e.removed = Removal::replaced;
  for (auto& n : g.nodes) n.ring = n.removed == Removal::replaced ? -2 : n.ring;  // old rings keep no index
  g.rings.clear();
  g.params.default_poses = poses;
  const double tol = pose_tolerance(db, g.params.default_tolerance_m);
  for (int p : poses) add_default_ring(g, db, pose, p, g.params.default_run_s, tol);
}

BuildResult build_motion_graph(const Database& db, const GraphParams& params,
                               const std::function<bool(std::string_view, double)>& progress) {
  if (params.window < 1) throw InvalidArgument("window must be at least 1 frame");
  BuildResult out;
  auto& st = out.stats;
  const auto t0 = Clock::now();
  auto report = [&](std::string_view stage, double f) {
    if (progress && !progress(stage, f)) throw Cancelled();
  };
  report("distance", 0);
  out.engine = std::make_shared<const DistanceEngine>(db, params.window);
  const DistanceEngine& engine = *out.engine;
  ScanParams sp;
  sp.trivial_gap = std::max(0, static_cast<int>(std::lround(params.trivial_gap_s * db.rate_hz)));
  const auto distance_progress = [&](std::size_t done, std::size_t total) {
    return !progress || progress("distance", static_cast<double>(done) / static_cast<double>(total));
  };
  if (params.approximate) {
    ApproximateParams ap;
    ap.neighbours = params.approximate_neighbours;
    out.scan = approximate_scan(engine, sp, params.threshold, params.threshold_quantile, ap, &st.approximate,
                                distance_progress);
  } else {
    out.scan = scan_distances(engine, sp, distance_progress);
  }
  st.seconds.distance = since(t0);

  auto t = Clock::now();
  report("candidates", 0);
  const double threshold =
      params.threshold > 0 ? params.threshold : out.scan.histogram.quantile(params.threshold_quantile);
  // A graph with a threshold that is no number could not be read back (JSON has no NaN).
  if (!std::isfinite(threshold))
    throw InvalidArgument(
        fmt::format("the transition threshold came out as {} (are the point weights or the motion "
                    "absurdly large?); nothing was written",
                    threshold));
  const auto candidates = select_candidates(engine, out.scan, threshold,
                                            params.candidate_spacing > 0 ? params.candidate_spacing : params.window);
  st.seconds.candidates = since(t);

  t = Clock::now();
  report("graph", 0);
  out.graph = make_graph(db, candidates, params, threshold);
  st.seconds.graph = since(t);

  t = Clock::now();
  report("prune", 0);
  st.prune = prune_graph(out.graph, threshold, params.prune_per_label);
  st.seconds.prune = since(t);

  t = Clock::now();
  report("merge", 0);
  const int radius = params.merge_radius > 0 ? params.merge_radius : std::max(1, params.window / 2);
  const double tolerance = params.merge_tolerance > 0 ? params.merge_tolerance : threshold / 2;
  st.merge = merge_similar_nodes(out.graph, engine, radius, tolerance);
  st.seconds.merge = since(t);

  t = Clock::now();
  report("default", 0);
  const PoseDistance pose(db);
  const double pose_tol = pose_tolerance(db, params.default_tolerance_m);
  std::vector<int> poses = params.default_poses;
  if (poses.empty()) poses = pick_default_poses(db, pose, params.default_run_s, pose_tol);
  out.graph.params.default_poses = poses;
  for (int p : poses)
    st.default_nodes += add_default_ring(out.graph, db, pose, p, params.default_run_s, pose_tol).length;
  st.seconds.default_ = since(t);
  st.seconds.total = since(t0);

  st.frames = db.frames;
  st.joints = db.point_count();
  st.window = params.window;
  st.pairs = out.scan.histogram.total;
  st.candidates = static_cast<int>(candidates.size());
  st.transitions = out.graph.alive_edges(EdgeKind::transition);
  st.nodes = out.graph.alive_nodes();
  st.edges = out.graph.alive_edges();
  st.dead_ends_removed = st.prune.dead_end_nodes;
  st.scc_nodes = st.prune.scc_nodes;
  st.merged_nodes = st.merge.merged_nodes;
  st.threshold = threshold;
  report("done", 1);
  return out;
}

}  // namespace mg
