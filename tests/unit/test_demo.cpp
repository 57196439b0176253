#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/base/file.h"
#include "core/base/index.h"
#include "core/database/manifest.h"
#include "core/database/take_sync.h"
#include "core/demo/demo.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

TEST(Demo, SameSeedSameFilesOtherSeedOtherFiles) {
  const auto a = test::scratch_dir("demo_a"), b = test::scratch_dir("demo_b"), c = test::scratch_dir("demo_c");
  demo::DemoOptions o;
  o.repetitions = 2;
  demo::write_demo(a, o);
  demo::write_demo(b, o);
  o.seed = 2;
  demo::write_demo(c, o);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(a)) {
    const auto name = e.path().filename();
    EXPECT_EQ(read_file(e.path()), read_file(b / name)) << name;
    if (name != "manifest.csv" && name.string().find("default") == std::string::npos) {
      EXPECT_NE(read_file(e.path()), read_file(c / name)) << name;
    }
    ++files;
  }
  EXPECT_EQ(files, 12 * 2 + 1);
}

class DemoFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(test::scratch_dir("demo_files"));
    manifest_ = new std::filesystem::path(demo::write_demo(*dir_));
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete manifest_;
  }
  static std::filesystem::path* dir_;
  static std::filesystem::path* manifest_;
};
std::filesystem::path* DemoFiles::dir_ = nullptr;
std::filesystem::path* DemoFiles::manifest_ = nullptr;

TEST_F(DemoFiles, TheOrdinaryImportersReadItBack) {
  const auto takes = import_manifest(*manifest_);
  ASSERT_EQ(takes.size(), 12u);
  std::set<std::string> actions;
  const double step = 6.0 / 511.0;
  for (const Take& t : takes) {
    ASSERT_TRUE(t.skeleton);
    EXPECT_EQ(t.skeleton->joint_count(), 21);
    EXPECT_NEAR(t.rate_hz(), 60.0, 1e-6);
    EXPECT_EQ(t.metadata.at("bvh_unit"), "m");
    ASSERT_EQ(t.sensors.size(), 2u);
    for (const auto& s : t.sensors) {
      EXPECT_TRUE(s.site == "left_forearm" || s.site == "right_forearm") << s.site;
      EXPECT_TRUE(t.skeleton->find(s.site) >= 0);
      EXPECT_NEAR(s.rate_hz, 100.0, 0.01);
      EXPECT_TRUE(s.regular);
      for (const auto& a : s.acc_g)
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(std::abs(a[k]), 3.0 + 1e-9);
          EXPECT_NEAR(a[k] / step, std::round(a[k] / step), 0.01);  // on the 9-bit grid (5 decimals written)
        }
    }
    for (const auto& l : t.labels) actions.insert(l.name);
    if (t.name.find("default") == std::string::npos) {
      ASSERT_EQ(t.labels.size(), 5u) << t.name;
      std::set<int> lengths;
      for (const auto& l : t.labels) lengths.insert(l.end - l.begin);
      EXPECT_GT(lengths.size(), 2u) << "repetitions vary in tempo";
    }
  }
  EXPECT_EQ(actions.size(), 12u);  // 9 actions and 3 default poses
}

TEST_F(DemoFiles, DefaultPosesAreHeldStillAndActionsMove) {
  for (const Take& t : import_manifest(*manifest_)) {
    const int hand = t.skeleton->find("right_hand");
    double lo = 1e9, hi = -1e9, travel = 0;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    for (int f = 0; f < t.frames(); ++f) {
      const Eigen::Vector3d p = forward_kinematics(*t.skeleton, *t.motion, f).positions[ix(hand)];
      lo = std::min(lo, p.y());
      hi = std::max(hi, p.y());
      if (f > 0) travel += (p - prev).norm();
      prev = p;
    }
    // Mean speed of the right hand, m/s: still in the default poses, moving in its actions.
    if (t.name.find("default") != std::string::npos) {
      EXPECT_LT(travel / t.duration_s(), 0.05) << t.name;
    } else if (t.name.find("left") == std::string::npos) {
      EXPECT_GT(travel / t.duration_s(), 0.3) << t.name;
    }
  }
}

TEST_F(DemoFiles, SynchronisationFindsTheInjectedClockOffsets) {
  Project p = project_from_manifest(*manifest_);
  const auto reports = synchronise_project(p, {}, false, 2);
  const auto rows = read_manifest(*manifest_);
  int confident = 0;
  for (const auto& r : reports) {
    ASSERT_TRUE(r.error.empty()) << r.error;
    if (r.low_confidence) continue;
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const ManifestRow& m) { return m.take == r.take; });
    const double truth = std::stod(row->metadata.at("true_offset_s"));
    EXPECT_NEAR(r.result.offset_s, truth, 1.0 / 60) << r.take << " " << r.sensor;  // one motion frame
    ++confident;
  }
  EXPECT_GE(confident, 10);
}

}  // namespace
}  // namespace mg
