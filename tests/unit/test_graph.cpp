#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <queue>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/database/database.h"
#include "core/database/project.h"
#include "core/demo/demo.h"
#include "core/graph/graph_build.h"
#include "core/graph/graph_file.h"
#include "tests/unit/demo_support.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

using test::demo_database;

const BuildResult& demo_build() {
  static const BuildResult r = build_motion_graph(demo_database(), GraphParams{});
  return r;
}

// Independent strong-connectivity check: forward and backward reachability from one node.
std::set<int> reach(const MotionGraph& g, int start, bool forward) {
  std::set<int> seen{start};
  std::queue<int> q;
  q.push(start);
  while (!q.empty()) {
    const int v = q.front();
    q.pop();
    for (const auto& e : g.edges) {
      if (!e.alive() || e.kind == EdgeKind::self_loop) continue;
      if (!g.node(e.from).alive() || !g.node(e.to).alive()) continue;
      const int a = forward ? e.from : e.to, b = forward ? e.to : e.from;
      if (a == v && seen.insert(b).second) q.push(b);
    }
  }
  return seen;
}

TEST(Graph, ClipsTransitionsAndSelfLoopsAreConsistentBeforePruning) {
  const Database& db = demo_database();
  GraphParams params;
  const DistanceEngine engine(db, params.window);
  ScanParams sp;
  sp.trivial_gap = 30;
  const auto scan = scan_distances(engine, sp);
  const double threshold = scan.histogram.quantile(0.05);
  const auto candidates = select_candidates(engine, scan, threshold, params.window);
  ASSERT_GT(candidates.size(), 200u);
  for (std::size_t a = 0; a < candidates.size(); ++a) {
    EXPECT_LE(candidates[a].alignment.distance, threshold);
    EXPECT_LT(candidates[a].i, candidates[a].j);
    if (a % 50 == 0)  // thinned: no other candidate inside the spacing in both frames
      for (const auto& c : candidates)
        if (&c != &candidates[a]) {
          EXPECT_FALSE(std::abs(c.i - candidates[a].i) < params.window &&
                       std::abs(c.j - candidates[a].j) < params.window);
        }
  }
  const MotionGraph g = make_graph(db, candidates, params, threshold);
  EXPECT_EQ(g.alive_edges(EdgeKind::transition), static_cast<int>(2 * candidates.size()));

  // Every take is covered by its clips, in order, without gaps.
  std::vector<int> covered(static_cast<std::size_t>(db.frames), 0);
  for (const auto& e : g.edges) {
    const auto& from = g.node(e.from);
    const auto& to = g.node(e.to);
    if (e.kind == EdgeKind::clip) {
      EXPECT_EQ(from.frame, e.first);
      EXPECT_EQ(to.frame, e.last);
      EXPECT_EQ(from.take, to.take);
      EXPECT_LT(e.first, e.last);
      for (int f = e.first; f < e.last; ++f) ++covered[ix(f)];
      // Labels: exactly those of the database overlapping the clip.
      std::set<std::string> expected;
      for (const auto& l : db.labels)
        if (l.begin < e.last && l.end > e.first) expected.insert(l.name);
      EXPECT_EQ(std::set<std::string>(e.labels.begin(), e.labels.end()), expected);
    } else if (e.kind == EdgeKind::transition) {
      // Leaves at the source cut, arrives where the blend ends; both windows real and exact.
      EXPECT_EQ(from.frame, e.source);
      EXPECT_EQ(to.frame, e.target + e.blend);
      EXPECT_TRUE(engine.valid(e.source) && engine.valid(e.target));
      EXPECT_NEAR(e.distance, engine.pair(e.source, e.target).distance, 1e-9 * (1 + e.distance));
      EXPECT_LE(e.distance, threshold);
    } else {
      EXPECT_EQ(e.from, e.to);
    }
  }
  for (int f = 0; f < db.frames; ++f) ASSERT_EQ(covered[ix(f)], 1) << "frame " << f;
  // A self loop at exactly the nodes with an outgoing clip.
  std::set<int> with_clip, with_loop;
  for (const auto& e : g.edges) {
    if (e.kind == EdgeKind::clip) with_clip.insert(e.from);
    if (e.kind == EdgeKind::self_loop) {
      EXPECT_TRUE(with_loop.insert(e.from).second);
    }
  }
  EXPECT_EQ(with_clip, with_loop);
  // The reverse transition of a pair carries the inverse alignment: composing both is identity.
  const auto& fwd = g.edge(g.alive_edges(EdgeKind::clip) + g.alive_edges(EdgeKind::self_loop));
  const auto& back = g.edge(g.alive_edges(EdgeKind::clip) + g.alive_edges(EdgeKind::self_loop) + 1);
  ASSERT_EQ(fwd.source, back.target);
  const Eigen::Vector3d p(0.3, 1.0, -0.7);
  const Eigen::Vector3d round_trip = apply_alignment(back.alignment, apply_alignment(fwd.alignment, p));
  EXPECT_NEAR((round_trip - p).norm(), 0, 1e-9);
}

