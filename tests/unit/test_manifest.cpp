#include <gtest/gtest.h>

#include <fstream>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/database/manifest.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

TEST(Manifest, UtdMhadRowsAndMetadata) {
  MG_REQUIRE_SHARED_DATA();
  const auto rows = read_manifest(test::data_file("utd-mhad/manifest.csv"));
  EXPECT_EQ(rows.size(), 646u);
  int wrist = 0, hip = 0;
  for (const auto& r : rows) {
    EXPECT_TRUE(std::filesystem::exists(r.motion)) << r.motion;
    EXPECT_TRUE(std::filesystem::exists(r.sensor)) << r.sensor;
    EXPECT_EQ(r.metadata.count("subject"), 1u);
    EXPECT_EQ(r.metadata.count("trial"), 1u);
    wrist += r.sensor_site == "right_wrist";
    hip += r.sensor_site == "right_hip";
  }
  EXPECT_EQ(wrist + hip, 646);
  EXPECT_GT(hip, 0);
}

TEST(Manifest, ImportsTakesWithSensorsLabelsAndMetadata) {
  MG_REQUIRE_SHARED_DATA();
  const auto rows = read_manifest(test::data_file("utd-mhad/manifest.csv"));
  const auto it = std::find_if(rows.begin(), rows.end(), [](const ManifestRow& r) { return r.take == "a01_s1_t1"; });
  ASSERT_NE(it, rows.end());
  const Take t = import_manifest_row(*it);
  EXPECT_EQ(t.name, "a01_s1_t1");
  EXPECT_EQ(t.format, "nexus_csv");
  ASSERT_TRUE(t.markers);
  EXPECT_EQ(t.markers->markers(), 20);
  ASSERT_EQ(t.sensors.size(), 1u);
  EXPECT_EQ(t.sensors[0].site, "right_wrist");
  EXPECT_EQ(t.sensors[0].samples(), 160);
  ASSERT_EQ(t.labels.size(), 1u);
  EXPECT_EQ(t.labels[0].name, "swipe_left");
  EXPECT_EQ(t.labels[0].end, t.frames());
  EXPECT_EQ(t.metadata.at("subject"), "1");
  EXPECT_EQ(t.metadata.at("trial"), "1");
  // Motion and sensor cover the same performance (3.2 s here).
  EXPECT_NEAR(t.duration_s(), t.sensors[0].duration_s(), 0.1);
}

TEST(Manifest, RelativePathsAndErrorsNameTheRow) {
  const auto dir = test::scratch_dir("manifest");
  std::filesystem::create_directories(dir / "takes");
  write_file_atomic(dir / "takes" / "one.csv", "time_s,acc_x_g,acc_y_g,acc_z_g\n0,0,1,0\n0.01,0,1,0\n");
  write_file_atomic(dir / "m.csv", "take,action,motion,sensor,sensor_site,studio\nt1,idle,takes/one.csv,,,A\n");
  const auto takes = import_manifest(dir / "m.csv");
  ASSERT_EQ(takes.size(), 1u);
  EXPECT_EQ(takes[0].sensors.size(), 1u);
  EXPECT_EQ(takes[0].metadata.at("studio"), "A");

  write_file_atomic(dir / "bad.csv", "take,action,motion\nt1,idle,takes/one.csv\nt2,idle,takes/missing.bvh\n");
  try {
    import_manifest(dir / "bad.csv");
    FAIL();
  } catch (const ParseError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("bad.csv:line 3: take 't2':"), std::string::npos) << w;
    EXPECT_NE(w.find("missing.bvh"), std::string::npos) << w;
  }
  write_file_atomic(dir / "dup.csv", "take,motion\nt1,a.bvh\nt1,b.bvh\n");
  try {
    read_manifest(dir / "dup.csv");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), (dir / "dup.csv").string().append(":line 3: take 't1' is listed twice").c_str());
  }
}

TEST(Manifest, LabelsColumnGivesFrameRanges) {
  const auto dir = test::scratch_dir("manifest_labels");
  const std::string bvh = std::string(MG_FIXTURES_DIR) + "/t_pose.bvh";
  write_file_atomic(dir / "m.csv", "take,action,motion,labels\nt,pose," + bvh + ",raise:0-2;hold:2-3\n");
  const auto takes = import_manifest(dir / "m.csv");
  ASSERT_EQ(takes[0].labels.size(), 2u);
  EXPECT_EQ(takes[0].labels[0].name, "raise");
  EXPECT_EQ(takes[0].labels[0].end, 2);
  EXPECT_EQ(takes[0].labels[1].begin, 2);
  write_file_atomic(dir / "bad.csv", "take,motion,labels\nt," + bvh + ",raise:5-2\n");
  EXPECT_EQ(
      test::parse_error_of([&] { read_manifest(dir / "bad.csv"); }),
      (dir / "bad.csv").string() + ":line 2: label 'raise:5-2': expected name:begin-end with frames begin <= end");
  write_file_atomic(dir / "long.csv", "take,motion,labels\nt," + bvh + ",raise:0-9\n");
  const std::string msg = test::parse_error_of([&] { import_manifest(dir / "long.csv"); });
  EXPECT_NE(msg.find("label 'raise' ends at frame 9, the take has 3"), std::string::npos) << msg;
}

TEST(Manifest, ProgressCanCancel) {
  MG_REQUIRE_SHARED_DATA();
  std::size_t calls = 0;
  const auto takes =
      import_manifest(test::data_file("utd-mhad/manifest.csv"), {}, [&](std::size_t done, std::size_t total) {
        ++calls;
        EXPECT_EQ(total, 646u);
        return done < 5;
      });
  EXPECT_EQ(takes.size(), 5u);
  EXPECT_EQ(calls, 5u);
}

}  // namespace
}  // namespace mg
