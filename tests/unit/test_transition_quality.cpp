// Transition quality measures (core/review) on cases with known answers: a foot path, a joint
// that turns at a speed that changes, a root whose speed changes; a still performer's
// transition measures nothing, and one whose feet slide by a known speed measures exactly the
// slide the blend plays. On the demo graph every transition is played and measured.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/text.h"
#include "core/graph/graph_build.h"
#include "core/graph/graph_file.h"
#include "core/review/pruning_summary.h"
#include "core/review/review_report.h"
#include "core/review/transition_quality.h"
#include "tests/unit/demo_support.h"

namespace mg {
namespace {

// Root, a leg down to a foot at ground level, and a head: the root at 0.95 m.
Skeleton little_body() {
  Skeleton s;
  s.name = "little";
  s.joints.push_back({"Hips", -1, Eigen::Vector3d(0, 0.95, 0), {}, false});
  s.joints.push_back({"LeftUpLeg", 0, Eigen::Vector3d(0.1, -0.05, 0), {}, false});
  s.joints.push_back({"LeftFoot", 1, Eigen::Vector3d(0, -0.85, 0), {}, false});
  s.joints.push_back({"LeftToe", 2, Eigen::Vector3d(0, -0.05, 0.1), {}, true});
  s.joints.push_back({"Head", 0, Eigen::Vector3d(0, 0.6, 0), {}, false});
  s.joints.push_back({"HeadTop", 4, Eigen::Vector3d(0, 0.1, 0), {}, true});
  return s;
}

// A take of the little body at 60 Hz whose root moves along x at `speed` m/s.
Take sliding_take(const std::string& name, double speed, int frames = 240) {
  Take t;
  t.name = name;
  t.format = "bvh";
  t.skeleton = little_body();
  Motion m(frames, t.skeleton->size(), 60);
  for (int f = 0; f < frames; ++f) m.translation(f, 0) = Eigen::Vector3d(speed * f / 60.0, 0, 0);
  t.motion = m;
  return t;
}

Database database_of(const std::vector<Take>& takes) {
  std::vector<TakeEntry> entries;
  for (const auto& t : takes) {
    TakeEntry e;
    e.name = t.name;
    entries.push_back(e);
  }
  DatabaseParams p;
  p.rate_hz = 60;
  return build_database(takes, entries, p);
}

// One transition by hand: from the cut at global frame s to the cut at t (both in take 0).
MotionGraph one_transition(const Database& db, int s, int t) {
  MotionGraph g;
  g.rate_hz = db.rate_hz;
  g.takes.push_back({db.takes[0].name, 0, db.takes[0].frames});
  const int a = g.add_node(0, s), b = g.add_node(0, t);
  GraphEdge e;
  e.kind = EdgeKind::transition;
  e.from = a;
  e.to = b;
  e.source = s;
  e.target = t;
  e.blend = 10;
  g.add_edge(e);
  return g;
}

TEST(TransitionQuality, FootSkateIsTheHorizontalPathWhilePlanted) {
  std::vector<Eigen::Vector3d> foot;
  for (int f = 0; f <= 10; ++f) foot.emplace_back(0.01 * f, 0.02 * (f % 2), 0);  // 1 cm a frame, bobbing
  std::vector<bool> planted(11, true);
  EXPECT_NEAR(foot_skate_cm(foot, planted, 0, 11), 10.0, 1e-9) << "vertical motion is no skate";
  planted[5] = false;  // the steps 4->5 and 5->6 are not in contact
  EXPECT_NEAR(foot_skate_cm(foot, planted, 0, 11), 8.0, 1e-9);
  EXPECT_NEAR(foot_skate_cm(foot, planted, 7, 11), 4.0, 1e-9) << "only the steps into frames 7..10";
  EXPECT_EQ(foot_skate_cm(foot, std::vector<bool>(11, false), 0, 11), 0.0);
}

TEST(TransitionQuality, AngularVelocityJumpAndRootSpeedChangeOfKnownMotions) {
  const Skeleton s = little_body();
  Motion m(40, s.size(), 60);
  // The head turns about y at 90 deg/s from frame 20 on, still before; the root moves at 1 m/s
  // along x, then 2 m/s along z from frame 30.
  double angle = 0;
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  for (int f = 0; f < 40; ++f) {
    if (f > 20) angle += M_PI / 2 / 60;
    m.rotation(f, 4) = Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()));
    if (f > 0) root += f > 30 ? Eigen::Vector3d(0, 0.5, 2.0 / 60) : Eigen::Vector3d(1.0 / 60, 0, 0);
    m.translation(f, 0) = root;
  }
  EXPECT_NEAR(max_angular_velocity_jump_dps(s, m, 0, 40), 90.0, 1e-6);
  EXPECT_LT(max_angular_velocity_jump_dps(s, m, 23, 40), 1e-6) << "a steady turn has no jump";
  // From (1, 0) to (0, 2) m/s on the floor; the vertical part is not counted.
  EXPECT_NEAR(root_speed_change_mps(m, 0, 40), std::sqrt(5.0), 1e-9);
  EXPECT_LT(root_speed_change_mps(m, 0, 30), 1e-9);
}