TEST(Graph, PruningLeavesOneStronglyConnectedGraphWithoutDeadEnds) {
  const BuildResult& r = demo_build();
  {
    // Kovar's rule alone (one strongly connected part) on the main graph as pruning left it.
    GraphParams kovar;
    kovar.prune_per_label = false;
    MotionGraph g = build_motion_graph(test::demo_database(), kovar).graph;
    for (auto& n : g.nodes)
      if (n.ring >= 0) n.removed = Removal::user;
    for (auto& e : g.edges)
      if (e.ring || (e.alive() && (g.node(e.from).ring >= 0 || g.node(e.to).ring >= 0))) e.removed = Removal::user;
    int start = -1;
    for (std::size_t v = 0; v < g.nodes.size() && start < 0; ++v)
      if (g.nodes[v].alive()) start = static_cast<int>(v);
    ASSERT_GE(start, 0);
    EXPECT_EQ(static_cast<int>(reach(g, start, true).size()), g.alive_nodes());
    EXPECT_EQ(static_cast<int>(reach(g, start, false).size()), g.alive_nodes());
  }
  // The default also keeps each label's largest part; with the default rings (a way in to and
  // a way back from every take) the whole graph is strongly connected through rest, and every
  // label of the database is still in it.
  const MotionGraph& g = r.graph;
  const int gateway = g.rings.front().nodes.front();
  EXPECT_EQ(static_cast<int>(reach(g, gateway, true).size()), g.alive_nodes());
  EXPECT_EQ(static_cast<int>(reach(g, gateway, false).size()), g.alive_nodes());
  std::set<std::string> labels, kept;
  for (const auto& l : test::demo_database().labels) labels.insert(l.name);
  for (const auto& e : g.edges)
    if (e.alive() && e.kind == EdgeKind::clip) kept.insert(e.labels.begin(), e.labels.end());
  EXPECT_EQ(kept, labels);
  for (std::size_t v = 0; v < g.nodes.size(); ++v)
    if (g.nodes[v].alive()) {
      int out = 0;
      for (const auto& e : g.edges) out += e.alive() && e.from == static_cast<int>(v) && e.kind != EdgeKind::self_loop;
      EXPECT_GT(out, 0) << "node " << v;
    }
  // What pruning removed is marked with its reason, and counted.
  int dead = 0, outside = 0;
  for (const auto& n : r.graph.nodes) {
    dead += n.removed == Removal::dead_end;
    outside += n.removed == Removal::outside_scc;
  }
  EXPECT_EQ(dead, r.stats.dead_ends_removed);
  EXPECT_EQ(outside, r.stats.prune.outside_scc_nodes);
  EXPECT_GT(dead + outside, 0);
  for (const auto& e : r.graph.edges)
    if (!e.alive()) {
      EXPECT_NE(e.removed, Removal::none);
    }
}

TEST(Graph, TarjanNeedsNoRecursionOnALongChain) {
  MotionGraph g;
  g.takes.push_back({"chain", 0, 200001});
  constexpr int n = 200000;
  for (int i = 0; i <= n; ++i) g.add_node(0, i);
  for (int i = 0; i < n; ++i) {
    GraphEdge e;
    e.from = i;
    e.to = i + 1;
    e.first = i;
    e.last = i + 1;
    g.add_edge(e);
  }
  GraphEdge back;
  back.kind = EdgeKind::transition;
  back.from = n;
  back.to = 0;
  g.add_edge(back);
  int count = 0;
  const auto comp = strongly_connected_components(g, &count);
  EXPECT_EQ(count, 1);
  EXPECT_EQ(comp.front(), comp.back());
  // Cut the back edge: 200001 components of one node, and pruning removes every one as a dead end.
  g.edges.back().removed = Removal::user;
  strongly_connected_components(g, &count);
  EXPECT_EQ(count, n + 1);
  const PruneReport pr = prune_graph(g, 1.0, false);
  EXPECT_EQ(pr.dead_end_nodes, n + 1);
  EXPECT_EQ(g.alive_nodes(), 0);
}

