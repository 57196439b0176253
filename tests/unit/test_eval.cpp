// The evaluation protocol: row filters, the test stream, the scoring rules, and both search
// modes run on real UTD-MHAD recordings of one subject.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/text.h"
#include "core/database/project.h"
#include "core/demo/demo.h"
#include "core/eval/evaluation.h"
#include "core/runtime/match_search.h"
#include "core/sensors/accel_csv.h"
#include "tests/unit/support.h"
#include "tests/unit/utd_support.h"

namespace mg {
namespace {

using test::kActions;
using test::kUnknown;
using test::match_with;
using test::subject1;

SearchSettings paper_mode() {
  SearchSettings s;
  s.mode = SearchMode::paper;
  return s;
}
Walk resting_walk(const Protocol& p) {
  Walk w;
  const auto T = static_cast<std::size_t>(p.stream.frames);
  const auto& ring = p.graph.rings.front();
  int ring_clip = -1;
  for (std::size_t e = 0; e < p.graph.edges.size(); ++e)
    if (p.graph.edges[e].ring && p.graph.edges[e].kind == EdgeKind::clip && p.graph.edges[e].alive())
      ring_clip = static_cast<int>(e);
  w.clip.assign(T, ring_clip);
  w.frame.assign(T, ring.first);
  w.d_min.assign(T, 0);
  w.threshold.assign(T, 0);
  w.transition.assign(T, 0);
  return w;
}

// A frame of the database labelled `label`, and a clip edge holding it.
std::pair<int, int> labelled_frame(const Protocol& p, const std::string& label) {
  for (const auto& l : p.db.labels)
    if (l.name == label)
      for (std::size_t e = 0; e < p.graph.edges.size(); ++e) {
        const auto& c = p.graph.edges[e];
        if (c.kind == EdgeKind::clip && !c.ring && c.first <= l.begin + 5 && l.begin + 5 < c.last)
          return {static_cast<int>(e), l.begin + 5};
      }
  return {-1, -1};
}

TEST(RowFilter, SelectsRowsByColumnValuesAndNumbers) {
  MG_REQUIRE_SHARED_DATA();
  const auto rows = read_manifest(test::data_file("utd-mhad/manifest.csv"));
  const RowFilter f = parse_row_filter("subject=1; trial=1,02");
  int n = 0;
  for (const auto& r : rows)
    if (f.matches(r)) {
      ++n;
      EXPECT_EQ(r.metadata.at("subject"), "1");
      EXPECT_TRUE(r.metadata.at("trial") == "1" || r.metadata.at("trial") == "2");
    }
  EXPECT_EQ(n, 54);  // 27 actions x 2 trials
  EXPECT_EQ(std::count_if(rows.begin(), rows.end(),
                          [&](const ManifestRow& r) { return parse_row_filter("action=jog").matches(r); }),
            24);
  EXPECT_EQ(
      std::count_if(rows.begin(), rows.end(), [&](const ManifestRow& r) { return parse_row_filter("").matches(r); }),
      static_cast<long>(rows.size()));
  EXPECT_THROW(parse_row_filter("subject"), InvalidArgument);
  EXPECT_THROW(parse_row_filter("=1"), InvalidArgument);
  EXPECT_THROW(parse_row_filter("subject=1,"), InvalidArgument);
}

TEST(TestStream, StillEndsOfARealTakeAndOfAConstantStream) {
  MG_REQUIRE_SHARED_DATA();
  const auto s = read_accel_csv(test::data_file("utd-mhad/a13_s1_t3.accel.csv")).front();
  const StillEnds e = still_ends(s);
  // The boxing take ends with a second of standing still (52 samples by the default rule).
  EXPECT_GE(e.tail, 40);
  EXPECT_LT(e.head, 10);
  SensorStream c;
  c.rate_hz = 50;
  for (int i = 0; i < 100; ++i) c.times_s.push_back(i / 50.0), c.acc_g.emplace_back(0, 0, 1);
  EXPECT_EQ(still_ends(c).head, 100);
  c.acc_g[50] = {0.5, 0, 1};
  const StillEnds cut = still_ends(c);
  EXPECT_LT(cut.head, 50);
  EXPECT_LT(cut.tail, 50);
  EXPECT_GT(cut.head, 40);
}

TEST(TestStream, EveryTakeOnceInASeededOrderWithStillRestBetween) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  const TestStream& s = p.stream;
  // 16 known + 4 unknown takes, each after a rest, and a final rest.
  ASSERT_EQ(s.segments.size(), 41u);
  std::multiset<std::string> takes;
  int end = 0;
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const auto& seg = s.segments[i];
    EXPECT_EQ(seg.kind == SegmentKind::rest, i % 2 == 0);
    EXPECT_NEAR(seg.first, end, 1);
    end = seg.first + seg.frames;
    if (seg.kind == SegmentKind::rest) {
      EXPECT_NEAR(seg.frames, 180, 2);  // 3 s at 60 Hz
      // Real still standing: no window of the rest moves like an action.
      for (int t = seg.first + 10; t + 24 <= seg.first + seg.frames; t += 12) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int k = t; k < t + 24; ++k) mean += s.acc_at(k)[0].cast<double>();
        mean /= 24;
        double var = 0;
        for (int k = t; k < t + 24; ++k) var += (s.acc_at(k)[0].cast<double>() - mean).squaredNorm() / 24;
        EXPECT_LT(std::sqrt(var), 0.05) << "rest segment " << i << " at frame " << t;
      }
    } else {
      takes.insert(seg.take);
      EXPECT_EQ(seg.kind == SegmentKind::unknown, std::count(kUnknown.begin(), kUnknown.end(), seg.label) == 1);
    }
  }
  EXPECT_EQ(takes.size(), 20u);
  EXPECT_EQ(std::set<std::string>(takes.begin(), takes.end()).size(), 20u);
  EXPECT_EQ(end, s.frames);
  // The stream is deterministic for a seed and another seed reorders it.
  std::vector<TestTake> tt;
  for (const auto& row : read_manifest(test::data_file("utd-mhad/manifest.csv")))
    if (parse_row_filter("subject=2;trial=3;action=boxing,bowling,throw").matches(row)) {
      Take t = import_manifest_row(row);
      tt.push_back({row.take, row.action, false, {t.sensors.front()}});
    }
  ASSERT_EQ(tt.size(), 3u);
  StreamParams sp;
  const TestStream a = make_test_stream(tt, sp), b = make_test_stream(tt, sp);
  EXPECT_EQ(a.acc, b.acc);
  std::set<std::vector<std::string>> orders;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    sp.seed = seed;
    std::vector<std::string> order;
    for (const auto& seg : make_test_stream(tt, sp).segments)
      if (seg.kind != SegmentKind::rest) order.push_back(seg.take);
    orders.insert(order);
  }
  EXPECT_GE(orders.size(), 3u);
  tt[1].sensors.clear();
  EXPECT_THROW(make_test_stream(tt, sp), InvalidArgument);
}

