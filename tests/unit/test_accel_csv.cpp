#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/sensors/accel_csv.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

TEST(AccelCsv, UtdMhadWristSensor) {
  MG_REQUIRE_SHARED_DATA();
  AccelCsvOptions o;
  o.site = "right_wrist";
  const auto s = read_accel_csv(test::data_file("utd-mhad/a01_s1_t1.accel.csv"), o);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].samples(), 160);
  EXPECT_NEAR(s[0].rate_hz, 50.0, 1e-6);
  EXPECT_TRUE(s[0].regular);
  EXPECT_TRUE(s[0].has_gyro());
  EXPECT_EQ(s[0].site, "right_wrist");
  // First row of the file: -0.95947,-0.17773,-0.19287 g and 5.22137,1.52672,0.15267 deg/s.
  EXPECT_NEAR(s[0].acc_g[0].x(), -0.95947, 1e-12);
  EXPECT_NEAR(s[0].acc_g[0].z(), -0.19287, 1e-12);
  EXPECT_NEAR(s[0].gyro_dps[0].x(), 5.22137, 1e-12);
  EXPECT_NEAR(s[0].duration_s(), 3.2, 1e-9);
}

TEST(AccelCsv, MetresPerSecondSquaredByName) {
  const auto s = parse_accel_csv("time_s,acc_x_ms2,acc_y_ms2,acc_z_ms2\n0,0,9.80665,0\n0.01,0,19.6133,0\n", "a.csv");
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].acc_g[0].y(), 1.0, 1e-12);
  EXPECT_NEAR(s[0].acc_g[1].y(), 2.0, 1e-12);
  EXPECT_FALSE(s[0].has_gyro());
}

TEST(AccelCsv, UnitDetectedFromMagnitudeWhenUnnamed) {
  const auto ms2 = parse_accel_csv("t,ax,ay,az\n0,0.1,9.7,0.2\n0.02,0.0,9.9,0.1\n0.04,0.2,9.8,0.0\n", "b.csv");
  EXPECT_NEAR(ms2[0].acc_g[1].y(), 9.9 / 9.80665, 1e-12);
  const auto g = parse_accel_csv("t,ax,ay,az\n0,0.1,0.98,0.2\n0.02,0.0,1.01,0.1\n", "c.csv");
  EXPECT_NEAR(g[0].acc_g[1].y(), 1.01, 1e-12);
}

TEST(AccelCsv, SeveralSensorsByPrefixAndIrregularMillisecondTimes) {
  const auto s = parse_accel_csv(
      "timestamp_ms,left_wrist_acc_x_g,left_wrist_acc_y_g,left_wrist_acc_z_g,right_wrist_acc_x_g,right_wrist_acc_y_g,"
      "right_wrist_acc_z_g,right_wrist_gyro_x_dps,right_wrist_gyro_y_dps,right_wrist_gyro_z_dps\n"
      "0,1,0,0,0,1,0,10,0,0\n9,1,0,0,0,1,0,10,0,0\n21,1,0,0,0,1,0,10,0,0\n30,1,0,0,0,1,0,10,0,0\n",
      "d.csv");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].name, "left_wrist");
  EXPECT_EQ(s[1].name, "right_wrist");
  EXPECT_EQ(s[0].site, "left_wrist");
  EXPECT_FALSE(s[0].has_gyro());
  EXPECT_TRUE(s[1].has_gyro());
  EXPECT_FALSE(s[0].regular);
  EXPECT_NEAR(s[0].times_s[2], 0.021, 1e-12);
  EXPECT_NEAR(s[0].rate_hz, 100.0, 1e-9);  // 3 periods over 30 ms
}

TEST(AccelCsv, NoTimeColumnNeedsARate) {
  AccelCsvOptions o;
  o.rate_hz = 100;
  const auto s = parse_accel_csv("x,y,z\n0,1,0\n0,1,0\n", "e.csv", o);
  EXPECT_NEAR(s[0].times_s[1], 0.01, 1e-12);
  try {
    parse_accel_csv("x,y,z\n0,1,0\n", "e.csv");
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_STREQ(
        e.what(),
        "e.csv:line 1: no time column (expected 'time_s', 'time' or 'timestamp'); give the sample rate instead");
  }
}

TEST(AccelCsv, ErrorsNameTheLine) {
  auto err = [](const std::string& t) { return test::parse_error_of([&] { parse_accel_csv(t, "f.csv"); }); };
  EXPECT_EQ(err("time,acc_x,acc_y,acc_z\n0,1,2,3\n0.01,1,2\n"),
            "f.csv:line 3: row has 3 cells, the header names 4 columns");
  EXPECT_EQ(err("time,acc_x,acc_y,acc_z\n0,1,2,3\n0,1,2,3\n"),
            "f.csv:line 3: sample time 0 s does not increase (previous 0 s)");
  EXPECT_EQ(err("time,acc_x,acc_y,acc_z\n0,1,?,3\n"), "f.csv:line 2: column 'acc_y': expected a number, found '?'");
  EXPECT_EQ(err("time,acc_x,acc_y\n0,1,2\n"), "f.csv:line 1: sensor '' has no acceleration column for axis z");
  EXPECT_EQ(err("time,speed\n0,1\n"),
            "f.csv:line 1: no acceleration columns found (expected names such as acc_x, acc_y, acc_z)");
  EXPECT_EQ(err("time,acc_x,acc_y,acc_z\n"), "f.csv:line 1: no samples after the header");
}

}  // namespace
}  // namespace mg