TEST(Graph, MergingKeepsEveryTransitionChoice) {
  const Database& db = demo_database();
  GraphParams params;
  const DistanceEngine engine(db, params.window);
  ScanParams sp;
  sp.trivial_gap = 30;
  const auto scan = scan_distances(engine, sp);
  const double threshold = scan.histogram.quantile(0.05);
  MotionGraph g = make_graph(db, select_candidates(engine, scan, threshold, params.window), params, threshold);
  prune_graph(g, threshold, false);
  struct Choice {
    int from, to, target_take, target_frame;
  };
  std::vector<Choice> before;
  for (const auto& e : g.edges)
    if (e.alive() && e.kind == EdgeKind::transition) before.push_back({e.from, e.to, g.node(e.to).take, e.target});
  const MergeReport m = merge_similar_nodes(g, engine, params.window / 2, threshold / 2);
  EXPECT_GT(m.merged_nodes, 0);
  EXPECT_EQ(m.nodes_after, m.nodes_before - m.merged_nodes);
  EXPECT_LT(m.edges_after, m.edges_before);
  for (const auto& c : before) {
    const int a = g.representative(c.from), b = g.representative(c.to);
    ASSERT_TRUE(g.node(a).alive());
    bool found = false;
    if (a == b) {  // the jump now stays in place: the self loop plays on
      for (const auto& e : g.edges) found |= e.alive() && e.kind == EdgeKind::self_loop && e.from == a;
    } else {
      for (const auto& e : g.edges)
        found |= e.alive() && e.kind == EdgeKind::transition && e.from == a && e.to == b &&
                 std::abs(e.target - c.target_frame) <= params.window / 2 + 1;
    }
    EXPECT_TRUE(found) << "choice " << c.from << " -> " << c.to << " lost";
  }
  // The alive clips of every take still run end to end.
  std::map<int, std::vector<std::pair<int, int>>> clips;
  for (const auto& e : g.edges)
    if (e.alive() && e.kind == EdgeKind::clip) clips[g.node(e.from).take].push_back({e.first, e.last});
  for (auto& [take, list] : clips) {
    std::sort(list.begin(), list.end());
    for (std::size_t i = 1; i < list.size(); ++i)
      if (list[i].first != list[i - 1].second) {
        // A gap is only allowed where pruning removed the clip in between.
        bool pruned = false;
        for (const auto& e : g.edges)
          pruned |= e.kind == EdgeKind::clip && !e.alive() && e.removed != Removal::merged &&
                    e.first >= list[i - 1].second && e.last <= list[i].first;
        EXPECT_TRUE(pruned) << "take " << take << " gap " << list[i - 1].second << "-" << list[i].first;
      }
  }
  // Transition distances after merging are exact for the new cuts.
  for (const auto& e : g.edges)
    if (e.alive() && e.kind == EdgeKind::transition) {
      EXPECT_NEAR(e.distance, engine.pair(e.source, e.target).distance, 1e-9 * (1 + e.distance));
    }
}

void check_ring(const MotionGraph& g, const DefaultRing& ring, double tolerance) {
  const int gateway = ring.nodes[0];
  ASSERT_TRUE(g.node(gateway).gateway);
  std::set<int> members(ring.nodes.begin(), ring.nodes.end());
  // A cycle: ring edges from each node lead to the next, the last back to the gateway.
  int v = gateway;
  for (std::size_t step = 0; step < ring.nodes.size(); ++step) {
    int next = -1;
    for (const auto& e : g.edges)
      if (e.alive() && e.ring && e.kind != EdgeKind::self_loop && e.from == v) next = e.to;
    ASSERT_EQ(next, ring.nodes[(step + 1) % ring.nodes.size()]) << "step " << step;
    v = next;
  }
  EXPECT_EQ(v, gateway);
  for (const auto& e : g.edges) {
    if (!e.alive() || e.kind != EdgeKind::transition) continue;
    // Only the gateway is entered from outside the ring.
    if (members.count(e.to) && !members.count(e.from)) {
      EXPECT_EQ(e.to, gateway);
    }
  }
  for (int r : ring.nodes) {
    int exits = 0;
    for (const auto& e : g.edges)
      exits += e.alive() && e.kind == EdgeKind::transition && e.from == r && !members.count(e.to);
    EXPECT_GT(exits, 0) << "ring node " << r << " cannot leave";
  }
  EXPECT_LE(ring.worst_distance, tolerance);
}

TEST(Graph, DefaultRingIsACycleWithOneGatewayAndEveryNodeCanLeave) {
  const BuildResult& r = demo_build();
  const Database& db = demo_database();
  ASSERT_FALSE(r.graph.rings.empty());
  const double tol = pose_tolerance(db, GraphParams{}.default_tolerance_m);
  for (const auto& ring : r.graph.rings) {
    EXPECT_EQ(ring.length, 30);  // 0.5 s at 60 Hz
    check_ring(r.graph, ring, tol);
  }
  // The automatic poses are the demo's three held poses: each still default-pose take has one
  // automatic pose close to it.
  const PoseDistance pose(db);
  ASSERT_EQ(r.graph.params.default_poses.size(), 3u);
  for (const auto& name : demo::default_pose_names()) {
    const auto t =
        std::find_if(db.takes.begin(), db.takes.end(), [&](const DatabaseTake& d) { return d.name == "demo_" + name; });
    ASSERT_NE(t, db.takes.end());
    int close = 0;
    for (int p : r.graph.params.default_poses) close += pose(p, t->first + t->frames / 2) <= tol;
    EXPECT_EQ(close, 1) << name;
  }
  EXPECT_EQ(r.graph.rings.size(), 3u);
  EXPECT_EQ(r.stats.default_nodes, 90);
}