TEST(Scoring, RulesForCorrectIncorrectNotRecognisedLagAndErrors) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  // Resting all along: every action not recognised, no Type I or II error.
  Walk w = resting_walk(p);
  EvalResult r = score_walk(p.graph, p.db, p.stream, w, kActions, 1.0);
  EXPECT_EQ(r.accuracy, 0);
  for (const auto& a : r.actions) EXPECT_EQ(a.nr, 1.0) << a.action;
  EXPECT_EQ(r.type1_error, 0);
  for (const auto& [u, e] : r.type2_error) EXPECT_EQ(e, 0) << u;
  EXPECT_EQ(r.rest_segments, 21);
  EXPECT_FALSE(r.lag_median_s.has_value()) << "no lag is made up when nothing was recognised";
  ASSERT_TRUE(r.wrong_median_s && r.wrong_p90_s);
  EXPECT_EQ(*r.wrong_median_s, 0.0);
  EXPECT_EQ(*r.wrong_p90_s, 0.0);

  // Each known take shows its own label from 0.5 s after its start for a second; each unknown
  // take shows "boxing" for 10 frames; one rest shows "throw" in its middle.
  w = resting_walk(p);
  auto show = [&](int from, int n, const std::string& label) {
    const auto [clip, frame] = labelled_frame(p, label);
    ASSERT_GE(clip, 0) << label;
    for (int t = from; t < from + n; ++t) w.clip[ix(t)] = clip, w.frame[ix(t)] = frame;
  };
  int rest_with_error = -1;
  for (std::size_t i = 0; i < p.stream.segments.size(); ++i) {
    const auto& seg = p.stream.segments[i];
    if (seg.kind == SegmentKind::action) show(seg.first + 30, 60, seg.label);
    if (seg.kind == SegmentKind::unknown) show(seg.first + 30, 10, "boxing");
    if (seg.kind == SegmentKind::rest && i == 6)
      show(seg.first + 120, 10, "throw"), rest_with_error = static_cast<int>(i);
  }
  r = score_walk(p.graph, p.db, p.stream, w, kActions, 1.0);
  EXPECT_DOUBLE_EQ(r.accuracy, 1.0);
  ASSERT_TRUE(r.lag_median_s && r.lag_p90_s);
  EXPECT_NEAR(*r.lag_median_s, 0.5, 1e-9);
  EXPECT_NEAR(*r.lag_p90_s, 0.5, 1e-9);
  for (const auto& [u, e] : r.type2_error) EXPECT_EQ(e, 1.0) << u;
  // Each unknown take showed "boxing" for 10 frames: that long of wrong action, for every one.
  EXPECT_NEAR(*r.wrong_median_s, 10 / p.stream.rate_hz, 1e-12);
  EXPECT_NEAR(*r.wrong_p90_s, 10 / p.stream.rate_hz, 1e-12);
  for (const auto& t : r.takes)
    EXPECT_NEAR(t.wrong_s, t.kind == SegmentKind::unknown ? 10 / p.stream.rate_hz : 0.0, 1e-12) << t.take;
  EXPECT_NEAR(r.type1_error, 1.0 / 21, 1e-12);
  ASSERT_GT(rest_with_error, 0);

  // A take showing another label longer than its own is IR; lag counts its own label's first frame.
  const auto& seg = *std::find_if(p.stream.segments.begin(), p.stream.segments.end(), [](const StreamSegment& s) {
    return s.kind == SegmentKind::action && s.label != "bowling";
  });
  show(seg.first + 10, 100, "bowling");
  show(seg.first + 110, 20, seg.label);
  r = score_walk(p.graph, p.db, p.stream, w, kActions, 1.0);
  const auto it = std::find_if(r.takes.begin(), r.takes.end(), [&](const TakeResult& t) { return t.take == seg.take; });
  ASSERT_NE(it, r.takes.end());
  EXPECT_EQ(it->outcome, Outcome::ir);
  EXPECT_EQ(it->shown, "bowling");
  EXPECT_EQ(r.confusion.at(seg.label).at("bowling"), 1);
  EXPECT_LT(r.accuracy, 1.0);
}

