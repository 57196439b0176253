// The build dialog's stage list and time-left estimate, driven with made-up clock times.
#include <gtest/gtest.h>

#include "editor/jobs/build_progress.h"

namespace mg::editor {
namespace {

using State = BuildProgress::State;

TEST(BuildProgress, EstimatesTheRunningStageFromItsOwnRate) {
  BuildProgress p;
  ASSERT_EQ(p.stages().size(), 7u);
  EXPECT_EQ(p.running(), -1);
  p.report("takes", 0, 0.0);
  p.report("takes", 1, 2.0);
  p.report("distance", 0, 2.0);
  EXPECT_EQ(p.stages()[0].state, State::done);
  EXPECT_DOUBLE_EQ(p.stages()[0].seconds, 2.0);
  EXPECT_EQ(p.running(), 1);
  // Too early to say: 1 % in, and then 0.3 s in.
  p.report("distance", 0.01, 12.0);
  EXPECT_FALSE(p.left_s());
  BuildProgress early;
  early.report("distance", 0.5, 0.0);
  early.report("distance", 0.6, 0.3);
  EXPECT_FALSE(early.left_s());
  // A quarter in after 20 s: 60 s left at that rate.
  p.report("distance", 0.25, 22.0);
  ASSERT_TRUE(p.left_s());
  EXPECT_NEAR(*p.left_s(), 60.0, 1e-9);
  // The overall bar: the takes' share plus a quarter of the distances'.
  EXPECT_NEAR(p.overall(), 0.2 + 0.7 * 0.25, 1e-12);
  // A stage reporting only its start gets its time from the clock, and no estimate.
  p.report("candidates", 0, 80.0);
  EXPECT_DOUBLE_EQ(p.stages()[1].seconds, 78.0);
  p.tick(83.5);
  EXPECT_DOUBLE_EQ(p.stages()[2].seconds, 3.5);
  EXPECT_FALSE(p.left_s());
  // The clock never runs back; a stage the build does not know is ignored.
  p.tick(70);
  EXPECT_DOUBLE_EQ(p.stages()[2].seconds, 3.5);
  p.report("no such stage", 0.5, 84.0);
  EXPECT_EQ(p.running(), 2);
  // Stages jumped over end with no time; "done" ends them all.
  p.report("merge", 0, 85.0);
  EXPECT_EQ(p.stages()[3].state, State::done);
  EXPECT_DOUBLE_EQ(p.stages()[3].seconds, 0.0);
  p.report("done", 1, 86.0);
  EXPECT_EQ(p.running(), -1);
  for (const auto& s : p.stages()) EXPECT_EQ(s.state, State::done) << s.id;
  EXPECT_DOUBLE_EQ(p.stages()[5].seconds, 1.0);
  EXPECT_NEAR(p.overall(), 1.0, 1e-12);
}

TEST(BuildProgress, ADistanceOnlyPreparationHasTwoStages) {
  BuildProgress p(false);
  ASSERT_EQ(p.stages().size(), 2u);
  p.report("distance", 0.5, 1.0);
  EXPECT_NEAR(p.overall(), 0.25 + 0.75 * 0.5, 1e-12);
}

TEST(BuildProgress, DurationsReadAsPeopleSayThem) {
  EXPECT_EQ(BuildProgress::duration(0.4), "under a second");
  EXPECT_EQ(BuildProgress::duration(-3), "under a second");
  EXPECT_EQ(BuildProgress::duration(40.2), "about 40 s");
  EXPECT_EQ(BuildProgress::duration(130), "about 2 min 10 s");
  EXPECT_EQ(BuildProgress::duration(3 * 3600 + 125), "about 3 h 2 min");
}

}  // namespace
}  // namespace mg::editor