TEST(TransitionQuality, AStillPerformerMeasuresNothing) {
  const Database db = database_of({sliding_take("still", 0.0)});
  const MotionGraph g = one_transition(db, 60, 150);
  const PlayedTransition played = play_transition(db, g, 0);
  EXPECT_EQ(played.jump, 60) << "a second of the source before the cut";
  EXPECT_EQ(played.frames[ix(played.jump - 1)], 59);
  EXPECT_EQ(played.frames[ix(played.jump)], 150);
  EXPECT_GE(played.blend, 1);
  EXPECT_EQ(played.motion.frames, played.jump + played.blend + 60);
  const TransitionMeter meter(db);
  ASSERT_EQ(meter.feet(), std::vector<int>{2});
  EXPECT_TRUE(meter.planted(100, 0));
  const TransitionQuality q = meter.measure(played);
  EXPECT_LT(q.foot_skate_cm, 1e-9);
  EXPECT_LT(q.max_angular_velocity_jump_dps, 1e-6);
  EXPECT_LT(q.root_speed_change_mps, 1e-9);
}

TEST(TransitionQuality, AFootSlidingAtAKnownSpeedSkatesThatFar) {
  // 0.2 m/s: slow enough to count as planted. The avatar slides on at that speed through the
  // blend, so each of its blend frames moves the foot 0.2 / 60 m.
  const Database db = database_of({sliding_take("slide", 0.2)});
  const MotionGraph g = one_transition(db, 60, 150);
  const PlayedTransition played = play_transition(db, g, 0);
  const TransitionMeter meter(db);
  const TransitionQuality q = meter.measure(played);
  EXPECT_NEAR(q.foot_skate_cm, played.blend * 0.2 / 60 * 100, 1e-6);
  EXPECT_LT(q.root_speed_change_mps, 1e-6) << "the slide goes on at the same velocity";
  // Fast enough to be a step, not a planted foot: no skate counted.
  const Database fast = database_of({sliding_take("walk", 1.0)});
  const TransitionMeter fast_meter(fast);
  EXPECT_FALSE(fast_meter.planted(100, 0));
  EXPECT_EQ(fast_meter.measure(play_transition(fast, one_transition(fast, 60, 150), 0)).foot_skate_cm, 0.0);
}