TEST(Evaluation, BothModesOnOneUtdSubjectAndOursIsBetter) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  EXPECT_EQ(p.train_takes.size(), 16u);
  EXPECT_EQ(p.test_takes.size(), 20u);
  ASSERT_EQ(p.graph.rings.size(), 1u);
  // Train labels are cut to the moving part, within their take: the still ends are rest.
  int labelled = 0;
  for (const auto& l : p.db.labels) {
    const auto& t = p.db.takes[ix(p.db.take_of(l.begin))];
    EXPECT_LE(l.end, t.first + t.frames) << l.name;
    labelled += l.end - l.begin;
  }
  EXPECT_LT(labelled, p.db.frames - 100);
  const EvalResult paper = run_evaluation(p.graph, p.db, p.stream, paper_mode(), kActions, 1.0);
  const EvalResult ours = run_evaluation(p.graph, p.db, p.stream, SearchSettings{}, kActions, 1.0);
  EXPECT_EQ(paper.frames, p.stream.frames);
  // The scores are the docs' (docs/evaluation-protocol.md) and are recorded, not asserted; what
  // is asserted is behaviour: ours never starts an action in the still rest between takes (the
  // onset gate), where the published search, which decides at every clip's middle, does.
  RecordProperty("paper_accuracy", std::to_string(paper.accuracy));
  RecordProperty("match_accuracy", std::to_string(ours.accuracy));
  RecordProperty("match_lag_median_s", std::to_string(ours.lag_median_s.value_or(-1)));
  EXPECT_EQ(ours.type1_error, 0);
  EXPECT_GT(paper.type1_error, 0);
  EXPECT_GT(ours.accuracy, paper.accuracy);
  EXPECT_GT(ours.lag_median_s.value_or(-1), 0);
  EXPECT_THROW(search_mode_from_name("nonsense"), InvalidArgument);
}

