// The novelty checks of the match search on the demo performer with each repetition its own take.
// The acceptance model (core/runtime/acceptance.h): each action's limit is how well its
// repetitions match each other, checked against a direct computation, and a limit nothing can
// meet keeps every motion from starting. Verification (`verify`): an action the input leaves
// halfway is left for the default pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "core/base/index.h"
#include "core/database/database.h"
#include "core/demo/demo.h"
#include "core/graph/graph_build.h"
#include "core/runtime/acceptance.h"
#include "core/runtime/frame_table.h"
#include "core/runtime/match_search.h"
#include "core/runtime/search_settings.h"

namespace mg {
namespace {

struct SplitTakes {
  std::vector<Take> takes;
  std::vector<TakeEntry> entries;
};

// Three repetitions of each action, each its own take, and the held poses.
const SplitTakes& split_takes() {
  static const SplitTakes d = [] {
    demo::DemoOptions o;
    o.repetitions = 3;
    SplitTakes out;
    for (const auto& whole : demo::generate(o)) {
      const bool action = !whole.take.labels.empty() && whole.take.name.find("default") == std::string::npos;
      for (auto& t : action ? demo::split_repetitions(whole) : std::vector<demo::DemoTake>{whole}) {
        TakeEntry e;
        e.name = t.take.name;
        e.labels = t.take.labels;
        for (const auto& s : t.take.sensors)
          e.sensors.push_back({s.name, s.site, {}, {SensorSync::Source::manual, t.sensor_offset_s, 1.0, 1.0}});
        out.entries.push_back(e);
        out.takes.push_back(std::move(t.take));
      }
    }
    return out;
  }();
  return d;
}

struct SplitDemo {
  Database db;
  MotionGraph graph;
};

const SplitDemo& split_demo() {
  static const SplitDemo d = [] {
    SplitDemo out;
    out.db = build_database(split_takes().takes, split_takes().entries, DatabaseParams{});
    out.graph = build_motion_graph(out.db, GraphParams{}).graph;
    return out;
  }();
  return d;
}

TEST(Acceptance, EachActionsLimitIsHowWellItsRepetitionsMatchEachOther) {
  const SplitDemo& d = split_demo();
  const MatchParams p;
  const int W = static_cast<int>(std::lround(p.window_s * d.db.rate_hz));
  const FrameTable table = make_frame_table(d.graph, d.db, p, W);
  ASSERT_EQ(table.classes, 12);  // the nine actions and the three held poses (one take each)
  const AcceptanceLimits worst = acceptance_limits(d.db, table, W, 0, 1.0, 1.0, 1 << 30);
  const AcceptanceLimits half = acceptance_limits(d.db, table, W, 0, 0.5, 2.0, 1 << 30);
  const int S = d.db.sensor_count();
  int learnt = 0;
  for (int c = 0; c < table.classes; ++c) {
    // Directly: for every moving frame of the class, its best match in another take of the class.
    double most = 0;
    std::vector<double> best;
    for (int a = 0; a < d.db.frames; ++a) {
      if (table.motion[ix(a)] != c || !table.moving[ix(a)]) continue;
      double least = std::numeric_limits<double>::infinity();
      for (int b = 0; b < d.db.frames; ++b) {
        if (table.motion[ix(b)] != c || !table.moving[ix(b)] || table.take[ix(b)] == table.take[ix(a)]) continue;
        double sum = 0;
        for (int i = 0; i < W; ++i)
          for (int s = 0; s < S; ++s)
            sum += (d.db.sensor(std::max(a - i, table.take_first[ix(a)]), s) -
                    d.db.sensor(std::max(b - i, table.take_first[ix(b)]), s))
                       .squaredNorm();
        least = std::min(least, sum / (W * S));
      }
      best.push_back(least);
      most = std::max(most, least);
    }
    if (best.empty() || !std::isfinite(most)) {  // a held pose: one take, nothing to learn from
      EXPECT_TRUE(std::isinf(worst.acc[ix(c)])) << c;
      continue;
    }
    ++learnt;
    ASSERT_GT(best.size(), 30u) << c;
    EXPECT_NEAR(worst.acc[ix(c)], most, 1e-9 * std::max(1.0, most)) << "class " << c;
    EXPECT_GT(worst.acc[ix(c)], 0) << "the repetitions differ";
    EXPECT_LT(half.acc[ix(c)], 2 * most) << "the median is below the worst";
    EXPECT_GT(half.acc[ix(c)], 0);
  }
  EXPECT_EQ(learnt, 9);
}

// Counted: the steps that start an action from the search (the rule `started`).
TEST(Acceptance, ALimitNothingMeetsStartsNoMotionAndNoneLeavesTheSearchAsItWas) {
  const SplitDemo& d = split_demo();
  const auto shown = [&](const MatchParams& p) {
    MatchSearch search(d.graph, d.db, p);
    int actions = 0;
    // Each repetition after two seconds of a held pose (the avatar at rest).
    const auto& pose = *std::find_if(d.db.takes.begin(), d.db.takes.end(),
                                     [](const DatabaseTake& t) { return t.name.find("default") != std::string::npos; });
    for (std::size_t t = 0; t < d.db.takes.size(); ++t) {
      if (d.db.takes[t].name.find("default") != std::string::npos) continue;
      search.reset();
      // The recorded frames a little off (0.02 g on one axis), as no performance repeats a
      // recording exactly: d is never 0.
      const auto input = [&](int f) {
        std::vector<Eigen::Vector3f> v;
        for (int k = 0; k < d.db.sensor_count(); ++k) v.push_back(d.db.sensor(f, k) + Eigen::Vector3f(0.02f, 0, 0));
        return v;
      };
      for (int f = pose.first; f < pose.first + 120; ++f) search.step(input(f).data());
      for (int f = d.db.takes[t].first; f < d.db.takes[t].first + d.db.takes[t].frames; ++f) {
        const SearchStep s = search.step(input(f).data());
        actions += s.why.rule == SearchRule::started;
      }
    }
    return actions;
  };
  MatchParams off, none, generous;
  none.accept_q = 1.0;
  none.accept_scale = 1e-12;
  generous.accept_q = 1.0;
  generous.accept_scale = 100;
  const int base = shown(off);
  EXPECT_GE(base, 20) << "the performer's own repetitions are started (27 in all)";
  EXPECT_EQ(shown(none), 0);
  EXPECT_EQ(shown(generous), base);
}

// Each action is started from rest, then halfway through the input turns into a motion the
// performer never recorded: with verification the avatar is back at rest within a second and starts nothing
// before the input is still again; without it, it plays on.
TEST(Verification, AnActionTheInputLeavesGoesBackToRestAndNothingStartsUntilTheInputIsStill) {
  const SplitDemo& d = split_demo();
  const auto& pose = *std::find_if(d.db.takes.begin(), d.db.takes.end(),
                                   [](const DatabaseTake& t) { return t.name.find("default") != std::string::npos; });
  const auto input = [&](int f) {  // a little off the recording, as in the test above
    std::vector<Eigen::Vector3f> v;
    for (int k = 0; k < d.db.sensor_count(); ++k) v.push_back(d.db.sensor(f, k) + Eigen::Vector3f(0.02f, 0, 0));
    return v;
  };
  struct Outcome {
    int tried = 0, back_at_rest = 0, started_while_astray = 0, left_rules = 0;
  };
  const auto run = [&](const MatchParams& p) {
    MatchSearch search(d.graph, d.db, p);
    Outcome o;
    const int second = static_cast<int>(d.db.rate_hz);
    for (std::size_t t = 0; t < d.db.takes.size(); ++t) {
      const auto& take = d.db.takes[t];
      if (take.name.find("default") != std::string::npos) continue;
      search.reset();
      for (int f = pose.first; f < pose.first + 2 * second; ++f) search.step(input(f).data());
      // Its own recording until it is shown (and a fifth of a second more).
      int f = take.first, shown_for = -1;
      for (; f < take.first + take.frames && shown_for < second / 5; ++f) {
        const SearchStep s = search.step(input(f).data());
        if (shown_for >= 0 || s.why.rule == SearchRule::started) ++shown_for;
      }
      if (shown_for < 0 || f >= take.first + take.frames - second / 2) continue;  // never shown, or too late to leave
      // A motion the performer never recorded: every sensor circling at 3 Hz, 1.2 g.
      ++o.tried;
      bool at_rest = false;
      for (int k = 0; k < second; ++k) {
        std::vector<Eigen::Vector3f> v = input(pose.first);
        const double a = 2 * std::numbers::pi * 3 * k / d.db.rate_hz;
        for (auto& x : v)
          x += 1.2f * Eigen::Vector3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0);
        const SearchStep s = search.step(v.data());
        o.left_rules += s.decided && s.why.rule == SearchRule::left;
        if (at_rest && s.why.rule == SearchRule::started) ++o.started_while_astray;
        at_rest = at_rest || search.motion_of(s.frame) < 0;
      }
      o.back_at_rest += at_rest;
    }
    return o;
  };
  MatchParams off, on;
  on.verify = 1;
  const Outcome a = run(off), b = run(on);
  ASSERT_GE(b.tried, 15) << "actions started and then left (27 repetitions in all)";
  EXPECT_EQ(a.tried, b.tried) << "the same starts: verification only acts once an action plays";
  EXPECT_GE(b.back_at_rest, b.tried * 9 / 10) << b.back_at_rest << " of " << b.tried;
  EXPECT_GE(b.left_rules, b.back_at_rest / 2) << "the way to rest is taken as the rule `left`";
  EXPECT_EQ(b.started_while_astray, 0);
  EXPECT_LT(a.back_at_rest, b.back_at_rest) << "without verification the avatar plays on";
  std::printf("left for rest within 1 s: %d of %d with verify=1, %d without\n", b.back_at_rest, b.tried,
              a.back_at_rest);
}

// Each of the demo's nine actions left out of the graph in turn and then performed (its three
// repetitions, each after 2 s of the default pose). With the rejection model (the acceptance
// limits, at the sure preset) no frame of any action is shown for it, while every repetition of
// the action after it, still in the graph, is shown. The defaults without the model show some.
TEST(Verification, AnActionLeftOutOfTheGraphIsNeverShownWhenPerformed) {
  const SplitTakes& all = split_takes();
  const SplitDemo& whole = split_demo();
  const auto& names = demo::action_names();
  const auto action_of = [&](const std::string& take) {  // "demo_<action>_r<N>"
    for (const auto& n : names)
      if (take.rfind("demo_" + n + "_r", 0) == 0) return n;
    return std::string{};
  };
  const auto is_action = [&](const std::vector<std::string>& labels) {
    return std::any_of(labels.begin(), labels.end(),
                       [&](const std::string& l) { return std::find(names.begin(), names.end(), l) != names.end(); });
  };
  const auto pose = std::find_if(whole.db.takes.begin(), whole.db.takes.end(),
                                 [](const DatabaseTake& t) { return t.name.find("default") != std::string::npos; });
  ASSERT_NE(pose, whole.db.takes.end());
  MatchParams model = with_responsiveness(MatchParams{}, Responsiveness::sure);
  model.accept_q = 0.5;
  const MatchParams plain;
  int unknown_model = 0, unknown_plain = 0, known = 0, known_model = 0, known_plain = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    SplitTakes kept;
    for (std::size_t t = 0; t < all.takes.size(); ++t)
      if (action_of(all.entries[t].name) != names[k])
        kept.takes.push_back(all.takes[t]), kept.entries.push_back(all.entries[t]);
    ASSERT_EQ(kept.takes.size() + 3, all.takes.size()) << names[k];
    const Database db = build_database(kept.takes, kept.entries, DatabaseParams{});
    const MotionGraph g = build_motion_graph(db, GraphParams{}).graph;
    MatchSearch with_model(g, db, model), without(g, db, plain);
    // Frames of the take during which the avatar shows an action.
    const auto perform = [&](MatchSearch& search, const DatabaseTake& take) {
      search.reset();
      for (int f = pose->first; f < pose->first + 120; ++f) search.step(&whole.db.sensor(f, 0));
      int frames = 0;
      for (int f = take.first; f < take.first + take.frames; ++f)
        frames += is_action(g.edge(search.step(&whole.db.sensor(f, 0)).clip).labels);
      return frames;
    };
    for (const auto& take : whole.db.takes) {
      const std::string a = action_of(take.name);
      if (a == names[k]) {
        const int shown = perform(with_model, take);
        EXPECT_EQ(shown, 0) << take.name << " (left out of the graph) showed an action for " << shown << " frames";
        unknown_model += shown;
        unknown_plain += perform(without, take);
      } else if (a == names[(k + 1) % names.size()]) {
        ++known;
        known_model += perform(with_model, take) > 0;
        known_plain += perform(without, take) > 0;
      }
    }
  }
  EXPECT_EQ(known, 27);
  EXPECT_EQ(known_model, known) << "every repetition of an action in the graph is still shown";
  EXPECT_EQ(known_plain, known);
  EXPECT_EQ(unknown_model, 0);
  EXPECT_GT(unknown_plain, 100) << "without the model, left-out actions are shown as similar ones";
  std::printf("frames of action shown for left-out actions: %d with the model, %d with the defaults\n", unknown_model,
              unknown_plain);
}

}  // namespace
}  // namespace mg