TEST(Graph, DefaultRingLengthScalesWithTheRate) {
  const Database& db = demo_database(30);
  GraphParams params;
  params.window = 5;
  const auto& t = db.takes.back();  // a still default-pose take
  params.default_poses = {t.first + t.frames / 2};
  const BuildResult r = build_motion_graph(db, params);
  ASSERT_EQ(r.graph.rings.size(), 1u);
  EXPECT_EQ(r.graph.rings[0].length, 15);
  check_ring(r.graph, r.graph.rings[0], pose_tolerance(db, params.default_tolerance_m));
}

// The editor shows a graph's global frame in the take it came from, recorded at its own rate:
// a 120 Hz take in a 60 Hz graph has two of its frames per graph frame.
TEST(Graph, GlobalFramesMapToTheirTakesFramesAtTheTakesRate) {
  MotionGraph g;
  g.rate_hz = 60;
  g.takes = {{"walk", 0, 100}, {"run", 100, 50}};
  EXPECT_EQ(g.global_frame("run", 0, 120), 100);
  EXPECT_EQ(g.global_frame("run", 40, 120), 120);
  EXPECT_EQ(g.global_frame("run", 41, 120), 121) << "20.5 rounds away from zero";
  EXPECT_EQ(g.global_frame("run", 10000, 120), 149) << "clamped into the take";
  EXPECT_EQ(g.global_frame("walk", 30, 0), 30) << "no rate: the graph's";
  EXPECT_EQ(g.global_frame("swim", 3, 60), -1);
  const TakeFrame f = g.take_frame(120, 120);
  EXPECT_EQ(f.take, 1);
  EXPECT_EQ(f.frame, 40);
  EXPECT_EQ(g.take_frame(99, 30).take, 0);
  EXPECT_EQ(g.take_frame(99, 30).frame, 50) << "49.5 rounds up";
  EXPECT_EQ(g.take_frame(-5, 60).frame, 0);
  EXPECT_EQ(g.take_frame(1000, 60).take, 1);
  EXPECT_EQ(g.take_frame(1000, 60).frame, 49);
  // There and back on the demo graph: every frame of every take.
  const MotionGraph& demo = demo_build().graph;
  for (const auto& t : demo.takes)
    for (int k = 0; k < t.frames; k += 7) {
      const TakeFrame back = demo.take_frame(demo.global_frame(t.name, 2 * k, 2 * demo.rate_hz), 2 * demo.rate_hz);
      EXPECT_EQ(demo.takes[ix(back.take)].name, t.name);
      EXPECT_EQ(back.frame, 2 * k);
    }
  EXPECT_EQ(MotionGraph{}.take_frame(3, 60).take, -1);
}

TEST(GraphFile, SavedGraphReloadsIdentically) {
  const BuildResult& r = demo_build();
  const auto dir = test::scratch_dir("graph_file");
  save_graph(r.graph, dir / "g.mggraph");
  const MotionGraph back = load_graph(dir / "g.mggraph");
  EXPECT_TRUE(serialise_graph(back) == read_file(dir / "g.mggraph"));
  EXPECT_TRUE(graph_to_json(back) == graph_to_json(r.graph));
  ASSERT_EQ(back.nodes.size(), r.graph.nodes.size());
  ASSERT_EQ(back.edges.size(), r.graph.edges.size());
  for (std::size_t e = 0; e < back.edges.size(); ++e) {
    EXPECT_EQ(back.edges[e].distance, r.graph.edges[e].distance);
    EXPECT_EQ(back.edges[e].alignment.theta, r.graph.edges[e].alignment.theta);
    EXPECT_EQ(back.edges[e].removed, r.graph.edges[e].removed);
  }
  EXPECT_EQ(back.rings.size(), r.graph.rings.size());
  // Version 1 files (every element a JSON object) still read, and are saved as version 2.
  write_file_atomic(dir / "v1.mggraph", graph_to_json(r.graph));
  const MotionGraph v1 = load_graph(dir / "v1.mggraph");
  EXPECT_TRUE(graph_to_json(v1) == graph_to_json(r.graph));
  save_graph(v1, dir / "v1.mggraph");
  EXPECT_TRUE(read_file(dir / "v1.mggraph") == read_file(dir / "g.mggraph"));
  EXPECT_LT(read_file(dir / "g.mggraph").size() * 4, graph_to_json(r.graph).size());
}

