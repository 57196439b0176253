#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/mocap/bvh.h"
#include "core/sensors/virtual_accel.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

BvhData fixture_held_still() {
  BvhData d = read_bvh(std::string(MG_FIXTURES_DIR) + "/t_pose.bvh");
  Motion still(60, d.skeleton.size(), 60.0);
  for (int f = 0; f < 60; ++f)
    for (int j = 0; j < d.skeleton.size(); ++j) {
      still.rotation(f, j) = d.motion.rotation(0, j);
      still.translation(f, j) = d.motion.translation(0, j);
    }
  d.motion = still;
  return d;
}

TEST(VirtualAccelerometer, StillSensorReadsOneGUp) {
  const BvhData d = fixture_held_still();
  VirtualSensorSpec spec;
  spec.site = "RightForeArm";
  const SensorStream s = virtual_accelerometer(d.skeleton, d.motion, spec);
  ASSERT_EQ(s.samples(), 60);
  EXPECT_DOUBLE_EQ(s.rate_hz, 60.0);
  for (const auto& a : s.acc_g) EXPECT_LT((a - Eigen::Vector3d(0, 1, 0)).norm(), 1e-9);
  // A sensor strapped on turned 90 degrees about X sees gravity's reaction along its -Z... :
  // R^T (0, 1, 0) with R = Rx(90) is (0, 0, -1).
  spec.orientation = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  const SensorStream t = virtual_accelerometer(d.skeleton, d.motion, spec);
  EXPECT_LT((t.acc_g[30] - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9);
  spec.site = "Tail";
  EXPECT_THROW(virtual_accelerometer(d.skeleton, d.motion, spec), InvalidArgument);
}

TEST(VirtualAccelerometer, CircularMotionMatchesTheAnalyticSpecificForce) {
  // A marker on a horizontal circle of radius 0.5 m, once per second: centripetal
  // acceleration w^2 r = 19.74 m/s^2 = 2.013 g towards the centre, plus 1 g up.
  MarkerSet ms;
  ms.rate_hz = 120;
  ms.frames = 600;
  ms.names = {"wrist"};
  const double w = 2 * M_PI, r = 0.5;
  for (int f = 0; f < ms.frames; ++f) {
    const double t = f / ms.rate_hz;
    ms.positions.emplace_back(r * std::cos(w * t), 1.2, r * std::sin(w * t));
  }
  ms.positions[300] = gap_value();  // a gap is bridged
  const SensorStream s = virtual_accelerometer(ms, "wrist");
  ASSERT_EQ(s.samples(), 600);
  for (int f = 60; f < 540; f += 7) {
    const double t = f / ms.rate_hz;
    const Eigen::Vector3d expect =
        Eigen::Vector3d(-w * w * r * std::cos(w * t), 9.80665, -w * w * r * std::sin(w * t)) / 9.80665;
    const double tol = std::abs(f - 300) < 4 ? 0.05 : 0.01;
    EXPECT_LT((s.acc_g[ix(f)] - expect).norm(), tol) << "frame " << f;
  }
}

TEST(VirtualAccelerometer, RealTakeStaysPhysical) {
  MG_REQUIRE_SHARED_DATA();
  const BvhData d = read_bvh(test::data_file("cmu-bvh/131_02.bvh"));  // start, hop, stop
  VirtualSensorSpec spec;
  spec.site = "RightWrist";
  const SensorStream s = virtual_accelerometer(d.skeleton, d.motion, spec);
  ASSERT_EQ(s.samples(), d.motion.frames);
  double hi = 0;
  for (const auto& a : s.acc_g) hi = std::max(hi, a.norm());
  EXPECT_GT(hi, 1.5);  // hops
  EXPECT_LT(hi, 8.0);
  // In world axes the mean specific force over a take that starts and ends nearly at rest is
  // gravity's reaction, 1 g up: the mean acceleration is the change of velocity over the take.
  const int j = d.skeleton.find("RightWrist");
  std::vector<Eigen::Vector3d> pos;
  for (int f = 0; f < d.motion.frames; ++f) pos.push_back(forward_kinematics(d.skeleton, d.motion, f).positions[ix(j)]);
  const auto world = specific_force_g(pos, d.motion.rate_hz, 0);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& a : world) mean += a;
  mean /= static_cast<double>(world.size());
  EXPECT_LT((mean - Eigen::Vector3d(0, 1, 0)).norm(), 0.02) << mean.transpose();
  // The sensor-frame stream is the world one turned into the forearm's frame: same magnitudes.
  for (std::size_t f = 0; f < world.size(); f += 50) EXPECT_NEAR(s.acc_g[f].norm(), world[f].norm(), 1e-9);
}

}  // namespace
}  // namespace mg
