#include <gtest/gtest.h>

#include <random>

#include "core/math/rotation.h"

namespace mg {
namespace {

// Independent reference: elementary rotation matrices written out by hand.
Eigen::Matrix3d elementary(Axis a, double t) {
  const double c = std::cos(t), s = std::sin(t);
  Eigen::Matrix3d m;
  switch (a) {
    case Axis::X:
      m << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case Axis::Y:
      m << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    case Axis::Z:
      m << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return m;
}

std::vector<EulerOrder> all_orders() {
  std::vector<EulerOrder> out;
  for (const char* s : {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"}) out.push_back(*parse_axis_order(s));
  return out;
}

TEST(Rotation, EulerToQuatMatchesMatrixProduct) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (const auto& o : all_orders()) {
    for (int n = 0; n < 50; ++n) {
      const Eigen::Vector3d a(u(rng), u(rng), u(rng));
      const Eigen::Matrix3d ref = elementary(o[0], a[0]) * elementary(o[1], a[1]) * elementary(o[2], a[2]);
      EXPECT_LT((euler_to_quat(o, a).toRotationMatrix() - ref).norm(), 1e-12);
    }
  }
}

TEST(Rotation, QuatToEulerRecoversAnglesForEveryOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-M_PI, M_PI), half(-1.5, 1.5);
  for (const auto& o : all_orders()) {
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d a(u(rng), half(rng), u(rng));
      const Eigen::Quaterniond q = euler_to_quat(o, a);
      const Eigen::Vector3d back = quat_to_euler(o, q, a);
      EXPECT_LT((back - a).norm(), 1e-9) << "order " << int(o[0]) << int(o[1]) << int(o[2]);
      // Without a hint the result still represents the same rotation.
      EXPECT_LT(angular_distance(euler_to_quat(o, quat_to_euler(o, q)), q), 1e-9);
    }
  }
}

TEST(Rotation, GimbalLockStillGivesTheSameRotation) {
  for (const auto& o : all_orders()) {
    for (double b : {M_PI / 2, -M_PI / 2}) {
      const Eigen::Vector3d a(0.3, b, -0.7);
      const Eigen::Quaterniond q = euler_to_quat(o, a);
      EXPECT_LT(angular_distance(euler_to_quat(o, quat_to_euler(o, q, {0.3, 0, 0})), q), 1e-7);
    }
  }
}

TEST(Rotation, HintKeepsAnglesContinuousPast180) {
  const EulerOrder zyx = *parse_axis_order("ZYX");
  const Eigen::Vector3d a(190 * kDegToRad, 10 * kDegToRad, -200 * kDegToRad);
  const Eigen::Vector3d back = quat_to_euler(zyx, euler_to_quat(zyx, a), a);
  EXPECT_NEAR(back[0], a[0], 1e-9);
  EXPECT_NEAR(back[2], a[2], 1e-9);
}

TEST(Rotation, AxisOrderParsing) {
  EXPECT_TRUE(parse_axis_order("xyz"));
  EXPECT_FALSE(parse_axis_order("XXY"));
  EXPECT_FALSE(parse_axis_order("XY"));
  EXPECT_FALSE(parse_axis_order("XYW"));
  const EulerOrder acc = acclaim_order(*parse_axis_order("XYZ"));
  EXPECT_EQ(acc[0], Axis::Z);
  EXPECT_EQ(acc[2], Axis::X);
}

}  // namespace
}  // namespace mg
