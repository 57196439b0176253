// The published search (paper mode) on the demo performer's own sensors.
#include <gtest/gtest.h>

#include "core/demo/demo.h"
#include "core/runtime/paper_search.h"
#include "tests/unit/search_support.h"

namespace mg {
namespace {

using test::demo;
using test::Demo;
using test::play;

// A motion performed exactly as recorded is shown: each action in its own take (up to a second
// late). How many of the 45 repetitions are is a score, reported here and in the docs.
TEST(PaperSearch, FollowsThePerformersOwnSensorsThroughTheirActions) {
  PaperSearch search(demo().graph, demo().db);
  const test::Retrieval r = test::self_retrieval(search, demo(), 60);
  EXPECT_EQ(r.repetitions, 45);
  RecordProperty("recognised", r.recognised);
  EXPECT_EQ(r.takes_shown, 9) << r.recognised << " of 45 repetitions";
}

TEST(PaperSearch, WhenNothingMatchesTheAvatarIdlesInTheDefaultRing) {
  // Threshold 0: no way is ever good enough, so every decision falls back (gateway, else self
  // loop); starting in a ring, the avatar must stay there whatever the input does.
  const Demo& d = demo();
  PaperParams p;
  p.threshold = 0;
  PaperSearch search(d.graph, d.db, p);
  const auto played = play(search, d.db, d.graph, 5);  // a tennis serve as input
  int outside = 0;
  search.reset();
  const auto& take = d.db.takes[5];
  for (int f = take.first; f < take.first + take.frames; ++f) {
    const SearchStep s = search.step(&d.db.sensor(f, 0));
    outside += d.graph.node(d.graph.edge(s.clip).from).ring < 0;
  }
  EXPECT_EQ(outside, 0);
  for (const auto& labels : played)
    for (const auto& name : demo::action_names()) EXPECT_EQ(labels.count(name), 0u);
}

TEST(PaperSearch, DecidesAtTheMiddleOfEachClipAndTakesTheBestWayUnderTheThreshold) {
  const Demo& d = demo();
  PaperSearch search(d.graph, d.db);
  const auto& take = d.db.takes[5];
  int decisions = 0;
  for (int f = take.first; f < take.first + take.frames; ++f) {
    const int clip = search.current_clip();
    const auto& c = d.graph.edge(clip);
    const SearchStep s = search.step(&d.db.sensor(f, 0));
    ASSERT_EQ(s.clip, clip);
    if (!s.decided) continue;
    ++decisions;
    EXPECT_EQ(s.frame, c.first + (c.last - c.first - 1) / 2);  // the middle frame
    ASSERT_GE(s.chosen, 0);
    const auto& way = d.graph.edge(s.chosen);
    EXPECT_EQ(way.from, c.to);
    if (s.d_min < search.params().threshold) {
      EXPECT_EQ(s.chosen, s.best);
    } else {  // not recognised: a ring gateway or the self loop
      EXPECT_TRUE(way.kind == EdgeKind::self_loop || d.graph.node(way.to).gateway);
    }
  }
  EXPECT_GT(decisions, 20);
}

}  // namespace
}  // namespace mg
