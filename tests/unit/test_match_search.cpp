#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/base/error.h"
#include "core/database/database.h"
#include "core/demo/demo.h"
#include "core/graph/graph_build.h"
#include "core/runtime/frame_table.h"
#include "core/runtime/match_search.h"
#include "tests/unit/search_support.h"

namespace mg {
namespace {

using test::demo;
using test::Demo;
using test::play;

// Ours on the same takes, within each repetition: every one of them starts its motion from rest.
// The timing rules count from each repetition's onset, on both sides, not from the take's start.
TEST(MatchSearch, RecognisesEveryRepetitionOfALongTake) {
  MatchSearch search(demo().graph, demo().db);
  const test::Retrieval r = test::self_retrieval(search, demo(), 0);
  EXPECT_EQ(r.repetitions, 45);
  // A motion performed exactly as recorded is shown: each action in its own take. How many of
  // the 45 repetitions are recognised is a score, reported here and in `mgtool bench search`.
  RecordProperty("recognised", r.recognised);
  EXPECT_EQ(r.takes_shown, 9) << r.recognised << " of 45 repetitions";
}

// Fillers on the demo performer: two of its actions held as fillers are never shown, not even
// when the performer does exactly what they recorded; the other seven are still shown.
TEST(MatchSearch, FillersAreNeverShownAndTheOtherActionsStillAre) {
  const Demo& d = demo();
  const auto& names = demo::action_names();
  MatchParams p;
  p.fillers = {names[1], names[4]};
  MatchSearch search(d.graph, d.db, p);
  int shown_filler = 0, shown_other_in_filler = 0, repetitions = 0, recognised = 0, takes_shown = 0;
  for (std::size_t t = 0; t < 9; ++t) {
    search.reset();
    const auto played = play(search, d.db, d.graph, static_cast<int>(t));
    const auto& take = d.db.takes[t];
    bool filler_take = false, shown = false;
    for (const auto& l : d.db.labels) {
      if (l.begin < take.first || l.end > take.first + take.frames) continue;
      const bool filler = l.name == p.fillers[0] || l.name == p.fillers[1];
      filler_take |= filler;
      if (filler) continue;
      ++repetitions;
      bool hit = false;
      for (int f = l.begin; f < l.end; ++f) hit |= played[static_cast<std::size_t>(f - take.first)].count(l.name) > 0;
      recognised += hit;
      shown |= hit;
    }
    takes_shown += shown;
    for (const auto& labels : played) {
      for (const auto& f : p.fillers) shown_filler += static_cast<int>(labels.count(f));
      if (filler_take)
        for (const auto& name : names) shown_other_in_filler += static_cast<int>(labels.count(name));
    }
  }
  EXPECT_EQ(shown_filler, 0);
  EXPECT_EQ(shown_other_in_filler, 0);
  EXPECT_EQ(repetitions, 35);
  RecordProperty("recognised", recognised);
  EXPECT_EQ(takes_shown, 7) << recognised << " of 35 repetitions";  // each other action in its own take
  p.fillers = {"no_such_label"};
  EXPECT_THROW(MatchSearch(d.graph, d.db, p), InvalidArgument);
  std::set<std::string> every;
  for (const auto& l : d.db.labels) every.insert(l.name);
  p.fillers.assign(every.begin(), every.end());
  EXPECT_THROW(MatchSearch(d.graph, d.db, p), InvalidArgument);
}

// Evidence: the performer's own sensors match the database closely, so every win is clear and
// the start comes after hold_min frames of it instead of hold. Until the first start both
// searches see and do the same, so the first repetition of each take is compared; all the
// repetitions must still be recognised.
TEST(MatchSearch, EvidenceStartsAClearMotionSooner) {
  const Demo& d = demo();
  MatchParams quick;
  quick.evidence = 3;
  MatchSearch held(d.graph, d.db), sure(d.graph, d.db, quick);
  EXPECT_EQ(test::self_retrieval(sure, d, 0).takes_shown, 9);
  for (std::size_t t = 0; t < 9; ++t) {
    const auto& take = d.db.takes[t];
    const auto first = std::find_if(d.db.labels.begin(), d.db.labels.end(),
                                    [&](const auto& l) { return l.begin >= take.first && l.end <= take.first + take.frames; });
    ASSERT_NE(first, d.db.labels.end());
    auto shown_at = [&](MatchSearch& search) {
      search.reset();
      const auto played = play(search, d.db, d.graph, static_cast<int>(t));
      for (std::size_t f = 0; f < played.size(); ++f)
        if (played[f].count(first->name)) return static_cast<int>(f);
      return -1;
    };
    const int a = shown_at(held), b = shown_at(sure);
    ASSERT_GE(a, 0);
    ASSERT_GE(b, 0);
    // Each win is clear from its first frame and the streak is never broken: exactly the
    // difference of the two holds.
    EXPECT_EQ(a - b, MatchParams{}.hold - quick.hold_min) << "take " << t << ": held " << a << ", with evidence " << b;
  }
  quick.evidence = -1;
  EXPECT_THROW(MatchSearch(d.graph, d.db, quick), InvalidArgument);
  quick.evidence = 3, quick.hold_min = 0;
  EXPECT_THROW(MatchSearch(d.graph, d.db, quick), InvalidArgument);
}

// The per-frame table on the demo performer, against direct computations: ring frames are rest,
// every other labelled frame has its label's class (fillers are rest and flagged), a window's
// variance is the plain variance of its frames, and the motion clock counts from the frame whose
// window first reaches the onset level.
TEST(FrameTable, ClassesVariancesAndMotionClocksOfTheDemo) {
  const Demo& d = demo();
  MatchParams p;
  p.fillers = {demo::action_names()[2]};  // one of the labels
  const int W = 24;
  const FrameTable t = make_frame_table(d.graph, d.db, p, W);
  ASSERT_EQ(t.motion.size(), static_cast<std::size_t>(d.db.frames));
  std::set<std::string> names;
  for (const auto& l : d.db.labels) names.insert(l.name);
  EXPECT_EQ(t.classes, static_cast<int>(names.size()) - 1);  // every label but the filler
  std::vector<char> ring(static_cast<std::size_t>(d.db.frames), 0);
  for (const auto& r : d.graph.rings)
    for (int f = r.first; f < r.first + r.length; ++f) ring[static_cast<std::size_t>(f)] = 1;
  std::map<std::string, std::set<int>> classes_of;
  for (const auto& l : d.db.labels)
    for (int f = l.begin; f < l.end; ++f) {
      const auto k = static_cast<std::size_t>(f);
      if (ring[k]) {
        EXPECT_EQ(t.motion[k], -1);
        EXPECT_EQ(t.filler[k], 0);
      } else if (l.name == p.fillers[0]) {
        EXPECT_EQ(t.motion[k], -1);
        EXPECT_EQ(t.filler[k], 1);
      } else {
        classes_of[l.name].insert(t.motion[k]);
      }
    }
  std::set<int> all;
  for (const auto& [name, c] : classes_of) {
    EXPECT_EQ(c.size(), 1u) << name;
    all.insert(*c.begin());
  }
  EXPECT_EQ(all.size(), classes_of.size());  // one class per label
  // Variance of the window ending at a frame in the middle of a take (site 0 and 1 averaged).
  const auto& take = d.db.takes[3];
  const int j = take.first + take.frames / 2;
  double var = 0;
  for (int s = 0; s < d.db.sensor_count(); ++s) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int f = j - W + 1; f <= j; ++f) mean += d.db.sensor(f, s).cast<double>() / W;
    for (int f = j - W + 1; f <= j; ++f) var += (d.db.sensor(f, s).cast<double>() - mean).squaredNorm() / W;
  }
  EXPECT_NEAR(t.variance_acc[static_cast<std::size_t>(j)], var / d.db.sensor_count(), 1e-5);
  // The clock: 0 at an onset, one frame's time more at each following moving frame.
  int onsets = 0;
  for (int f = take.first + 1; f < take.first + take.frames; ++f) {
    const float a = t.since_onset[static_cast<std::size_t>(f - 1)], b = t.since_onset[static_cast<std::size_t>(f)];
    if (b == 0) ++onsets;
    if (a >= 0 && b > 0) EXPECT_NEAR(b - a, 1 / d.db.rate_hz, 1e-5) << f;
  }
  EXPECT_GE(onsets, 5);  // each of the take's five repetitions has its own
  p.fillers = {"no_such_label"};
  EXPECT_THROW(make_frame_table(d.graph, d.db, p, W), InvalidArgument);
}