TEST(TransitionQuality, EveryTransitionOfTheDemoGraphIsPlayedAndMeasured) {
  const Database& db = test::demo_database();
  const MotionGraph g = build_motion_graph(db, GraphParams{}).graph;
  int transitions = 0;
  for (const auto& e : g.edges) transitions += e.alive() && e.kind == EdgeKind::transition;
  ASSERT_GT(transitions, 100);
  std::size_t calls = 0;
  const auto measured = measure_transitions(db, g, 2, [&](std::size_t done, std::size_t total) {
    ++calls;
    EXPECT_LE(done, total);
    return true;
  });
  ASSERT_EQ(measured.size(), static_cast<std::size_t>(transitions));
  EXPECT_EQ(calls, measured.size());
  double worst_jump = 0;
  int skating = 0;
  for (const auto& m : measured) {
    EXPECT_EQ(g.edge(m.edge).kind, EdgeKind::transition);
    EXPECT_TRUE(std::isfinite(m.quality.foot_skate_cm) && m.quality.foot_skate_cm >= 0);
    EXPECT_TRUE(std::isfinite(m.quality.max_angular_velocity_jump_dps));
    EXPECT_TRUE(std::isfinite(m.quality.root_speed_change_mps));
    worst_jump = std::max(worst_jump, m.quality.max_angular_velocity_jump_dps);
    skating += m.quality.foot_skate_cm > 0.5;
  }
  EXPECT_GT(worst_jump, 0) << "some blend changes how a joint turns";
  // The same transition measured alone gives the same figures (threads share nothing).
  const TransitionMeter meter(db);
  const TransitionQuality alone = meter.measure(play_transition(db, g, measured[7].edge));
  EXPECT_DOUBLE_EQ(alone.foot_skate_cm, measured[7].quality.foot_skate_cm);
  EXPECT_DOUBLE_EQ(alone.max_angular_velocity_jump_dps, measured[7].quality.max_angular_velocity_jump_dps);
  // A stop asked for is honoured.
  EXPECT_THROW(measure_transitions(db, g, 1, [](std::size_t, std::size_t) { return false; }), Cancelled);
  RecordProperty("skating_transitions", skating);
}

// A transition rejected by review is removed with its own reason, kept so through the graph
// file, and put back by restore; neither applies to other edges.
TEST(TransitionQuality, ARejectedTransitionIsRemovedAndRestoredByReview) {
  const Database db = database_of({sliding_take("still", 0.0)});
  MotionGraph g = one_transition(db, 60, 150);
  reject_transition(g, 0);
  EXPECT_EQ(g.edge(0).removed, Removal::rejected);
  EXPECT_THROW(reject_transition(g, 0), InvalidArgument) << "no longer in the graph";
  const MotionGraph reread = graph_from_json(graph_to_json(g), "g.mggraph");
  EXPECT_EQ(reread.edge(0).removed, Removal::rejected);
  EXPECT_NE(graph_to_json(g).find("\"rejected\""), std::string::npos);
  restore_transition(g, 0);
  EXPECT_TRUE(g.edge(0).alive());
  EXPECT_THROW(restore_transition(g, 0), InvalidArgument) << "not rejected";
  delete_transition(g, 0);
  EXPECT_THROW(restore_transition(g, 0), InvalidArgument) << "deleted by hand, not by review";
}

TEST(TransitionQuality, OnlyTransitionsArePlayed) {
  const Database db = database_of({sliding_take("still", 0.0)});
  MotionGraph g = one_transition(db, 60, 150);
  GraphEdge clip;
  clip.kind = EdgeKind::clip;
  clip.first = 0;
  clip.last = 60;
  g.add_edge(clip);
  EXPECT_THROW(play_transition(db, g, 1), InvalidArgument);
  EXPECT_THROW(play_transition(db, g, 5), InvalidArgument);
}

