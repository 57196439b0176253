#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <random>

#include "core/live/live_calibration.h"
#include "core/math/rotation.h"
#include "core/mocap/bvh.h"
#include "core/sensors/calibration.h"
#include "core/sensors/virtual_accel.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

// A sensor strapped on the right forearm of a real CMU take, turned by a known rotation, with
// Wii-Remote-like noise (0.02 g): the calibration from motion must find the rotation again.
TEST(Calibration, FromMotionRecoversAKnownMountingOnARealTake) {
  MG_REQUIRE_SHARED_DATA();
  const BvhData d = read_bvh(test::data_file("cmu-bvh/131_02.bvh"));
  VirtualSensorSpec spec;
  spec.site = "RightElbow";
  const SensorStream segment = virtual_accelerometer(d.skeleton, d.motion, spec);  // in the segment frame
  const Eigen::Quaterniond mount(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::Vector3d> measured;
  for (const auto& v : segment.acc_g)
    measured.push_back(mount.conjugate() * v +
                       Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));  // what the sensor reads
  const Calibration c = calibrate_motion(measured, segment.acc_g);
  EXPECT_LT(angular_distance(c.orientation, mount) * kRadToDeg, 1.0);
  EXPECT_NEAR(c.residual_g, 0.02 * std::sqrt(3.0), 0.01);
}

TEST(Calibration, StillPoseFixesTheTiltButNotTheHeading) {
  const Eigen::Quaterniond mount(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitX()));
  const std::vector<Eigen::Vector3d> expected(50, Eigen::Vector3d(0, 1, 0));
  std::vector<Eigen::Vector3d> measured;
  for (const auto& v : expected) measured.push_back(mount.conjugate() * v);
  const Calibration c = calibrate_still(measured, expected);
  EXPECT_LT((c.orientation * measured[0] - expected[0]).norm(), 1e-12);
  EXPECT_NEAR(angular_distance(c.orientation, mount), 0.0, 1e-9);  // a pure tilt is recovered fully
  EXPECT_LT(c.residual_g, 1e-12);
  // A mounting that also turns the sensor about the segment's vertical: gravity fixes the tilt,
  // and what is left between the estimate and the true mounting is a turn about the measured
  // gravity direction, which a still sensor cannot see; the estimate is the smallest rotation.
  const Eigen::Quaterniond heading(Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond both = mount * heading;
  std::vector<Eigen::Vector3d> turned;
  for (const auto& v : expected) turned.push_back(both.conjugate() * v);
  const Calibration t = calibrate_still(turned, expected);
  EXPECT_LT((t.orientation * turned[0] - expected[0]).norm(), 1e-12);  // the tilt is fixed
  const Eigen::AngleAxisd left(t.orientation.conjugate() * both);
  EXPECT_GT(std::abs(left.angle()), 0.3);                             // the heading is not recovered ...
  EXPECT_LT(left.axis().cross(turned[0].normalized()).norm(), 1e-9);  // ... and is a turn about gravity
  const double tilt = std::acos(std::clamp(turned[0].normalized().dot(expected[0]), -1.0, 1.0));
  EXPECT_NEAR(Eigen::AngleAxisd(t.orientation).angle(), tilt, 1e-9);  // the smallest rotation
}

}  // namespace
}  // namespace mg

namespace mg {
namespace {
// The Live dock's mounting calibration: a controller turned on its site and held still reads the
// site's default-pose gravity turned; the rotation found turns it back, and readings that moved,
// or that are not gravity alone, fail with the reason.
TEST(MountingCalibration, RecoversHowAStillControllerIsTurnedAndRefusesMotion) {
  const Eigen::Vector3d expected(0.1, -0.97, 0.2);  // a forearm site's reading at rest
  const Eigen::Quaterniond mount(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, 0.2, 0.93).normalized()));
  std::vector<ImuSample> still;
  for (int i = 0; i < 200; ++i) {
    ImuSample s;
    s.time_s = i * 0.01;
    const double noise = 0.004 * std::sin(i * 1.7);  // a sensor's few milli-g of noise
    s.acc_g = mount.inverse() * expected + Eigen::Vector3d(noise, -noise, 0.5 * noise);
    still.push_back(s);
  }
  const MountingCalibration m = calibrate_mounting(still, expected);
  ASSERT_TRUE(m.ok) << m.why;
  EXPECT_LT(m.calibration.residual_g, 0.01);
  EXPECT_LT(m.rms_g, 0.01);
  EXPECT_NEAR(m.mean_g, expected.norm(), 0.01);
  // The still reading turned by it is the expected gravity (the turn about gravity is free).
  EXPECT_LT((m.calibration.orientation * still.front().acc_g - expected).norm(), 0.02);

  std::vector<ImuSample> moving = still;
  for (std::size_t i = 0; i < moving.size(); ++i) moving[i].acc_g.x() += 0.3 * std::sin(static_cast<double>(i) * 0.2);
  const MountingCalibration moved = calibrate_mounting(moving, expected);
  EXPECT_FALSE(moved.ok);
  EXPECT_NE(moved.why.find("moved"), std::string::npos) << moved.why;

  std::vector<ImuSample> weak = still;
  for (auto& s : weak) s.acc_g *= 0.5;
  EXPECT_FALSE(calibrate_mounting(weak, expected).ok);
  EXPECT_NE(calibrate_mounting(weak, expected).why.find("not about 1 g"), std::string::npos);
  EXPECT_FALSE(calibrate_mounting(std::vector<ImuSample>(still.begin(), still.begin() + 5), expected).ok);
  EXPECT_FALSE(calibrate_mounting(still, Eigen::Vector3d::Zero()).ok) << "no gravity to turn onto";
}
}  // namespace
}  // namespace mg