TEST(GraphFile, DamagedFilesNameTheFileAndThePlace) {
  const BuildResult& r = demo_build();
  const auto dir = test::scratch_dir("graph_bad");
  const std::string good = graph_to_json(r.graph);
  auto error_of = [&](const std::string& text) {
    write_file_atomic(dir / "bad.mggraph", text);
    return test::parse_error_of([&] { load_graph(dir / "bad.mggraph"); });
  };
  EXPECT_NE(error_of(good.substr(0, good.size() / 2)).find("bad.mggraph:byte"), std::string::npos);
  std::string wrong_node = good;
  const auto at = wrong_node.find("\"from\":", wrong_node.find("\"edges\""));
  ASSERT_EQ(wrong_node.substr(at, 9), "\"from\":0,");
  wrong_node.replace(at, 8, "\"from\":9999999");
  EXPECT_NE(error_of(wrong_node).find("edge 0: node id out of range"), std::string::npos) << error_of(wrong_node);
  EXPECT_NE(error_of("{\"format\": \"something else\"}").find("not a Motion Graph Studio graph"), std::string::npos);
  // Numbers that are not integers in range (found by fuzz_graph: converting them was undefined).
  EXPECT_NE(error_of("{\"format\": \"motion-graph-studio.graph\", \"format_version\": 44444444444444444441}")
                .find("format_version must be an integer"),
            std::string::npos);  // beyond 64 bits JSON holds it as a float
  EXPECT_NE(error_of("{\"format\": \"motion-graph-studio.graph\", \"format_version\": 4444444444}")
                .find("format_version is out of range"),
            std::string::npos);
  EXPECT_NE(error_of("{\"format\": \"motion-graph-studio.graph\", \"format_version\": 1.5}")
                .find("format_version must be an integer"),
            std::string::npos);
  EXPECT_NE(test::parse_error_of([&] { load_graph(dir / "missing.mggraph"); }).find("missing.mggraph"),
            std::string::npos);
  // A failed load leaves an existing file alone, and a save replaces it whole.
  save_graph(r.graph, dir / "kept.mggraph");
  EXPECT_TRUE(read_file(dir / "kept.mggraph") == serialise_graph(r.graph));
}

// What the searches index without looking (issue 16: an empty ring crashed `play`): a graph
// file whose rings or ring marks do not hold together is refused with the ring or node named.
TEST(GraphFile, RingsThatTheSearchesRelyOnAreChecked) {
  const MotionGraph& good = demo_build().graph;
  ASSERT_FALSE(good.rings.empty());
  const auto dir = test::scratch_dir("graph_rings");
  bool version_1 = true;  // each case in both versions
  auto error_of = [&](const std::function<void(MotionGraph&)>& damage) {
    MotionGraph g = good;
    damage(g);
    write_file_atomic(dir / "bad.mggraph", version_1 ? graph_to_json(g) : serialise_graph(g));
    return test::parse_error_of([&] { load_graph(dir / "bad.mggraph"); });
  };
  const int frames = good.takes.back().first + good.takes.back().frames;
  const int ring_node = good.rings[0].nodes[0];
  const std::pair<std::function<void(MotionGraph&)>, std::string> cases[] = {
      {[](MotionGraph& g) { g.rings[0].nodes.clear(); }, "ring 0: has no nodes"},
      {[](MotionGraph& g) { g.rings[0].length = 0; }, "ring 0: its frames (first"},
      {[](MotionGraph& g) { g.rings[0].first = 100000000; }, "do not lie inside the takes"},
      {[&](MotionGraph& g) { g.rings[0].first = frames - g.rings[0].length + 1; }, "do not lie inside the takes"},
      {[](MotionGraph& g) { g.rings[0].pose = -3; }, "ring 0: pose -3 outside the takes"},
      {[&](MotionGraph& g) { g.node(ring_node).ring = -1; },
       "ring 0: node " + std::to_string(ring_node) + " is not marked as one of its nodes"},
      {[](MotionGraph& g) { g.nodes[0].ring = 99; }, "node 0: ring 99 does not exist"},
      {[](MotionGraph& g) {
         g.nodes[1].removed = Removal::merged;
         g.nodes[1].merged_into = -1;
       },
       "node 1: merged into no other node"},
  };
  for (bool v1 : {true, false}) {
    version_1 = v1;
    for (const auto& [damage, expected] : cases) {
      const std::string error = error_of(damage);
      EXPECT_NE(error.find("bad.mggraph"), std::string::npos) << error;
      EXPECT_NE(error.find(expected), std::string::npos) << error << (v1 ? " (version 1)" : " (version 2)");
    }
  }
}