// The pruning summary of a graph whose removals are known: each reason's elements, the kept
// counts, and the labels that lost clips (a label kept whole is listed but lost nothing).
TEST(PruningSummary, ListsWhatEachReasonRemovedAndTheLabelsThatLostClips) {
  MotionGraph g;
  g.takes.push_back({"a", 0, 300});
  for (int f : {0, 100, 200, 300}) g.add_node(0, f);
  g.node(3).removed = Removal::dead_end;
  auto clip = [&](int from, int to, std::vector<std::string> labels, Removal removed) {
    GraphEdge e;
    e.kind = EdgeKind::clip;
    e.from = from, e.to = to, e.first = g.node(from).frame, e.last = g.node(to).frame;
    e.labels = std::move(labels);
    e.removed = removed;
    return g.add_edge(e);
  };
  auto transition = [&](int from, int to, Removal removed) {
    GraphEdge e;
    e.kind = EdgeKind::transition;
    e.from = from, e.to = to;
    e.removed = removed;
    return g.add_edge(e);
  };
  clip(0, 1, {"walk"}, Removal::none);                          // 0
  clip(1, 2, {"walk", "wave"}, Removal::none);                  // 1
  const int lost = clip(2, 3, {"wave"}, Removal::dead_end);     // 2
  clip(0, 1, {"walk"}, Removal::merged);                        // 3: folded, lost nothing
  transition(2, 0, Removal::none);                              // 4
  const int far = transition(1, 0, Removal::above_threshold);   // 5
  const int far2 = transition(2, 1, Removal::above_threshold);  // 6
  const int into_dead = transition(0, 3, Removal::dead_end);    // 7
  const int rejected = transition(1, 2, Removal::rejected);     // 8

  const PruningSummary s = pruning_summary(g);
  EXPECT_EQ(s.kept_nodes, 3);
  EXPECT_EQ(s.kept_clips, 2);
  EXPECT_EQ(s.kept_transitions, 1);
  ASSERT_EQ(s.reasons.size(), 4u) << "above threshold, dead end, merged, rejected: in the enum's order";
  EXPECT_EQ(s.reasons[0].reason, Removal::above_threshold);
  EXPECT_EQ(s.reasons[0].transitions, (std::vector<int>{far, far2}));
  EXPECT_TRUE(s.reasons[0].nodes.empty() && s.reasons[0].clips.empty());
  EXPECT_EQ(s.reasons[1].reason, Removal::dead_end);
  EXPECT_EQ(s.reasons[1].nodes, (std::vector<int>{3}));
  EXPECT_EQ(s.reasons[1].clips, (std::vector<int>{lost}));
  EXPECT_EQ(s.reasons[1].transitions, (std::vector<int>{into_dead}));
  EXPECT_EQ(s.reasons[1].total(), 3u);
  EXPECT_EQ(s.reasons[2].reason, Removal::merged);
  EXPECT_EQ(s.reasons[2].clips, (std::vector<int>{3}));
  EXPECT_EQ(s.reasons[3].reason, Removal::rejected);
  EXPECT_EQ(s.reasons[3].transitions, (std::vector<int>{rejected}));
  ASSERT_EQ(s.labels.size(), 2u);
  EXPECT_EQ(s.labels[0].label, "walk");
  EXPECT_EQ(s.labels[0].clips, 2) << "the merged clip not counted";
  EXPECT_TRUE(s.labels[0].removed_clips.empty());
  EXPECT_EQ(s.labels[1].label, "wave");
  EXPECT_EQ(s.labels[1].clips, 2);
  EXPECT_EQ(s.labels[1].removed_clips, (std::vector<int>{lost}));
  const auto lost_labels = s.labels_that_lost_clips();
  ASSERT_EQ(lost_labels.size(), 1u);
  EXPECT_EQ(lost_labels[0]->label, "wave");
}

// On the demo graph the summary accounts for every element exactly once.
TEST(PruningSummary, AccountsForEveryElementOfTheDemoGraphOnce) {
  const MotionGraph g = build_motion_graph(test::demo_database(), GraphParams{}).graph;
  const PruningSummary s = pruning_summary(g);
  std::vector<int> node_seen(g.nodes.size()), edge_seen(g.edges.size());
  for (const auto& r : s.reasons) {
    for (int v : r.nodes) {
      EXPECT_EQ(g.node(v).removed, r.reason);
      ++node_seen[ix(v)];
    }
    for (const auto* list : {&r.clips, &r.transitions, &r.self_loops})
      for (int e : *list) {
        EXPECT_EQ(g.edge(e).removed, r.reason);
        ++edge_seen[ix(e)];
      }
  }
  for (std::size_t v = 0; v < g.nodes.size(); ++v) EXPECT_EQ(node_seen[v], g.nodes[v].alive() ? 0 : 1);
  for (std::size_t e = 0; e < g.edges.size(); ++e) EXPECT_EQ(edge_seen[e], g.edges[e].alive() ? 0 : 1);
  EXPECT_EQ(s.kept_nodes, g.alive_nodes());
  EXPECT_EQ(s.kept_transitions, g.alive_edges(EdgeKind::transition));
  EXPECT_EQ(s.kept_clips, g.alive_edges(EdgeKind::clip));
  EXPECT_FALSE(s.reasons.empty()) << "the demo's build prunes something";
}

