// Importing takes from files and folders (File > Import takes): a session folder made of real
// recordings (UTD-MHAD Nexus exports with their accelerometer CSVs, a CMU BVH with a CSV named
// after it, HDM05's AMC with its ASF and the same take's C3D), with a file that is no take, a
// sensor that fits no motion, a link, a hidden file and a truncated C3D among them.
#include <gtest/gtest.h>

#include <fstream>

#include "core/base/error.h"
#include "core/database/session_import.h"
#include "tests/unit/session_support.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

const ImportItem* item_named(const ImportPlan& plan, const std::string& name) {
  for (const auto& i : plan.items)
    if (i.name == name) return &i;
  return nullptr;
}

std::string why_skipped(const ImportPlan& plan, const std::string& file) {
  for (const auto& s : plan.skipped)
    if (s.path.filename() == file) return s.why;
  return "(not skipped)";
}

TEST(SessionImport, PairsSensorsByNameAndListsWhatItDoesNotImport) {
  MG_REQUIRE_SHARED_DATA();
  const test::Session s = test::make_session("import_plan");
  const ImportPlan plan = plan_import({s.dir}, Project{});
  std::vector<std::string> names;
  for (const auto& i : plan.items) names.push_back(i.name);
  EXPECT_EQ(names, (std::vector<std::string>{"a01_s1_t1", "a01_s1_t2", "131_01", "HDM_dg_06-03_03_120",
                                             "HDM_dg_06-03_03_120_2", "iron_cut"}));
  ASSERT_TRUE(item_named(plan, "a01_s1_t1"));
  EXPECT_EQ(item_named(plan, "a01_s1_t1")->sensor.filename(), "a01_s1_t1.accel.csv");
  EXPECT_EQ(item_named(plan, "a01_s1_t2")->sensor.filename(), "a01_s1_t2.accel.csv");
  EXPECT_EQ(item_named(plan, "131_01")->sensor.filename(), "131_01_wrist.csv") << "the motion's name, then '_'";
  EXPECT_EQ(item_named(plan, "HDM_dg_06-03_03_120")->skeleton.filename(), "HDM_dg.asf");
  EXPECT_TRUE(item_named(plan, "HDM_dg_06-03_03_120")->sensor.empty());
  std::vector<std::string> unpaired;
  for (const auto& u : plan.unpaired_sensors) unpaired.push_back(u.filename().string());
  EXPECT_EQ(unpaired, (std::vector<std::string>{"a99_s9_t9.accel.csv"}));
  EXPECT_EQ(why_skipped(plan, "planted.bvh"), "a link inside a folder: not followed");
  EXPECT_EQ(why_skipped(plan, "notes.txt"), "not a motion, skeleton or accelerometer file this program reads");
  EXPECT_EQ(why_skipped(plan, ".DS_Store"), "(not skipped)") << "hidden files are passed over";
  EXPECT_EQ(plan.skipped.size(), 2u);

  // Each planned take reads in full, but the one cut short, which names itself.
  for (const auto& item : plan.items) {
    if (item.name == "iron_cut") {
      try {
        import_item(item);
        ADD_FAILURE() << "the truncated C3D imported";
      } catch (const ParseError& e) {
        EXPECT_NE(std::string(e.what()).find("iron_cut.c3d"), std::string::npos) << e.what();
      }
      continue;
    }
    const auto [take, entry] = import_item(item);
    EXPECT_GT(take.frames(), 1) << item.name;
    EXPECT_EQ(entry.name, item.name);
    EXPECT_EQ(entry.motion, item.motion);
    EXPECT_EQ(entry.sensors.size(), item.sensor.empty() ? 0u : 1u) << item.name;
    EXPECT_EQ(take.sensors.size(), entry.sensors.size()) << item.name;
  }
  const auto [t1, e1] = import_item(*item_named(plan, "a01_s1_t1"));
  EXPECT_EQ(t1.frames(), 48) << "the Nexus export's frame count";
  EXPECT_EQ(e1.sensor, s.dir / "a01_s1_t1.accel.csv");
}

TEST(SessionImport, TakesAlreadyInTheProjectAreSkippedAndNewNamesNeverClash) {
  MG_REQUIRE_SHARED_DATA();
  const test::Session s = test::make_session("import_again");
  const ImportPlan first = plan_import({s.dir / "a01_s1_t1.trajectories.csv", s.dir / "a01_s1_t1.accel.csv"}, {});
  ASSERT_EQ(first.items.size(), 1u);
  Project p;
  p.takes.push_back(import_item(first.items[0]).second);
  TakeEntry other;
  other.name = "a01_s1_t2";  // a take of that name from elsewhere
  other.motion = "/elsewhere/a01_s1_t2.bvh";
  p.takes.push_back(other);
  // The folder and one of its files given again: each file once.
  const ImportPlan again = plan_import({s.dir, s.dir / "a01_s1_t2.trajectories.csv"}, p);
  EXPECT_EQ(why_skipped(again, "a01_s1_t1.trajectories.csv"), "already in the project as take 'a01_s1_t1'");
  EXPECT_FALSE(item_named(again, "a01_s1_t1"));
  ASSERT_TRUE(item_named(again, "a01_s1_t2_2"));
  EXPECT_FALSE(item_named(again, "a01_s1_t2"));
  int of_t2 = 0;
  for (const auto& i : again.items) of_t2 += i.motion.filename() == "a01_s1_t2.trajectories.csv";
  EXPECT_EQ(of_t2, 1);
  EXPECT_EQ(item_named(again, "a01_s1_t2_2")->sensor.filename(), "a01_s1_t2.accel.csv");
  EXPECT_EQ(why_skipped(again, "a01_s1_t1.accel.csv"), "already the sensor file of take 'a01_s1_t1'");
  EXPECT_EQ(plan_import({s.dir / "missing.c3d"}, p).skipped.front().why, "no such file");
}

TEST(SessionImport, AFolderTreeLargerThanAnySessionIsRefused) {
  const auto dir = test::scratch_dir("import_huge") / "disk";
  fs::create_directories(dir);
  for (std::size_t i = 0; i <= kMaxImportFiles; ++i) std::ofstream(dir / std::to_string(i));
  try {
    plan_import({dir}, {});
    FAIL() << "a tree of " << kMaxImportFiles + 1 << " files was planned";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("more than 20000 files"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mg
