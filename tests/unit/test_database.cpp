#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/database/database.h"
#include "core/database/take_sync.h"
#include "core/sensors/accel_csv.h"
#include "core/sensors/resample.h"
#include "tests/unit/database_support.h"
#include "tests/unit/support.h"
#include "tests/unit/utd_support.h"

namespace mg {
namespace {

using test::subject1;

TEST(Database, UtdTakesAtOneRateWithMeasuredSensors) {
  MG_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("db_utd");
  Project p = project_from_manifest(test::small_utd_manifest(dir, 8));
  synchronise_project(p, {}, false, 2);
  std::vector<Take> takes;
  for (const auto& e : p.takes) takes.push_back(load_take(e));
  const Database db = build_database(takes, p.takes, p.database);
  EXPECT_DOUBLE_EQ(db.rate_hz, 60.0);
  ASSERT_EQ(db.takes.size(), 8u);
  int expected_frames = 0;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    EXPECT_EQ(db.takes[i].first, expected_frames);
    EXPECT_EQ(db.takes[i].frames, static_cast<int>(std::floor(takes[i].duration_s() * 60 + 1e-3)));
    expected_frames += db.takes[i].frames;
  }
  EXPECT_EQ(db.frames, expected_frames);
  EXPECT_EQ(db.point_count(), 20);  // the Kinect joints, shared by all takes
  EXPECT_EQ(db.points[10], "right_wrist");
  ASSERT_EQ(db.sensor_sites, std::vector<std::string>{"right_wrist"});
  EXPECT_EQ(db.clouds.size(), static_cast<std::size_t>(db.frames) * 20);
  EXPECT_EQ(db.take_of(0), 0);
  EXPECT_EQ(db.take_of(db.takes[3].first), 3);
  EXPECT_EQ(db.take_of(db.frames - 1), 7);

