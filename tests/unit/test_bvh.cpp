#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/mocap/bvh.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

struct CmuBvh {
  const char* file;
  int frames;
};

// Counts frames and joints straight from the text, independently of the reader.
void count_in_text(const std::string& text, int& frames, int& joints) {
  std::istringstream in(text);
  std::string line;
  joints = 0;
  frames = -1;
  bool motion = false;
  while (std::getline(in, line)) {
    if (line.find("ROOT") != std::string::npos || line.find("JOINT") != std::string::npos) ++joints;
    if (line.rfind("Frame Time", 0) == 0) {
      motion = true;
      frames = 0;
      continue;
    }
    if (motion && line.find_first_not_of(" \t\r") != std::string::npos) ++frames;
  }
}

class CmuBvhTest : public ::testing::TestWithParam<CmuBvh> {};

TEST_P(CmuBvhTest, ReadsFramesJointsAndRate) {
  MG_REQUIRE_SHARED_DATA();
  const auto path = test::data_file(std::string("cmu-bvh/") + GetParam().file);
  const BvhData d = read_bvh(path);
  int frames = 0, joints = 0;
  count_in_text(read_file(path), frames, joints);
  EXPECT_EQ(d.motion.frames, GetParam().frames);
  EXPECT_EQ(d.motion.frames, frames);
  EXPECT_EQ(d.skeleton.joint_count(), 31);
  EXPECT_EQ(d.skeleton.joint_count(), joints);
  EXPECT_NEAR(d.motion.rate_hz, 120.0, 0.01);
  // CMU's BVH files are in the ASF's unit (inch / 0.45); the guess must find it.
  EXPECT_EQ(d.unit_name, "cmu");
  // A standing adult: head well above the feet.
  const auto rest = rest_positions(d.skeleton);
  double lo = 1e9, hi = -1e9;
  for (const auto& p : rest) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  EXPECT_GT(hi - lo, 1.3);  // subject 131 is 1.37 m from toes to head joint in the BVH rest pose
  EXPECT_LT(hi - lo, 2.1);
}

TEST_P(CmuBvhTest, BoneLengthsStayConstantThroughTheTake) {
  MG_REQUIRE_SHARED_DATA();
  const BvhData d = read_bvh(test::data_file(std::string("cmu-bvh/") + GetParam().file));
  for (int f = 0; f < d.motion.frames; f += 37) {
    const WorldPose p = forward_kinematics(d.skeleton, d.motion, f);
    for (int j = 1; j < d.skeleton.size(); ++j) {
      const Joint& jt = d.skeleton.joints[ix(j)];
      if (jt.parent < 0) continue;
      const double len = (p.positions[ix(j)] - p.positions[ix(jt.parent)]).norm();
      EXPECT_NEAR(len, jt.offset.norm(), 1e-9);
    }
  }
}

TEST_P(CmuBvhTest, RoundTripIsExactToFloatPrecision) {
  MG_REQUIRE_SHARED_DATA();
  const BvhData a = read_bvh(test::data_file(std::string("cmu-bvh/") + GetParam().file));
  const auto dir = test::scratch_dir("bvh_roundtrip");
  write_bvh(dir / "out.bvh", a.skeleton, a.motion, a.metres_per_unit);
  BvhOptions same_unit;
  same_unit.metres_per_unit = a.metres_per_unit;
  const BvhData b = read_bvh(dir / "out.bvh", same_unit);
  ASSERT_EQ(b.motion.frames, a.motion.frames);
  ASSERT_EQ(b.skeleton.size(), a.skeleton.size());
  EXPECT_NEAR(b.motion.rate_hz, a.motion.rate_hz, 1e-6);
  for (int j = 0; j < a.skeleton.size(); ++j) {
    EXPECT_EQ(b.skeleton.joints[ix(j)].name, a.skeleton.joints[ix(j)].name);
    EXPECT_EQ(b.skeleton.joints[ix(j)].parent, a.skeleton.joints[ix(j)].parent);
    EXPECT_LT((b.skeleton.joints[ix(j)].offset - a.skeleton.joints[ix(j)].offset).norm(), 1e-9);
    EXPECT_EQ(b.skeleton.joints[ix(j)].channels, a.skeleton.joints[ix(j)].channels);
  }
  const auto pa = world_positions(a.skeleton, a.motion), pb = world_positions(b.skeleton, b.motion);
  double worst = 0;
  for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).norm());
  EXPECT_LT(worst, 1e-6) << "largest joint position difference, metres";  // 1 micrometre
  double worst_rot = 0;
  for (std::size_t i = 0; i < a.motion.rotations.size(); ++i)
    worst_rot = std::max(worst_rot, angular_distance(a.motion.rotations[i], b.motion.rotations[i]));
  EXPECT_LT(worst_rot, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Cmu, CmuBvhTest,
                         ::testing::Values(CmuBvh{"131_01.bvh", 994}, CmuBvh{"131_02.bvh", 1247},
                                           CmuBvh{"131_03.bvh", 1102}),
                         [](const auto& p) { return std::string(p.param.file).substr(0, 6); });