// Verification on real data (UTD-MHAD subject 1, trials 1-2 -> 3-4): an unknown arm circle
// that the defaults show as a known action for seconds is cut short, the known takes keep
// their outcome and no action starts in the still rest.
TEST(Evaluation, VerificationCutsTheWrongActionShownForAnUnknownMotion) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  SearchSettings verified;
  verified.match.verify = 1;
  const EvalResult plain = run_evaluation(p.graph, p.db, p.stream, SearchSettings{}, kActions, 1.0);
  const EvalResult checked = run_evaluation(p.graph, p.db, p.stream, verified, kActions, 1.0);
  double wrong_plain = 0, wrong_checked = 0;
  int known = 0, kept = 0;
  for (std::size_t i = 0; i < plain.takes.size(); ++i) {
    const TakeResult &a = plain.takes[i], &b = checked.takes[i];
    ASSERT_EQ(a.take, b.take);
    if (a.kind == SegmentKind::unknown) {
      wrong_plain += a.wrong_s, wrong_checked += b.wrong_s;
      EXPECT_LE(b.wrong_s, a.wrong_s + 1e-9) << a.take;
    } else if (a.kind == SegmentKind::action) {
      ++known;
      kept += a.outcome == b.outcome;
    }
  }
  RecordProperty("wrong_s_plain", std::to_string(wrong_plain));
  RecordProperty("wrong_s_verified", std::to_string(wrong_checked));
  EXPECT_GT(wrong_plain, 2.0) << "the defaults show a known action for the arm circle";
  EXPECT_LT(wrong_checked, 0.5 * wrong_plain);
  EXPECT_EQ(known, 16);
  EXPECT_GE(kept, 15) << "verification leaves the known takes' outcomes as they were";
  EXPECT_EQ(checked.type1_error, 0);
  std::printf("wrong action shown for the unknown takes: %.2f s with the defaults, %.2f s verified\n", wrong_plain,
              wrong_checked);
}

TEST(Evaluation, TrainAndTestMustNotShareTakes) {
  MG_REQUIRE_SHARED_DATA();
  EvalOptions o;
  o.actions = {"boxing"};
  EXPECT_THROW(prepare_protocol(test::data_file("utd-mhad/manifest.csv"), parse_row_filter("subject=1"),
                                parse_row_filter("subject=1;trial=4"), o),
               InvalidArgument);
  EXPECT_THROW(prepare_protocol(test::data_file("utd-mhad/manifest.csv"), parse_row_filter("subject=9"),
                                parse_row_filter("subject=1"), o),
               InvalidArgument);
}

// Fillers: other motions the database holds as rivals that are never started. With eleven of
// the dataset's other wrist actions as fillers no stream frame shows a filler, no action starts
// in still rest, the default pose stays in an action's take and the filler takes' test trials
// stay out of the stream (what the fillers do for subject 5's arm circles is a score, recorded).
// Subject 5's same-subject split in the match mode, as the filler tests run it.
EvalOptions subject5_match() {
  EvalOptions o;
  o.actions = kActions;
  o.unknown = kUnknown;
  o.settings.mode = SearchMode::match;
  return o;
}
const RowFilter kTrain5 = parse_row_filter("subject=5;trial=1,2"), kTest5 = parse_row_filter("subject=5;trial=3,4");