  // Point cloud: our own linear interpolation of the markers at t = f / 60.
  const MarkerSet& ms = *takes[2].markers;
  const int wrist = ms.find("right_wrist");
  for (int f = 0; f < db.takes[2].frames; f += 13) {
    const double src = f / 60.0 * ms.rate_hz;
    const int a = static_cast<int>(std::floor(src));
    const int b = std::min(a + 1, ms.frames - 1);
    const Eigen::Vector3d expect = ms.at(a, wrist) + (src - a) * (ms.at(b, wrist) - ms.at(a, wrist));
    EXPECT_LT((db.point(db.takes[2].first + f, 10).cast<double>() - expect).norm(), 1e-5) << f;
  }
  // Sensor frames: measured, and the mean acceleration of the take is kept by filtering and
  // resampling (a low-pass keeps the mean).
  for (std::size_t i = 0; i < takes.size(); ++i) {
    Eigen::Vector3d raw = Eigen::Vector3d::Zero(), ours = Eigen::Vector3d::Zero();
    for (const auto& a : takes[i].sensors[0].acc_g) raw += a;
    raw /= takes[i].sensors[0].samples();
    for (int f = 0; f < db.takes[i].frames; ++f) {
      ours += db.sensor(db.takes[i].first + f, 0).cast<double>();
      EXPECT_EQ(db.sensor_source[ix(db.takes[i].first + f)], SensorSource::measured);
    }
    ours /= db.takes[i].frames;
    EXPECT_LT((raw - ours).norm(), 0.05) << p.takes[i].name;
  }
  // Labels in global frames: each take's action covers the take.
  ASSERT_EQ(db.labels.size(), 8u);
  EXPECT_EQ(db.labels[3].begin, db.takes[3].first);
  EXPECT_EQ(db.labels[3].end, db.takes[3].first + db.takes[3].frames);
}

TEST(Database, MissingSensorsAreFilledWithTheVirtualSignalAndFlagged) {
  MG_REQUIRE_SHARED_DATA();
  const auto dir = test::scratch_dir("db_fill");
  Project p = project_from_manifest(test::small_utd_manifest(dir, 3));
  p.takes[1].sensor.clear();
  p.takes[1].sensors.clear();
  std::vector<Take> takes;
  for (const auto& e : p.takes) takes.push_back(load_take(e));
  const Database db = build_database(takes, p.takes, p.database);
  const DatabaseTake& t1 = db.takes[1];
  for (int f = 0; f < t1.frames; ++f) EXPECT_EQ(db.sensor_source[ix(t1.first + f)], SensorSource::virtual_signal);
  // The independent reference is the accelerometer that was worn: the same database built with
  // take 1's real sensor. The filled-in signal's magnitude follows it over the take (the
  // orientation of the virtual sensor is the site's, not the worn unit's, so the magnitude is
  // what both share) and has about its level (1 g of gravity plus the motion).
  Project measured = project_from_manifest(test::small_utd_manifest(dir, 3));
  std::vector<Take> measured_takes;
  for (const auto& e : measured.takes) measured_takes.push_back(load_take(e));
  const Database real = build_database(measured_takes, measured.takes, measured.database);
  ASSERT_EQ(real.takes[1].frames, t1.frames);
  std::vector<double> a, b;
  for (int f = 0; f < t1.frames; ++f) {
    EXPECT_EQ(real.sensor_source[ix(real.takes[1].first + f)], SensorSource::measured);
    a.push_back(db.sensor(t1.first + f, 0).norm());
    b.push_back(real.sensor(real.takes[1].first + f, 0).norm());
  }
  auto mean = [](const std::vector<double>& x) {
    return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  };
  const double ma = mean(a), mb = mean(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  const double correlation = sab / std::sqrt(saa * sbb);
  RecordProperty("magnitude_correlation", std::to_string(correlation));
  std::printf("filled vs worn: mean |a| %.3f / %.3f g, correlation %.3f\n", ma, mb, correlation);
  // Measured on this take: correlation 0.73, mean 1.38 g filled against 1.19 g worn (the virtual
  // signal differentiates UTD-MHAD's 20 Hz skeleton twice and reads some of its noise as motion).
  EXPECT_GT(correlation, 0.5);
  EXPECT_NEAR(ma / mb, 1.0, 0.25);
  DatabaseParams no_fill = p.database;
  no_fill.fill_missing_sensors = false;
  const Database db2 = build_database(takes, p.takes, no_fill);
  EXPECT_EQ(db2.sensor_source[ix(db2.takes[1].first)], SensorSource::missing);
  EXPECT_EQ(db2.sensor_source[0], SensorSource::measured);
}

TEST(Database, SkeletalTakesGiveJointCloudsFromTheResampledMotion) {
  MG_REQUIRE_SHARED_DATA();
  Project p;
  for (const char* f : {"cmu-bvh/131_01.bvh", "cmu-bvh/131_03.bvh"}) {
    TakeEntry e;
    e.name = std::filesystem::path(f).stem().string();
    e.motion = test::data_file(f);
    p.takes.push_back(e);
  }
  const Database db = build_database(p);
  EXPECT_EQ(db.point_count(), 31);
  // "Frame Time: .0083333" is 120.0005 Hz: 994 frames last 8.28330 s, 496 whole frames at 60 Hz.
  EXPECT_EQ(db.takes[0].frames, 496);
  EXPECT_TRUE(db.sensor_sites.empty());
  // Frame f at 60 Hz lies at source frame f * 120.0005 / 60, just past 2f: the expected joint
  // positions interpolate the original take's forward kinematics between its two frames.
  const Take orig = load_take(p.takes[1]);
  for (int f = 0; f < db.takes[1].frames; f += 50) {
    const double src = f * orig.motion->rate_hz / 60.0;
    const int a = static_cast<int>(std::floor(src));
    const double w = src - a;
    const WorldPose pa = forward_kinematics(*orig.skeleton, *orig.motion, a);
    const WorldPose pb = forward_kinematics(*orig.skeleton, *orig.motion, std::min(a + 1, orig.motion->frames - 1));
    for (int j = 0; j < 31; ++j) {
      const auto ji = static_cast<std::size_t>(orig.skeleton->find(db.points[ix(j)]));
      const Eigen::Vector3d expect = (1 - w) * pa.positions[ji] + w * pb.positions[ji];
      EXPECT_LT((db.point(db.takes[1].first + f, j).cast<double>() - expect).norm(), 2e-5) << f << " " << j;
    }
  }
}

// The bones drawn between a pose's points: with every joint a point they are the skeleton's own
// links; a joint that is no point is skipped (its child joins the next ancestor that is one).
TEST(Database, PointBonesFollowTheSkeletonAndSkipJointsThatAreNoPoints) {
  Database db;
  db.takes.resize(2);
  Skeleton& s = db.takes[0].skeleton.emplace();
  // hips -> spine -> neck -> head, hips -> knee -> foot
  for (const auto& [name, parent] : std::vector<std::pair<std::string, int>>{
           {"hips", -1}, {"spine", 0}, {"neck", 1}, {"head", 2}, {"knee", 0}, {"foot", 4}}) {
    Joint j;
    j.name = name;
    j.parent = parent;
    s.joints.push_back(j);
  }
  db.points = {"head", "hips", "foot", "neck", "knee"};  // no spine
  using Bones = std::vector<std::pair<int, int>>;
  Bones bones = db.point_bones(0);
  std::sort(bones.begin(), bones.end());
  // hips(1)-neck(3) across the missing spine, neck(3)-head(0), hips(1)-knee(4), knee(4)-foot(2)
  EXPECT_EQ(bones, (Bones{{1, 3}, {1, 4}, {3, 0}, {4, 2}}));
  EXPECT_TRUE(db.point_bones(1).empty()) << "a take without a skeleton has no bones";
  EXPECT_TRUE(db.point_bones(2).empty());
  EXPECT_TRUE(db.point_bones(-1).empty());
}

TEST(Database, PointBonesOfARealTakeAreItsSkeletonsLinks) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = test::database_of({{"131_01", "cmu-bvh/131_01.bvh"}});
  const Skeleton& s = *db.takes[0].skeleton;
  const auto bones = db.point_bones(0);
  int links = 0;  // joints that are points and whose parent is one too
  for (const auto& j : s.joints)
    links += j.parent >= 0 && std::count(db.points.begin(), db.points.end(), j.name) &&
             std::count(db.points.begin(), db.points.end(), s.joints[ix(j.parent)].name);
  EXPECT_EQ(static_cast<int>(bones.size()), links);
  EXPECT_EQ(static_cast<int>(bones.size()), db.point_count() - 1) << "one root, every other point has a bone";
  for (const auto& [a, b] : bones) {
    const int child = s.find(db.points[ix(b)]);
    EXPECT_EQ(s.joints[ix(child)].parent, s.find(db.points[ix(a)]));
  }
}

TEST(Database, TakesWithoutSharedPointsAreRefused) {
  MG_REQUIRE_SHARED_DATA();
  Project p;
  TakeEntry a, b;
  a.name = "bvh";
  a.motion = test::data_file("cmu-bvh/131_01.bvh");
  b.name = "c3d";
  b.motion = test::data_file("hdm05/HDM_dg_06-03_03_120.c3d");
  p.takes = {a, b};
  EXPECT_THROW(build_database(p), InvalidArgument);
}

// The database carries the measured angular rate, in rad/s, synchronised like the accelerations.
TEST(Database, GyroscopeRatesInRadiansPerSecond) {
  MG_REQUIRE_SHARED_DATA();
  const Protocol& p = subject1();
  const auto& take = p.db.takes.front();
  const auto csv = read_accel_csv(test::data_file("utd-mhad/" + take.name + ".accel.csv")).front();
  ASSERT_TRUE(csv.has_gyro());
  double db_mean = 0, csv_mean = 0;
  for (int f = take.first; f < take.first + take.frames; ++f) db_mean += p.db.gyro(f, 0).norm() / take.frames;
  for (const auto& g : csv.gyro_dps)
    csv_mean += g.norm() * std::numbers::pi / 180.0 / static_cast<double>(csv.gyro_dps.size());
  EXPECT_GT(csv_mean, 0.5);  // a moving take, rad/s
  EXPECT_NEAR(db_mean, csv_mean, 0.1 * csv_mean);
}

}  // namespace
}  // namespace mg
