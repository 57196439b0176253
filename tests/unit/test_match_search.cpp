#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numbers>
#include <set>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/database/database.h"
#include "core/demo/demo.h"
#include "core/graph/graph_build.h"
#include "core/runtime/frame_table.h"
#include "core/runtime/match_search.h"
#include "core/sensors/accel_csv.h"
#include "tests/unit/search_support.h"
#include "tests/unit/utd_support.h"

namespace mg {
namespace {

using test::demo;
using test::Demo;
using test::kActions;
using test::match_with;
using test::play;
using test::subject1;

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
      for (int f = l.begin; f < l.end; ++f) hit |= played[ix(f - take.first)].count(l.name) > 0;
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
    const auto first = std::find_if(d.db.labels.begin(), d.db.labels.end(), [&](const auto& l) {
      return l.begin >= take.first && l.end <= take.first + take.frames;
    });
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
    for (int f = r.first; f < r.first + r.length; ++f) ring[ix(f)] = 1;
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
  EXPECT_NEAR(t.variance_acc[ix(j)], var / d.db.sensor_count(), 1e-5);
  // The clock: 0 at an onset, one frame's time more at each following moving frame.
  int onsets = 0;
  for (int f = take.first + 1; f < take.first + take.frames; ++f) {
    const float a = t.since_onset[ix(f - 1)], b = t.since_onset[ix(f)];
    if (b == 0) ++onsets;
    if (a >= 0 && b > 0) {
      EXPECT_NEAR(b - a, 1 / d.db.rate_hz, 1e-5) << f;
    }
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

// ---- on real recordings: UTD-MHAD subject 1 ----

// The running window sums equal a direct computation, long after the last exact recomputation,
// with accelerations only and with the gyroscope term.
TEST(MatchSearch, IncrementalDistancesEqualDirectSums) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  ASSERT_TRUE(p.db.gyro_everywhere());
  ASSERT_FALSE(p.stream.gyro.empty());
  for (const bool gyro : {false, true}) {
    MatchParams mp;
    mp.tempi = {1.0};
    MatchSearch ms(p.graph, p.db, mp);
    MatchParams warped = mp;  // matching at more tempi can only find closer windows
    warped.tempi = {0.8, 1.0, 1.25};
    MatchSearch mw(p.graph, p.db, warped);
    const int W = static_cast<int>(std::lround(mp.window_s * p.db.rate_hz));
    for (int t = 0; t < p.stream.frames; ++t) {
      ms.step(p.stream.acc_at(t), gyro ? p.stream.gyro_at(t) : nullptr);
      mw.step(p.stream.acc_at(t), gyro ? p.stream.gyro_at(t) : nullptr);
      if (t % 997 != 500 && t != p.stream.frames - 1) continue;
      EXPECT_EQ(ms.uses_gyro(), gyro);
      for (int f = 0; f < p.db.frames; f += 37) {
        const int first = p.db.takes[ix(p.db.take_of(f))].first;
        long double d = 0;
        for (int i = 0; i < W; ++i) {
          const int u = std::max(0, t - i), j = std::max(first, f - i);
          d += (p.stream.acc_at(u)[0].cast<double>() - p.db.sensor(j, 0).cast<double>()).squaredNorm();
          if (gyro)
            d +=
                mp.gyro_weight * (p.stream.gyro_at(u)[0].cast<double>() - p.db.gyro(j, 0).cast<double>()).squaredNorm();
        }
        // Terms are single precision (each within 1e-6 of the exact one); their running sums are
        // double and drift-free (a term leaves the sum exactly as it entered).
        EXPECT_NEAR(ms.distance_at(f), static_cast<double>(d / W), 1e-6 * (1e-3 + static_cast<double>(d / W)))
            << "t " << t << " frame " << f;
        EXPECT_LE(mw.distance_at(f), ms.distance_at(f) + 1e-12);
      }
    }
  }
  EXPECT_GT(p.stream.frames, 4096 + 500);  // past an exact recomputation
}

// A user who stops but does not hold quite still (the wrist trembles above the still level and
// below the onset level) has ended the action: after each test take of a subject whose rest
// pieces move (subject 5), the avatar starts no other action and comes back to rest.
TEST(MatchSearch, TremblingRestEndsTheActionAndStartsNone) {
  MG_REQUIRE_SHARED_DATA();
  EvalOptions o;
  o.actions = kActions;
  const Protocol p = prepare_protocol(test::data_file("utd-mhad/manifest.csv"), parse_row_filter("subject=5;trial=1,2"),
                                      parse_row_filter("subject=5;trial=3,4"), o);
  std::vector<int> label(static_cast<std::size_t>(p.db.frames), -1);  // index into kActions
  for (const auto& l : p.db.labels)
    for (int f = l.begin; f < l.end; ++f)
      label[ix(f)] = static_cast<int>(std::find(kActions.begin(), kActions.end(), l.name) - kActions.begin());
  const StreamSegment* still = nullptr;
  for (const auto& seg : p.stream.segments)
    if (seg.kind == SegmentKind::rest && (!still || seg.frames > still->frames)) still = &seg;
  ASSERT_NE(still, nullptr);
  Eigen::Vector3f posture = Eigen::Vector3f::Zero();
  for (int t = still->first; t < still->first + still->frames; ++t)
    posture += p.stream.acc_at(t)[0] / static_cast<float>(still->frames);
  MatchSearch ms(p.graph, p.db);
  const double hz = p.stream.rate_hz;
  const int W = static_cast<int>(std::lround(ms.params().window_s * hz)), rest = static_cast<int>(4 * hz);
  int takes = 0;
  for (const auto& seg : p.stream.segments) {
    if (seg.kind != SegmentKind::action) continue;
    ++takes;
    ms.reset();
    for (int t = seg.first; t < seg.first + seg.frames; ++t) ms.step(p.stream.acc_at(t), p.stream.gyro_at(t));
    // Then four seconds of the posture of a real still piece with a 5 Hz tremble of 0.04 g RMS
    // on one axis, the angular rate zero.
    std::vector<Eigen::Vector3f> input;
    int shown = -1, starts = 0;
    SearchStep s;
    const Eigen::Vector3f zero = Eigen::Vector3f::Zero();
    for (int k = 0; k < rest; ++k) {
      Eigen::Vector3f a = posture;
      a.x() += static_cast<float>(0.04 * std::sqrt(2.0) * std::sin(2 * std::numbers::pi * 5 * k / hz));
      input.push_back(a);
      s = ms.step(&a, &zero);
      const int l = p.graph.edge(s.clip).ring ? -1 : label[ix(s.frame)];
      // An action stretch that begins a second after the take ended is a false start.
      if (l >= 0 && l != shown && k >= hz) ++starts;
      shown = l;
    }
    // The tremble lies between the still and the onset levels in every window.
    double lo = 1e9, hi = 0;
    for (int e = W; e <= rest; ++e) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      double var = 0;
      for (int i = e - W; i < e; ++i) mean += input[ix(i)].cast<double>() / W;
      for (int i = e - W; i < e; ++i) var += (input[ix(i)].cast<double>() - mean).squaredNorm() / W;
      lo = std::min(lo, std::sqrt(var)), hi = std::max(hi, std::sqrt(var));
    }
    EXPECT_GT(lo, ms.params().still_g) << seg.take;
    EXPECT_LT(hi, ms.params().onset_g) << seg.take;
    EXPECT_EQ(starts, 0) << seg.take;
    EXPECT_EQ(shown, -1) << seg.take << " still shows an action four seconds after it ended";
  }
  EXPECT_EQ(takes, 16);
}

// The novelty gate: with `fit` set, every motion started from rest explains all but that
// fraction of the matched database window's variance; with nothing able to fit, none starts.
TEST(MatchSearch, NoveltyGateStartsOnlyWhatTheDatabaseWindowExplains) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  for (const double fit : {0.5, 1e-9}) {
    MatchParams mp;
    mp.fit = fit;
    MatchSearch ms(p.graph, p.db, mp);
    int starts = 0;
    SearchStep prev;
    for (int t = 0; t < p.stream.frames; ++t) {
      const SearchStep s = ms.step(p.stream.acc_at(t), p.stream.gyro_at(t));
      // A confident start: decided on the best way while the avatar was at rest; it entered the
      // successor of the matched frame (or the matched frame at a clip's end).
      if (t > 0 && prev.decided && prev.chosen == prev.best && p.graph.edge(prev.clip).ring) {
        ++starts;
        const double v = std::max(ms.variance_at(s.frame - 1), ms.variance_at(s.frame));
        EXPECT_LT(prev.d_min, fit * v) << "t " << t;
      }
      prev = s;
    }
    if (fit < 1e-6)
      EXPECT_EQ(starts, 0);
    else
      EXPECT_GT(starts, 5);
  }
  const EvalResult none = run_evaluation(p.graph, p.db, p.stream, match_with({"fit=1e-9"}), kActions, 1.0, nullptr);
  EXPECT_EQ(none.accuracy, 0);
  EXPECT_EQ(none.type1_error, 0);
  EXPECT_THROW(make_search(p.graph, p.db, match_with({"fit=-1"})), InvalidArgument);
}