// Version 2: a header (JSON) and packed columns. Every way of damaging either is refused with
// the file and the part named, and a small file cannot make the reader allocate much.
TEST(GraphFile, DamagedVersion2FilesNameTheFileAndThePart) {
  const MotionGraph& good = demo_build().graph;
  const auto dir = test::scratch_dir("graph_bad_v2");
  const std::string bytes = serialise_graph(good);
  const auto nul = bytes.find('\0');
  ASSERT_NE(nul, std::string::npos);
  const nlohmann::json header = nlohmann::json::parse(bytes.substr(0, nul));
  const std::string payload = bytes.substr(nul + 1);
  EXPECT_EQ(header["format_version"], 2);
  EXPECT_EQ(header["nodes"], good.nodes.size());
  EXPECT_EQ(header["edges"], good.edges.size());
  EXPECT_EQ(header["removed"]["edges"]["outside_scc"],
            std::count_if(good.edges.begin(), good.edges.end(),
                          [](const GraphEdge& e) { return e.removed == Removal::outside_scc; }));
  auto error_of = [&](const std::string& file) {
    write_file_atomic(dir / "bad.mggraph", file);
    return test::parse_error_of([&] { load_graph(dir / "bad.mggraph"); });
  };
  auto with_header = [&](const std::function<void(nlohmann::json&)>& edit, const std::string& tail) {
    nlohmann::json h = header;
    edit(h);
    return h.dump() + std::string(1, '\0') + tail;
  };
  // Where each column starts in the payload.
  std::map<std::string, std::pair<std::size_t, std::size_t>> at;
  for (std::size_t off = 0; const auto& c : header["columns"]) {
    at[c["name"].get<std::string>()] = {off, c["bytes"].get<std::size_t>()};
    off += c["bytes"].get<std::size_t>();
  }
  std::string flipped = payload;
  flipped[at["transition.distance"].first + at["transition.distance"].second / 2] ^= 0x55;
  const std::pair<std::string, std::string> cases[] = {
      {with_header([](nlohmann::json&) {}, payload.substr(0, payload.size() - 10)), "runs past the end of the file"},
      {with_header([](nlohmann::json&) {}, payload + "extra"), "goes on after its last column"},
      {with_header([](nlohmann::json&) {}, flipped), "column transition.distance"},
      {with_header([](nlohmann::json& h) { h["nodes"] = 2000000000; }, payload), "more than a file of"},
      {with_header([](nlohmann::json& h) { h["edges"] = h["edges"].get<int>() - 1; }, payload), "column edge.kind has"},
      {with_header([](nlohmann::json& h) { h["removed"]["nodes"]["merged"] = 1; }, payload),
       "the removed counts do not match"},
      {with_header([](nlohmann::json& h) { h["kinds"] = {"clip"}; }, payload), ": kind code "},
      {with_header([](nlohmann::json& h) { h["labels"] = nlohmann::json::array(); }, payload),
       "is not in the header's labels"},
      {with_header([](nlohmann::json& h) { h["columns"].erase(h["columns"].size() - 1); },
                   payload.substr(0, at["transition.dz"].first)),
       "column transition.dz is missing"},
      {with_header([](nlohmann::json& h) { h["format_version"] = 3; }, payload), "this build reads 1 to 2"},
      // Counts that are no whole numbers (the fuzzer's 3.1e82 rows were undefined behaviour).
      {with_header([](nlohmann::json& h) { h["columns"][0]["rows"] = 3.11111e82; }, payload),
       "rows must be a whole number at or above 0"},
      {with_header([](nlohmann::json& h) { h["columns"][0]["bytes"] = -4; }, payload),
       "bytes must be a whole number at or above 0"},
      {with_header([](nlohmann::json& h) { h["edges"] = 1.5; }, payload), "edges must be a whole number"},
      {bytes.substr(0, nul / 2) + std::string(1, '\0') + payload, "bad.mggraph:byte"},
  };
  for (const auto& [file, expected] : cases) {
    const std::string error = error_of(file);
    EXPECT_NE(error.find("bad.mggraph"), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  }
  // A column's rows that break an element are named by the element.
  MotionGraph wrong = good;
  wrong.edges[5].to = static_cast<int>(wrong.nodes.size()) + 3;
  EXPECT_NE(error_of(serialise_graph(wrong)).find("edge 5: node id out of range"), std::string::npos);
}

TEST(GraphFile, TheFuzzSeedIsAValidGraph) {
  const MotionGraph g = load_graph(std::filesystem::path(MG_FIXTURES_DIR) / "small.mggraph");
  EXPECT_EQ(g.nodes.size(), 8u);
  EXPECT_EQ(g.alive_nodes(), 6);
  EXPECT_EQ(g.representative(3), 2);
  EXPECT_EQ(g.alive_edges(EdgeKind::transition), 6);
  ASSERT_EQ(g.rings.size(), 1u);
  check_ring(g, g.rings[0], 1.0);
  EXPECT_EQ(graph_to_json(graph_from_json(graph_to_json(g), "again")), graph_to_json(g));
}

TEST(GraphBuild, CancelThrowsAndStatsAddUp) {
  const Database& db = demo_database();
  EXPECT_THROW(build_motion_graph(db, GraphParams{}, [](std::string_view stage, double) { return stage != "merge"; }),
               Cancelled);
  const BuildResult& r = demo_build();
  const auto& s = r.stats;
  EXPECT_EQ(s.nodes, r.graph.alive_nodes());
  EXPECT_EQ(s.edges, r.graph.alive_edges());
  EXPECT_EQ(s.merge.nodes_after + s.default_nodes, s.nodes);
  EXPECT_EQ(s.scc_nodes, s.merge.nodes_before);
  EXPECT_GE(s.seconds.total, s.seconds.distance + s.seconds.merge);
  EXPECT_EQ(s.frames, db.frames);
  EXPECT_EQ(s.pairs, r.scan.histogram.total);
}

}  // namespace
}  // namespace mg

