// The HDM05 sample take exists twice: as Vicon markers (C3D) and as the skeleton Vicon
// BodyBuilder solved from them (ASF/AMC). After our unit and axis conversions (both in metres,
// Y up) they still differ by a turn about the vertical: HDM05's AMC world is the C3D lab frame
// with its axes permuted, (x, y, z)_AMC = (Y, Z, X)_C3D, a proper rotation of 90 degrees about
// the vertical. Once that is applied, the wrist markers ride on the forearm at a fixed place:
// the test checks both facts. The markers (on the radial and ulnar styloids) bracket the ASF's
// short "wrist" bone, from the tip of the radius (joint lwrist) to the hand (joint lhand), so the
// distance measured is from the markers' midpoint to that bone. docs/file-formats.md gives the
// measured figures.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/base/index.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/c3d.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

struct Agreement {
  double median = 0, max = 0;  ///< marker midpoint to joint, metres
  double local_sd = 0;         ///< spread of the marker midpoint in the forearm's frame
  int frames = 0;
};

// From our Y-up C3D frame (X, Z, -Y) to HDM05's AMC frame (Y, Z, X).
Eigen::Vector3d c3d_to_hdm05_amc(const Eigen::Vector3d& p) { return {-p.z(), p.y(), p.x()}; }

Agreement wrist_agreement(const MarkerSet& ms, const Skeleton& sk, const Motion& m, const char* a, const char* b,
                          const char* joint, const char* hand, const char* forearm, bool turn) {
  const int ma = ms.find(a), mb = ms.find(b), j = sk.find(joint), h = sk.find(hand), fa = sk.find(forearm);
  EXPECT_GE(h, 0);
  EXPECT_GE(ma, 0);
  EXPECT_GE(mb, 0);
  EXPECT_GE(j, 0);
  EXPECT_GE(fa, 0);
  std::vector<double> d;
  std::vector<Eigen::Vector3d> local;
  for (int f = 0; f < std::min(ms.frames, m.frames); ++f) {
    if (!ms.valid(f, ma) || !ms.valid(f, mb)) continue;
    Eigen::Vector3d mid = 0.5 * (ms.at(f, ma) + ms.at(f, mb));
    if (turn) mid = c3d_to_hdm05_amc(mid);
    const WorldPose pose = forward_kinematics(sk, m, f);
    const Eigen::Vector3d jp = pose.positions[ix(j)];
    const Eigen::Vector3d hp = pose.positions[ix(h)];
    const double t = std::clamp((mid - jp).dot(hp - jp) / (hp - jp).squaredNorm(), 0.0, 1.0);
    d.push_back((jp + t * (hp - jp) - mid).norm());
    local.push_back(pose.rotations[ix(fa)].conjugate() * (mid - jp));
  }
  Agreement r;
  r.frames = static_cast<int>(d.size());
  if (d.empty()) return r;
  std::sort(d.begin(), d.end());
  r.median = d[d.size() / 2];
  r.max = d.back();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : local) mean += v;
  mean /= static_cast<double>(local.size());
  for (const auto& v : local) r.local_sd += (v - mean).squaredNorm();
  r.local_sd = std::sqrt(r.local_sd / static_cast<double>(local.size()));
  return r;
}

class Hdm05 : public ::testing::Test {
 protected:
  void SetUp() override {
    MG_REQUIRE_SHARED_DATA();
    c3d = read_c3d(test::data_file("hdm05/HDM_dg_06-03_03_120.c3d"));
    amc = read_asf_amc(test::data_file("hdm05/HDM_dg.asf"), test::data_file("hdm05/HDM_dg_06-03_03_120.amc"));
  }
  C3dData c3d;
  AcclaimData amc;
};

TEST_F(Hdm05, SameFramesSameRate) {
  EXPECT_EQ(c3d.markers.frames, amc.motion.frames);
  EXPECT_DOUBLE_EQ(c3d.markers.rate_hz, amc.motion.rate_hz);
}

TEST_F(Hdm05, WristMarkersRideOnTheWristOnceTheWorldsAreTurned) {
  for (const auto& [a, b, joint, hand, forearm] : {std::tuple{"LWRA", "LWRB", "lwrist", "lhand", "lradius"},
                                                   std::tuple{"RWRA", "RWRB", "rwrist", "rhand", "rradius"}}) {
    const Agreement r = wrist_agreement(c3d.markers, amc.asf.skeleton, amc.motion, a, b, joint, hand, forearm, true);
    EXPECT_EQ(r.frames, 202);
    std::printf(
        "HDM05 %s: marker midpoint to the wrist bone median %.1f mm, max %.1f mm; spread in the forearm frame %.1f "
        "mm\n",
        joint, r.median * 1000, r.max * 1000, r.local_sd * 1000);
    // Skin markers sit a few centimetres from the solved joint centre, always at the same place.
    EXPECT_LT(r.median, 0.07) << joint;  // measured: 56 and 58 mm
    EXPECT_LT(r.max, 0.09) << joint;     // measured: 63 and 81 mm
    EXPECT_LT(r.local_sd, 0.025) << joint;
  }
}

TEST_F(Hdm05, WithoutTheTurnTheyDisagreeByMetres) {
  const Agreement r =
      wrist_agreement(c3d.markers, amc.asf.skeleton, amc.motion, "LWRA", "LWRB", "lwrist", "lhand", "lradius", false);
  EXPECT_GT(r.median, 0.5);
}

}  // namespace
}  // namespace mg
