#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/base/error.h"
#include "core/database/database.h"
#include "core/demo/demo.h"
#include "core/graph/graph_build.h"
#include "core/runtime/match_search.h"
#include "core/runtime/online_search.h"
#include "tests/unit/demo_support.h"

namespace mg {
namespace {

struct Demo {
  Database db;
  MotionGraph graph;
};

const Demo& demo() {
  static const Demo d = [] {
    Demo out;
    out.db = test::demo_database();
    out.graph = build_motion_graph(out.db, GraphParams{}).graph;
    return out;
  }();
  return d;
}

// Plays a take's own sensor frames through the search; returns the labels played per frame.
std::vector<std::set<std::string>> play(LocalSearch& search, const Database& db, const MotionGraph& g, int take) {
  const auto& t = db.takes[static_cast<std::size_t>(take)];
  std::vector<std::set<std::string>> played;
  for (int f = t.first; f < t.first + t.frames; ++f) {
    const SearchStep s = search.step(&db.sensor(f, 0));
    const auto& labels = g.edges[static_cast<std::size_t>(s.clip)].labels;
    played.emplace_back(labels.begin(), labels.end());
  }
  return played;
}

// Plays each of the nine action takes (five repetitions each) through the search from its
// start; returns how many repetitions were recognised: a clip with the repetition's label plays
// before it ends plus `grace` frames.
int recognised_repetitions(LocalSearch& search, const Demo& d, int grace) {
  int recognised = 0, repetitions = 0;
  for (std::size_t t = 0; t < 9; ++t) {
    search.reset();
    const auto played = play(search, d.db, d.graph, static_cast<int>(t));
    const auto& take = d.db.takes[t];
    for (const auto& l : d.db.labels) {
      if (l.begin < take.first || l.end > take.first + take.frames) continue;
      ++repetitions;
      bool hit = false;
      for (int f = l.begin; f < std::min(take.first + take.frames, l.end + grace); ++f)
        hit |= played[static_cast<std::size_t>(f - take.first)].count(l.name) > 0;
      recognised += hit;
    }
  }
  EXPECT_EQ(repetitions, 45);
  return recognised;
}

TEST(OnlineSearch, FollowsThePerformersOwnSensorsThroughTheirActions) {
  OnlineSearch search(demo().graph, demo().db);
  const int recognised = recognised_repetitions(search, demo(), 60);  // up to a second late
  RecordProperty("recognised", recognised);
  EXPECT_GE(recognised, 40) << recognised << " of 45";
}

// Ours on the same takes, within each repetition: every one of them starts its motion from rest.
// The timing rules count from each repetition's onset, on both sides, not from the take's start.
TEST(MatchSearch, RecognisesEveryRepetitionOfALongTake) {
  MatchSearch search(demo().graph, demo().db);
  const int recognised = recognised_repetitions(search, demo(), 0);
  RecordProperty("recognised", recognised);
  EXPECT_GE(recognised, 44) << recognised << " of 45";
}

// Fillers on the demo performer: two of its actions held as fillers are never shown, not even
// when the performer does exactly what they recorded; the other seven are still recognised.
TEST(MatchSearch, FillersAreNeverShownAndTheOtherActionsStillAre) {
  const Demo& d = demo();
  const auto& names = demo::action_names();
  MatchParams p;
  p.fillers = {names[1], names[4]};
  MatchSearch search(d.graph, d.db, p);
  int shown_filler = 0, shown_other_in_filler = 0, repetitions = 0, recognised = 0;
  for (std::size_t t = 0; t < 9; ++t) {
    search.reset();
    const auto played = play(search, d.db, d.graph, static_cast<int>(t));
    const auto& take = d.db.takes[t];
    bool filler_take = false;
    for (const auto& l : d.db.labels) {
      if (l.begin < take.first || l.end > take.first + take.frames) continue;
      const bool filler = l.name == p.fillers[0] || l.name == p.fillers[1];
      filler_take |= filler;
      if (filler) continue;
      ++repetitions;
      bool hit = false;
      for (int f = l.begin; f < l.end; ++f) hit |= played[static_cast<std::size_t>(f - take.first)].count(l.name) > 0;
      recognised += hit;
    }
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
  EXPECT_GE(recognised, 34) << recognised << " of 35";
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
  EXPECT_GE(recognised_repetitions(sure, d, 0), 44);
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

TEST(OnlineSearch, WhenNothingMatchesTheAvatarIdlesInTheDefaultRing) {
  // Threshold 0: no way is ever good enough, so every decision falls back (gateway, else self
  // loop); starting in a ring, the avatar must stay there whatever the input does.
  const Demo& d = demo();
  SearchParams p;
  p.threshold = 0;
  OnlineSearch search(d.graph, d.db, p);
  const auto played = play(search, d.db, d.graph, 5);  // a tennis serve as input
  int outside = 0;
  search.reset();
  const auto& take = d.db.takes[5];
  for (int f = take.first; f < take.first + take.frames; ++f) {
    const SearchStep s = search.step(&d.db.sensor(f, 0));
    outside += d.graph.nodes[static_cast<std::size_t>(d.graph.edges[static_cast<std::size_t>(s.clip)].from)].ring < 0;
  }
  EXPECT_EQ(outside, 0);
  for (const auto& labels : played)
    for (const auto& name : demo::action_names()) EXPECT_EQ(labels.count(name), 0u);
}

TEST(OnlineSearch, DecidesAtTheMiddleOfEachClipAndTakesTheBestWayUnderTheThreshold) {
  const Demo& d = demo();
  OnlineSearch search(d.graph, d.db);
  const auto& take = d.db.takes[5];
  int decisions = 0;
  for (int f = take.first; f < take.first + take.frames; ++f) {
    const int clip = search.current_clip();
    const auto& c = d.graph.edges[static_cast<std::size_t>(clip)];
    const SearchStep s = search.step(&d.db.sensor(f, 0));
    ASSERT_EQ(s.clip, clip);
    if (!s.decided) continue;
    ++decisions;
    EXPECT_EQ(s.frame, c.first + (c.last - c.first - 1) / 2);  // the middle frame
    ASSERT_GE(s.chosen, 0);
    const auto& way = d.graph.edges[static_cast<std::size_t>(s.chosen)];
    EXPECT_EQ(way.from, c.to);
    if (s.d_min < search.params().threshold) {
      EXPECT_EQ(s.chosen, s.best);
    } else {  // not recognised: a ring gateway or the self loop
      EXPECT_TRUE(way.kind == EdgeKind::self_loop || d.graph.nodes[static_cast<std::size_t>(way.to)].gateway);
    }
  }
  EXPECT_GT(decisions, 20);
}

}  // namespace
}  // namespace mg