namespace mg {
namespace {

TEST(GraphEdit, DeleteMergeAndRebuildTheRings) {
  const Database& db = demo_database();
  MotionGraph g = demo_build().graph;
  const DistanceEngine engine(db, g.params.window);
  // Delete: only alive transitions.
  int t = -1;
  for (std::size_t e = 0; e < g.edges.size() && t < 0; ++e)
    if (g.edges[e].alive() && g.edges[e].kind == EdgeKind::transition && !g.edges[e].ring) t = static_cast<int>(e);
  const int before = g.alive_edges(EdgeKind::transition);
  delete_transition(g, t);
  EXPECT_EQ(g.alive_edges(EdgeKind::transition), before - 1);
  EXPECT_EQ(g.edge(t).removed, Removal::user);
  EXPECT_THROW(delete_transition(g, t), InvalidArgument);
  EXPECT_THROW(delete_transition(g, 0), InvalidArgument);  // a clip

  // Merge two neighbouring interior nodes of a take.
  std::vector<int> take0;
  for (std::size_t v = 0; v < g.nodes.size(); ++v)
    if (g.nodes[v].alive() && g.nodes[v].ring < 0 && g.nodes[v].take == 4) take0.push_back(static_cast<int>(v));
  std::sort(take0.begin(), take0.end(), [&](int a, int b) { return g.node(a).frame < g.node(b).frame; });
  ASSERT_GE(take0.size(), 4u);
  const int nodes_before = g.alive_nodes();
  EXPECT_THROW(merge_nodes(g, engine, {take0[1], take0[3]}), InvalidArgument);  // not neighbours
  // A take's first node stays where it is (the fixture graph still has it).
  {
    MotionGraph small = load_graph(std::filesystem::path(MG_FIXTURES_DIR) / "small.mggraph");
    EXPECT_THROW(merge_nodes(small, engine, {0, 1}), InvalidArgument);
  }
  const int rep = merge_nodes(g, engine, {take0[1], take0[2]});
  EXPECT_TRUE(rep == take0[1] || rep == take0[2]);
  EXPECT_EQ(g.alive_nodes(), nodes_before - 1);

  // Rebuild the rings for one pose: the old ring elements are replaced, the new ring is proper.
  const PoseDistance pose(db);
  const auto& still = db.takes.back();
  rebuild_default_rings(g, db, pose, {still.first + 100});
  ASSERT_EQ(g.rings.size(), 1u);
  check_ring(g, g.rings[0], pose_tolerance(db, g.params.default_tolerance_m));
  int replaced = 0;
  for (const auto& n : g.nodes) replaced += n.removed == Removal::replaced;
  EXPECT_EQ(replaced, 90);
  EXPECT_EQ(graph_to_json(graph_from_json(graph_to_json(g), "x")), graph_to_json(g));
}

// The build up to merging, as build_motion_graph runs it, and the merge's radius and tolerance.
struct BeforeMerge {
  MotionGraph graph;
  int radius = 0;
  double tolerance = 0;
};
BeforeMerge graph_before_merge(const Database& db, const DistanceEngine& engine, const GraphParams& params) {
  ScanParams sp;
  sp.trivial_gap = static_cast<int>(std::lround(params.trivial_gap_s * db.rate_hz));
  const DistanceScan scan = scan_distances(engine, sp, {});
  const double threshold = scan.histogram.quantile(params.threshold_quantile);
  BeforeMerge b;
  const int spacing = params.candidate_spacing > 0 ? params.candidate_spacing : params.window;
  b.graph = make_graph(db, select_candidates(engine, scan, threshold, spacing), params, threshold);
  prune_graph(b.graph, threshold, params.prune_per_label);
  b.radius = std::max(1, params.window / 2);
  b.tolerance = threshold / 2;
  return b;
}

// The merge as first written, independent of the one under test: each run (read back from the
// merged graph's merged_into, in take and frame order) folded by visiting every edge of the
// graph, then the duplicate transitions dropped (the shorter kept, the first on a tie).
void reference_merge(MotionGraph& g, const MotionGraph& merged, const DistanceEngine& engine) {
  std::map<int, std::vector<int>> runs;  // rep -> its run
  for (std::size_t v = 0; v < merged.nodes.size(); ++v)
    if (merged.nodes[v].merged_into >= 0) runs[merged.nodes[v].merged_into].push_back(static_cast<int>(v));
  std::vector<std::pair<int, int>> order;  // (first global frame of the run, rep)
  for (auto& [rep, run] : runs) {
    run.push_back(rep);
    std::sort(run.begin(), run.end(), [&](int a, int b) { return g.node(a).frame < g.node(b).frame; });
    order.push_back({g.node(run.front()).frame, rep});
  }
  std::sort(order.begin(), order.end());
  const int k = engine.window();
  for (const auto& [first_frame, rep] : order) {
    const auto& run = runs[rep];
    const std::set<int> in(run.begin(), run.end());
    const int rf = g.node(rep).frame;
    for (int v : run)
      if (v != rep) {
        g.node(v).removed = Removal::merged;
        g.node(v).merged_into = rep;
        g.node(rep).merged_frames.push_back(g.node(v).frame);
      }
    bool loop = false;
    for (auto& e : g.edges) {
      const bool a = in.count(e.from) != 0, b = in.count(e.to) != 0;
      if (!e.alive() || (!a && !b)) continue;
      if (e.kind == EdgeKind::self_loop) {
        if (e.from != rep) e.removed = Removal::merged;
      } else if (e.kind == EdgeKind::clip) {
        if (a && b)
          e.removed = Removal::merged;
        else if (b && e.to == run.front())
          e.to = rep, e.last = rf;
        else if (a && e.from == run.back())
          e.from = rep, e.first = rf;
      } else {
        if (a) e.from = rep, e.source = rf;
        if (b) e.to = rep, e.target = rf - k;
        if (a && b && e.from == e.to) {
          e.removed = Removal::merged;
        } else if (!e.ring && engine.valid(e.source) && engine.valid(e.target)) {
          e.alignment = engine.pair(e.source, e.target);
          e.distance = e.alignment.distance;
        }
      }
    }
    for (const auto& e : g.edges) loop |= e.alive() && e.kind == EdgeKind::self_loop && e.from == rep;
    if (!loop) {
      GraphEdge e;
      e.kind = EdgeKind::self_loop;
      e.from = e.to = rep;
      g.add_edge(e);
    }
  }
  std::map<std::pair<int, int>, int> kept;
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    auto& e = g.edges[i];
    if (!e.alive() || e.kind != EdgeKind::transition) continue;
    auto [it, fresh] = kept.emplace(std::pair{e.from, e.to}, static_cast<int>(i));
    if (fresh) continue;
    auto& other = g.edge(it->second);
    (e.distance < other.distance ? other : e).removed = Removal::merged;
    if (e.distance < other.distance) it->second = static_cast<int>(i);
  }
}

void expect_merge_matches_the_full_scan(const Database& db) {
  const GraphParams params;
  const DistanceEngine engine(db, params.window);
  const BeforeMerge before = graph_before_merge(db, engine, params);
  MotionGraph merged = before.graph, reference = before.graph;
  const MergeReport r = merge_similar_nodes(merged, engine, before.radius, before.tolerance);
  ASSERT_GT(r.merged_nodes, 10);  // the comparison covers many runs
  reference_merge(reference, merged, engine);
  EXPECT_EQ(merged.edges.size(), reference.edges.size());
  EXPECT_TRUE(graph_to_json(merged) == graph_to_json(reference)) << "the merged graphs differ";
}

TEST(GraphMerge, VisitingEachRunsOwnEdgesGivesTheGraphOfTheFullScanOnTheDemo) {
  expect_merge_matches_the_full_scan(demo_database());
}

TEST(GraphMerge, VisitingEachRunsOwnEdgesGivesTheGraphOfTheFullScanOnUtdMhad) {
  const auto dir = test::scratch_dir("merge_utd");
  const Database db = build_database(project_from_manifest(test::small_utd_manifest(dir, 120)));
  ASSERT_GT(db.frames, 15000);
  expect_merge_matches_the_full_scan(db);
}

}  // namespace
}  // namespace mg