TEST(Evaluation, FillerMotionsAreRivalsThatAreNeverPlayed) {
  MG_REQUIRE_SHARED_DATA();
  const std::string fillers =
      "arm_cross,catch,clap,draw_triangle,draw_x,knock,pickup_throw,push,swipe_left,swipe_right,wave";
  const auto manifest = test::data_file("utd-mhad/manifest.csv");
  const auto &train = kTrain5, &test = kTest5;
  EvalOptions o = subject5_match();
  const Protocol plain = prepare_protocol(manifest, train, test, o);
  o.settings.match.fillers = text::split_list(fillers);
  const Protocol p = prepare_protocol(manifest, train, test, o);

  // The database holds every filler's two train takes; the stream is the same takes as without.
  std::set<std::string> labels;
  for (const auto& l : p.db.labels) labels.insert(l.name);
  for (const auto& f : {"wave", "clap", "pickup_throw"}) EXPECT_TRUE(labels.count(f)) << f;
  EXPECT_EQ(p.train_takes.size(), plain.train_takes.size() + 22);
  EXPECT_EQ(p.test_takes, plain.test_takes);
  const int pose = p.graph.params.default_poses.at(0);
  bool pose_in_action = false;
  for (const auto& l : p.db.labels)
    if (p.db.take_of(l.begin) == p.db.take_of(pose))
      pose_in_action = std::find(kActions.begin(), kActions.end(), l.name) != kActions.end();
  EXPECT_TRUE(pose_in_action);

  const EvalResult without = run_evaluation(plain.graph, plain.db, plain.stream, SearchSettings{}, kActions, 1.0);
  Walk walk;
  const EvalResult with = run_evaluation(p.graph, p.db, p.stream, o.settings, kActions, 1.0, &walk);
  // The circle's Type II with and without fillers is a score (the docs'); recorded here.
  RecordProperty("circle_type2_without", std::to_string(without.type2_error.at("draw_circle_cw")));
  RecordProperty("circle_type2_with", std::to_string(with.type2_error.at("draw_circle_cw")));
  RecordProperty("accuracy_with", std::to_string(with.accuracy));
  EXPECT_EQ(with.type1_error, 0);
  EXPECT_GT(with.accuracy, 0);
  std::vector<char> filler_frame(static_cast<std::size_t>(p.db.frames), 0);
  for (const auto& l : p.db.labels)
    if (std::find(kActions.begin(), kActions.end(), l.name) == kActions.end())
      for (int f = l.begin; f < l.end; ++f) filler_frame[ix(f)] = 1;
  for (const auto& r : p.graph.rings)
    for (int f = r.first; f < r.first + r.length; ++f) filler_frame[ix(f)] = 0;
  int shown = 0;
  for (std::size_t t = 0; t < walk.frame.size(); ++t) shown += filler_frame[ix(walk.frame[t])];
  EXPECT_EQ(shown, 0);

  // A filler that is an action, has no train take or is not a label; fillers in the paper mode.
  o.settings.match.fillers = {"boxing"};
  EXPECT_THROW(prepare_protocol(manifest, train, test, o), InvalidArgument);
  o.settings.match.fillers = {"no_such_action"};
  EXPECT_THROW(prepare_protocol(manifest, train, test, o), InvalidArgument);
  SearchSettings wave;
  wave.match.fillers = {"wave"};
  EXPECT_THROW(make_search(plain.graph, plain.db, wave), InvalidArgument);  // not a label of that database
  o.settings.match.fillers = {"wave"};
  o.settings.mode = SearchMode::paper;
  EXPECT_THROW(prepare_protocol(manifest, train, test, o), InvalidArgument);
}