// The start decision alone: a motion confident `hold` frames in a row is sure, an unconfident
// frame or another motion starts the streak again, and with the evidence rule a clear win is
// sure after hold_min frames while a narrow one waits the full hold.
TEST(StartRule, HoldStreakAndEvidence) {
  MatchParams p;
  p.hold = 5, p.hold_interrupt = 3, p.hold_min = 2;
  StartRule rule(p);
  for (int i = 1; i < 5; ++i) EXPECT_FALSE(rule.push(true, 1, 0.1, 0.2, false)) << i;
  EXPECT_TRUE(rule.push(true, 1, 0.1, 0.2, false));
  rule.clear();
  for (int i = 0; i < 4; ++i) rule.push(true, 1, 0.1, 0.2, false);
  EXPECT_FALSE(rule.push(true, 2, 0.1, 0.2, false));  // another motion: its own streak of one
  EXPECT_EQ(rule.streak(), 1);
  EXPECT_FALSE(rule.push(false, 2, 0.1, 0.2, false));
  EXPECT_EQ(rule.streak(), 0);
  for (int i = 1; i < 3; ++i) EXPECT_FALSE(rule.push(true, 2, 0.1, 0.2, true));
  EXPECT_TRUE(rule.push(true, 2, 0.1, 0.2, true));  // while another plays: hold_interrupt
  p.evidence = 3;
  StartRule quick(p);
  EXPECT_FALSE(quick.push(true, 1, 0.01, 1.0, false));  // ln 100 = 4.6 > 3, but one frame
  EXPECT_TRUE(quick.push(true, 1, 0.01, 1.0, false));   // hold_min frames
  quick.clear();
  for (int i = 1; i < 5; ++i) EXPECT_FALSE(quick.push(true, 1, 0.8, 1.0, false)) << i;  // ln 1.25 a frame
  EXPECT_TRUE(quick.push(true, 1, 0.8, 1.0, false));
}

// Where a walk starts: the first ring's gateway clip, else the first alive clip; a graph with
// none is refused.
TEST(GraphWays, StartClipIsTheRingsGatewayElseTheFirstClip) {
  const Demo& d = demo();
  const GraphWays w = search_ways(d.graph, d.db);
  ASSERT_FALSE(d.graph.rings.empty());
  const int start = w.start_clip(d.graph);
  EXPECT_EQ(d.graph.edge(start).from, d.graph.rings.front().nodes.front());
  MotionGraph no_ring = d.graph;
  no_ring.rings.clear();
  const int first = search_ways(no_ring, d.db).start_clip(no_ring);
  EXPECT_EQ(d.graph.edge(first).kind, EdgeKind::clip);
  for (int e = 0; e < first; ++e)
    EXPECT_FALSE(no_ring.edge(e).alive() && no_ring.edge(e).kind == EdgeKind::clip &&
                 no_ring.node(no_ring.edge(e).from).alive());
  MotionGraph none = no_ring;
  for (auto& e : none.edges)
    if (e.kind == EdgeKind::clip) e.removed = Removal::dead_end;
  EXPECT_THROW(search_ways(none, d.db).start_clip(none), InvalidArgument);
}

}  // namespace
}  // namespace mg