// The review report of the demo graph with two reviews and a strip for all but one worst
// transition: the CSV holds every transition with its measures and review (read back field by
// field), the page the progress, each worst list in order, every strip given and a line for the
// one missing.
TEST(ReviewReport, TheCsvHoldsEveryTransitionAndThePageEveryStrip) {
  const Database& db = test::demo_database();
  const MotionGraph g = build_motion_graph(db, GraphParams{}).graph;
  ReviewData data;
  data.title = "demo";
  data.graph_path = "demo.mggraph";
  data.graph = &g;
  data.quality.assign(g.edges.size(), {});
  data.measured.assign(g.edges.size(), false);
  // Every 8th transition measured (all of them are, in the test above): the rest stay
  // unmeasured, as while the editor's job runs.
  const TransitionMeter meter(db);
  Synthesizer synth(db);
  int nth = 0;
  for (int e = 0; e < static_cast<int>(g.edges.size()); ++e)
    if (g.edge(e).kind == EdgeKind::transition && g.edge(e).alive() && nth++ % 8 == 0) {
      data.quality[ix(e)] = meter.measure(play_transition(synth, db, g, e));
      data.measured[ix(e)] = true;
    }
  std::vector<int> kept;
  for (int e = 0; e < static_cast<int>(g.edges.size()); ++e)
    if (g.edge(e).alive() && g.edge(e).kind == EdgeKind::transition) kept.push_back(e);
  ASSERT_GT(kept.size(), 20u);
  TransitionReview accepted = review_key(g, kept[3]), rejected = review_key(g, kept[5]);
  accepted.mark = TransitionReview::Mark::accepted;
  accepted.note = "fine, \"clean\" feet";
  rejected.mark = TransitionReview::Mark::rejected;
  data.reviews = {accepted, rejected};

  const std::string csv = review_csv(data);
  text::LineReader lines(csv);
  std::string_view line;
  ASSERT_TRUE(lines.next(line));
  const auto header = text::split_csv(line);
  ASSERT_EQ(header.size(), 16u);
  int rows = 0, transitions = 0;
  for (const auto& e : g.edges) transitions += e.kind == EdgeKind::transition;
  while (lines.next(line)) {
    const auto f = text::split_csv(line);
    ASSERT_EQ(f.size(), 16u) << line;
    const int e = static_cast<int>(*text::to_int(f[0]));
    ASSERT_EQ(g.edge(e).kind, EdgeKind::transition);
    EXPECT_NEAR(*text::to_double(f[8]), g.edge(e).distance, 1e-8 * (1 + g.edge(e).distance));
    if (data.measured[ix(e)]) {
      EXPECT_NEAR(*text::to_double(f[10]), data.quality[ix(e)].foot_skate_cm,
                  1e-5 * (1 + data.quality[ix(e)].foot_skate_cm));
    } else {
      EXPECT_EQ(f[10], "");
    }
    EXPECT_EQ(f[13], g.edge(e).alive() ? "kept" : to_string(g.edge(e).removed));
    EXPECT_EQ(f[14], e == kept[3] ? "accepted" : e == kept[5] ? "rejected" : "unreviewed");
    if (e == kept[3]) {
      EXPECT_EQ(f[15], accepted.note);
    }
    ++rows;
  }
  EXPECT_EQ(rows, transitions);

  const auto worst = worst_transitions(data, 6);
  ASSERT_EQ(worst.size(), report_measures().size());
  for (std::size_t k = 0; k < worst.size(); ++k) {
    // The demo performer's root never moves across the floor: no root speed change to list.
    if (report_measures()[k].key == std::string("root_speed_change_mps")) {
      EXPECT_TRUE(worst[k].empty());
      continue;
    }
    ASSERT_EQ(worst[k].size(), 6u);
    for (std::size_t i = 1; i < worst[k].size(); ++i) {
      EXPECT_GE(report_measures()[k].value(data.quality[ix(worst[k][i - 1])]),
                report_measures()[k].value(data.quality[ix(worst[k][i])]));
      for (std::size_t j = 0; j < i; ++j) {  // no near-copies
        const auto &a = g.edge(worst[k][i]), &b = g.edge(worst[k][j]);
        const bool same_ring = g.node(a.from).ring >= 0 && g.node(a.from).ring == g.node(b.from).ring;
        EXPECT_TRUE((std::abs(g.node(a.from).frame - g.node(b.from).frame) > g.params.window && !same_ring) ||
                    std::abs(g.node(a.to).frame - g.node(b.to).frame) > g.params.window);
      }
    }
    // The worst of all is listed first.
    double top = 0;
    for (int e : kept) top = std::max(top, report_measures()[k].value(data.quality[ix(e)]));
    EXPECT_DOUBLE_EQ(report_measures()[k].value(data.quality[ix(worst[k][0])]), top);
  }
  const auto pictured = edges_to_picture(worst);
  std::map<int, std::string> strips;
  for (std::size_t i = 1; i < pictured.size(); ++i) strips[pictured[i]] = "PNG bytes of " + std::to_string(pictured[i]);
  const std::string html = review_html(data, worst, strips, "demo.review.csv", "2026-12-23 12:00");
  EXPECT_NE(html.find(fmt::format("{} reviewed</b>, 1 accepted, 1 rejected", 2)), std::string::npos);
  EXPECT_NE(html.find("href=\"demo.review.csv\""), std::string::npos);
  std::size_t images = 0;
  for (std::size_t at = html.find("<img class=\"strip\""); at != std::string::npos;
       at = html.find("<img class=\"strip\"", at + 1))
    ++images;
  // A transition worst by two measures is pictured in both lists.
  std::size_t expected = 0;
  for (const auto& list : worst)
    for (int e : list) expected += strips.count(e);
  EXPECT_EQ(images, expected);
  for (const auto& [e, bytes] : strips) EXPECT_NE(html.find(text::base64(bytes)), std::string::npos) << e;
  EXPECT_NE(html.find("No stills"), std::string::npos) << "the transition without a strip says so";
  // The cards of each list in its order.
  for (std::size_t k = 0; k < worst.size(); ++k) {
    std::size_t last = 0;
    for (int e : worst[k]) {
      const std::size_t at = html.find(fmt::format("id=\"t{}-{}\"", k, e));
      ASSERT_NE(at, std::string::npos);
      EXPECT_GT(at, last);
      last = at;
    }
  }
  EXPECT_NE(html.find("No measured transition has any root speed change"), std::string::npos);
  EXPECT_NE(html.find("Pruning summary"), std::string::npos);
}

// The stills of a strip: before the cut, through the blend, after it, in order, inside the
// motion; a transition at the very start of its motion keeps only the stills that differ.
TEST(ReviewReport, BlendStillsRunFromBeforeTheCutToAfterTheBlend) {
  PlayedTransition p;
  p.motion = Motion(200, 3, 60);
  p.jump = 60;
  p.blend = 12;
  const auto s = blend_stills(p, 60);
  ASSERT_EQ(s.size(), 6u);
  EXPECT_EQ(s[0].frame, 30);
  EXPECT_EQ(s[1].frame, 59);
  EXPECT_EQ(s[2].frame, 64);
  EXPECT_EQ(s[3].frame, 68);
  EXPECT_EQ(s[4].frame, 72);
  EXPECT_EQ(s[5].frame, 102);
  p.jump = 0;
  p.motion = Motion(20, 3, 60);
  const auto short_one = blend_stills(p, 60);
  for (std::size_t i = 1; i < short_one.size(); ++i) EXPECT_LT(short_one[i - 1].frame, short_one[i].frame);
  for (const auto& still : short_one) EXPECT_TRUE(still.frame >= 0 && still.frame < 20);
}

}  // namespace
}  // namespace mg