// The fillers' takes may come from their own filter: never played, they may be trials the test
// filter plays of the actions. The actions' takes still come from the train filter only, the
// stream is unchanged, and a bad or useless filler filter is refused with a message that says so.
TEST(Evaluation, FillerTakesMayComeFromTheirOwnFilter) {
  MG_REQUIRE_SHARED_DATA();
  const auto manifest = test::data_file("utd-mhad/manifest.csv");
  const auto &train = kTrain5, &test = kTest5;
  EvalOptions o = subject5_match();
  o.settings.match.fillers = {"wave", "clap"};
  o.filler_train = "subject=5";
  const Protocol p = prepare_protocol(manifest, train, test, o);
  int actions_12 = 0, fillers_12 = 0, fillers_34 = 0, other = 0;
  for (const auto& take : p.train_takes) {
    const bool late = take.ends_with("_t3") || take.ends_with("_t4");
    const bool filler = take.starts_with("a03_") || take.starts_with("a04_");  // wave, clap
    (filler ? (late ? fillers_34 : fillers_12) : (late ? other : actions_12))++;
  }
  EXPECT_EQ(actions_12, 16);
  EXPECT_EQ(fillers_12, 4);
  EXPECT_EQ(fillers_34, 4);
  EXPECT_EQ(other, 0);
  EXPECT_EQ(p.test_takes.size(), 20u);
  for (const auto& take : p.test_takes) EXPECT_FALSE(take.starts_with("a03_") || take.starts_with("a04_")) << take;

  auto message = [&](const EvalOptions& bad) {
    try {
      prepare_protocol(manifest, train, test, bad);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EvalOptions bad = o;
  bad.filler_train = "subject";
  EXPECT_NE(message(bad).find("filler train filter"), std::string::npos) << message(bad);
  bad.filler_train = "subject=9";
  EXPECT_NE(message(bad).find("filler train filter with the filler"), std::string::npos) << message(bad);
  bad = o;
  bad.settings.match.fillers.clear();
  EXPECT_NE(message(bad).find("no filler"), std::string::npos) << message(bad);
}

// Settings reach the search: with the gyroscope term off, ours plays differently; in the
// paper mode a setting of its own does too.
TEST(SearchSettings, ReachTheSearch) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  Walk a, b, c, d;
  run_evaluation(p.graph, p.db, p.stream, SearchSettings{}, kActions, 1.0, &a);
  run_evaluation(p.graph, p.db, p.stream, match_with({"gyro_weight=0"}), kActions, 1.0, &b);
  EXPECT_NE(a.frame, b.frame);
  run_evaluation(p.graph, p.db, p.stream, paper_mode(), kActions, 1.0, &c);
  run_evaluation(p.graph, p.db, p.stream, parse_search_settings(SearchMode::paper, {"csw=20"}), kActions, 1.0, &d);
  EXPECT_NE(c.frame, d.frame);
  EXPECT_NE(a.frame, c.frame);
}

// The built-in demo performer under the same protocol, so that it runs without ../shared:
// repetitions 1-3 train, 4-5 test, the golf swing held out as the unknown action.
TEST(Evaluation, DemoPerformerUnderTheSameProtocol) {
  const auto dir = test::scratch_dir("demo_eval");
  demo::DemoOptions o;
  o.split_repetitions = true;
  const auto manifest = demo::write_demo(dir, o);
  // Every repetition is its own take, still for a moment on both sides of its label.
  int reps = 0;
  for (const auto& row : read_manifest(manifest)) {
    if (row.metadata.at("repetition") == "0") continue;
    ++reps;
    const Take t = import_manifest_row(row);
    ASSERT_EQ(t.labels.size(), 1u) << row.take;
    EXPECT_GE(t.labels.front().begin, 12) << row.take;
    EXPECT_LE(t.labels.front().end, t.frames() - 12) << row.take;
    EXPECT_EQ(t.sensors.size(), 2u);
  }
  EXPECT_EQ(reps, 45);
  EvalOptions e;
  for (const auto& a : demo::action_names())
    if (a != "golf_swing") e.actions.push_back(a);
  e.unknown = {"golf_swing"};
  const Protocol p =
      prepare_protocol(manifest, parse_row_filter("repetition=1,2,3"), parse_row_filter("repetition=4,5"), e);
  EXPECT_EQ(p.train_takes.size(), 24u);
  EXPECT_EQ(p.test_takes.size(), 18u);
  ASSERT_EQ(p.db.sensor_count(), 2);
  const EvalResult paper = run_evaluation(p.graph, p.db, p.stream, paper_mode(), e.actions, 1.0);
  const EvalResult ours = run_evaluation(p.graph, p.db, p.stream, SearchSettings{}, e.actions, 1.0);
  RecordProperty("paper_accuracy", std::to_string(paper.accuracy));
  RecordProperty("match_accuracy", std::to_string(ours.accuracy));
  // Scores recorded (docs/evaluation-protocol.md); asserted: no start in still rest, and the
  // demo's actions, repeated as recorded but for noise, are shown at all.
  EXPECT_EQ(ours.type1_error, 0);
  EXPECT_GT(ours.accuracy, paper.accuracy);
  EXPECT_GT(ours.lag_median_s.value_or(-1), 0);
  // The same protocol on the project made from the manifest (what the editor runs) gives the same.
  const Protocol q = prepare_protocol(project_from_manifest(manifest), parse_row_filter("repetition=1,2,3"),
                                      parse_row_filter("repetition=4,5"), e);
  EXPECT_EQ(q.train_takes, p.train_takes);
  EXPECT_EQ(q.db.frames, p.db.frames);
  const EvalResult again = run_evaluation(q.graph, q.db, q.stream, SearchSettings{}, e.actions, 1.0);
  EXPECT_EQ(again.accuracy, ours.accuracy);
  EXPECT_EQ(again.type1_error, ours.type1_error);
  EXPECT_EQ(again.lag_median_s, ours.lag_median_s);
}

}  // namespace
}  // namespace mg