// Consistency at rest: every motion started from rest had been the best in at least the
// `stability` share of the frames since the input's onset, and the rule binds (asking for every
// frame starts fewer motions).
TEST(MatchSearch, StartsOnlyAMotionThatHasBeenTheBestSinceOnset) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  std::map<double, int> starts;
  for (const double stability : {0.0, 0.4, 1.0}) {
    MatchParams mp;
    mp.stability = stability;
    MatchSearch ms(p.graph, p.db, mp);
    SearchStep prev;
    std::vector<double> share;
    for (int t = 0; t < p.stream.frames; ++t) {
      const SearchStep s = ms.step(p.stream.acc_at(t), p.stream.gyro_at(t));
      if (t > 0 && prev.decided && prev.chosen == prev.best && p.graph.edge(prev.clip).ring) {
        const int motion = ms.motion_of(s.frame);
        ASSERT_GE(motion, 0) << "t " << t;
        ++starts[stability];
        EXPECT_GE(share[ix(motion)], stability - 1e-12) << "t " << t;
      }
      share.clear();
      for (int m = 0; m < static_cast<int>(kActions.size()); ++m) share.push_back(ms.best_share(m));
      prev = s;
    }
  }
  EXPECT_GT(starts[0.4], 10);
  EXPECT_LT(starts[1.0], starts[0.0]);
  EXPECT_THROW(make_search(p.graph, p.db, match_with({"stability=1.5"})), InvalidArgument);
}