TEST(Bvh, AnyChannelOrderAndPartialChannels) {
  const std::string text =
      "HIERARCHY\nROOT hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Zposition Xposition Yposition Xrotation Zrotation "
      "Yrotation\n"
      " JOINT knee\n {\n  OFFSET 0 -50 0\n  CHANNELS 1 Zrotation\n  End Site\n  {\n   OFFSET 0 -40 0\n  }\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.01\n"
      "3 1 2 0 0 0 90\n"
      "0 0 100 90 0 0 0\n";
  BvhOptions cm;
  cm.metres_per_unit = 0.01;
  const BvhData d = parse_bvh(text, "mem.bvh", cm);
  ASSERT_EQ(d.motion.frames, 2);
  EXPECT_EQ(d.skeleton.size(), 3);
  EXPECT_EQ(d.skeleton.joint_count(), 2);
  EXPECT_NEAR(d.motion.rate_hz, 100.0, 1e-9);
  // Frame 0: root at (x=1, y=2, z=3) cm, knee bent 90 degrees about Z.
  const WorldPose p0 = forward_kinematics(d.skeleton, d.motion, 0);
  EXPECT_LT((p0.positions[0] - Eigen::Vector3d(0.01, 0.02, 0.03)).norm(), 1e-12);
  EXPECT_LT((p0.positions[1] - Eigen::Vector3d(0.01, -0.48, 0.03)).norm(), 1e-12);
  EXPECT_LT((p0.positions[2] - Eigen::Vector3d(0.41, -0.48, 0.03)).norm(), 1e-12);  // Rz(90) * (0,-0.4,0)
  // Frame 1: root 1 m up and turned 90 degrees about X, so the thigh (0,-0.5,0) points along -Z.
  const WorldPose p1 = forward_kinematics(d.skeleton, d.motion, 1);
  EXPECT_LT((p1.positions[1] - Eigen::Vector3d(0, 1.0, -0.5)).norm(), 1e-12);
}

TEST(Bvh, ErrorsNameTheLine) {
  const std::string head =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\n";
  auto error_of = [](const std::string& t) { return test::parse_error_of([&] { parse_bvh(t, "t.bvh"); }); };
  EXPECT_EQ(error_of(head + "Frames: 2\nFrame Time: 0.01\n1 2 3\n4 5\n"),
            "t.bvh:line 11: the file ends in frame 2 of 2 (expected 3 values per frame)");
  EXPECT_EQ(error_of(head + "Frames: 2\nFrame Time: 0.01\n1 2 3\n"),
            "t.bvh:line 8: the header claims 2 frames of 3 channels, more than the file holds");
  EXPECT_EQ(error_of(head + "Frames: 1\nFrame Time: 0.01\n1 x 3\n"),
            "t.bvh:line 10: expected a channel value (a finite number), found 'x'");
  EXPECT_EQ(error_of(head + "Frames: 2147483648\nFrame Time: 0.01\n1 2 3\n"),
            "t.bvh:line 8: the header claims 2147483648 frames of 3 channels, more than the file holds");
  EXPECT_EQ(error_of(head + "Frames: -4\nFrame Time: 0.01\n"),
            "t.bvh:line 8: the frame count must be a whole number >= 0");
  EXPECT_EQ(error_of(head + "Frames: 1\nFrame Time: 0\n1 2 3\n"),
            "t.bvh:line 9: frame time 0 s is not plausible (expected 0.0001 to 1 s)");
  EXPECT_EQ(error_of("HIERARCHY\nROOT a\n{\n OFFSET 0 0\n"),
            "t.bvh:line 4: unexpected end of file, expected an OFFSET value");
  EXPECT_EQ(error_of("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 1 Wrotation\n"),
            "t.bvh:line 5: unknown channel 'Wrotation' (expected Xposition ... Zrotation)");
  EXPECT_EQ(error_of("\x89PNG\r\n"), "t.bvh:line 1: expected 'HIERARCHY', found '\x3f\x50NG'");
}

TEST(Bvh, MissingFileIsAClearError) {
  try {
    read_bvh("/nonexistent/take.bvh");
    FAIL() << "no error";
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/take.bvh: file not found");
  }
}

}  // namespace
}  // namespace mg