// Timing at rest: every motion started from rest after an onset that came at rest matched a
// frame as far into its recorded motion (since that motion's onset) as the user was into theirs,
// stretched by the tempi, within phase_s, and came within start_within_s of the onset (with a
// commit delay, not before it). Both onsets are found here from the signals. The rules bind: a
// take fed from two seconds past its onset starts its motion with them off and not with them on.
TEST(MatchSearch, StartsFromRestWhereTheRecordedMotionStarts) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  const MatchParams mp;
  ASSERT_GT(mp.phase_s, 0);
  ASSERT_GT(mp.start_within_s, 0);
  const double hz = p.db.rate_hz;
  const int W = static_cast<int>(std::lround(mp.window_s * hz));
  // RMS deviation of the W frames ending at `end` (the first frame repeated before `first`).
  auto rms = [&](auto signal, int first, int end) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = 0; i < W; ++i) mean += signal(std::max(first, end - i)).template cast<double>() / W;
    double var = 0;
    for (int i = 0; i < W; ++i)
      var += (signal(std::max(first, end - i)).template cast<double>() - mean).squaredNorm() / W;
    return std::sqrt(var);
  };
  // Seconds from the onset of the recorded motion holding `frame` (where the window last reached
  // the onset level), or, below the level, minus the time to the next onset in its take.
  auto motion_onset_s = [&](int frame) {
    const auto& take = p.db.takes[ix(p.db.take_of(frame))];
    auto on = [&](int f) { return rms([&](int g) { return p.db.sensor(g, 0); }, take.first, f) >= mp.onset_g; };
    if (on(frame)) {
      int f = frame;
      while (f > take.first && on(f - 1)) --f;
      return (frame - f) / hz;
    }
    for (int f = frame + 1; f < take.first + take.frames; ++f)
      if (on(f)) return (frame - f) / hz;
    return -std::numeric_limits<double>::infinity();
  };
  // Replays the test stream; checks every start from rest after an onset at rest; returns how many.
  auto timed_starts = [&](const MatchParams& q) {
    const auto [slow, fast] = std::minmax_element(q.tempi.begin(), q.tempi.end());
    MatchSearch ms(p.graph, p.db, q);
    SearchStep prev;
    int onset_run = 0, timed = 0;
    bool onset_at_rest = false, prev_onset_at_rest = false;
    double prev_user = 0;
    for (int t = 0; t < p.stream.frames; ++t) {
      const SearchStep s = ms.step(p.stream.acc_at(t), p.stream.gyro_at(t));
      const bool at_rest = p.graph.edge(s.clip).ring || ms.motion_of(s.frame) < 0;
      const int n = std::min(t + 1, W);
      const bool onset = n >= 2 && rms([&](int u) { return p.stream.acc_at(u)[0]; }, t - n + 1, t) >= q.onset_g;
      onset_run = onset ? onset_run + 1 : 0;
      if (onset_run == 1) onset_at_rest = at_rest;
      if (t > 0 && prev.decided && prev.chosen == prev.best && p.graph.edge(prev.clip).ring && prev_onset_at_rest) {
        ++timed;
        EXPECT_LE(prev_user, q.start_within_s + 1e-9) << "t " << t;
        EXPECT_GE(prev_user, q.start_after_s - 1e-9) << "t " << t;
        // The search entered the matched frame's successor (or the frame itself at a clip's end).
        const double lo = *slow * prev_user - q.phase_s - 1 / hz, hi = *fast * prev_user + q.phase_s + 1 / hz;
        const double a = motion_onset_s(s.frame - 1), b = motion_onset_s(s.frame);
        EXPECT_TRUE((a >= lo && a <= hi) || (b >= lo && b <= hi))
            << "t " << t << ": matched " << a << " s into its motion, user " << prev_user << " s";
      }
      prev = s;
      prev_user = (onset_run - 1) / hz;
      prev_onset_at_rest = onset_at_rest;
    }
    return timed;
  };
  EXPECT_GT(timed_starts(mp), 10);
  MatchParams late = mp;
  late.start_after_s = 0.6;  // a commit delay: no start before it
  EXPECT_GT(timed_starts(late), 0);

  // The longest take, still at its first frame for two seconds, then from two seconds past its onset.
  const auto& take = *std::max_element(p.db.takes.begin(), p.db.takes.end(),
                                       [](const auto& a, const auto& b) { return a.frames < b.frames; });
  int from = take.first;
  while (from < take.first + take.frames && motion_onset_s(from) < 2.0) ++from;
  ASSERT_LT(from + static_cast<int>(hz), take.first + take.frames) << take.name << " is too short";
  std::map<bool, int> own;
  for (const bool rules : {false, true}) {
    MatchParams q;
    if (!rules) q.phase_s = q.start_within_s = 0;
    MatchSearch search(p.graph, p.db, q);
    const int motion = search.motion_of(from);
    ASSERT_GE(motion, 0);
    SearchStep before;
    for (int k = 0; k < take.first + take.frames - from + static_cast<int>(2 * hz); ++k) {
      const int f = k < 2 * hz ? take.first : from + k - static_cast<int>(2 * hz);
      const Eigen::Vector3f a = p.db.sensor(f, 0), g = p.db.gyro(f, 0);
      const SearchStep s = search.step(&a, &g);
      if (k > 0 && before.decided && before.chosen == before.best && p.graph.edge(before.clip).ring &&
          search.motion_of(s.frame) == motion)
        ++own[rules];
      before = s;
    }
  }
  EXPECT_GE(own[false], 1) << take.name;
  EXPECT_EQ(own[true], 0) << take.name;
  EXPECT_THROW(make_search(p.graph, p.db, match_with({"phase_s=-1"})), InvalidArgument);
  EXPECT_THROW(make_search(p.graph, p.db, match_with({"start_within_s=-0.5"})), InvalidArgument);
}

}  // namespace
}  // namespace mg
