#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/base/index.h"
#include "core/database/manifest.h"
#include "core/sensors/resample.h"
#include "core/sensors/sync.h"
#include "core/sensors/virtual_accel.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

// A smooth random acceleration magnitude signal (sum of a few sines with random phases).
SensorStream synthetic(double rate, double duration, double offset, double ratio, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ph(0, 2 * M_PI);
  std::uniform_real_distribution<double> fr(0.2, 4.0);
  double f[12], phase[12];
  for (double& x : f) x = fr(rng);
  for (double& p : phase) p = ph(rng);
  SensorStream s;
  s.rate_hz = rate;
  for (int i = 0; i < static_cast<int>(duration * rate); ++i) {
    const double t_sensor = i / rate;
    const double t_true = ratio * t_sensor + offset;  // what the reference clock says
    double m = 1.0;
    for (int k = 0; k < 12; ++k) m += 0.1 * std::sin(2 * M_PI * f[k] * t_true + phase[k]);
    s.times_s.push_back(t_sensor);
    s.acc_g.emplace_back(0, m, 0);
  }
  classify_sample_times(s);
  return s;
}

TEST(Sync, RecoversAKnownOffsetAndDriftOnSyntheticSignals) {
  const SensorStream reference = synthetic(60, 60, 0, 1, 3);
  const SensorStream measured = synthetic(100, 55, 0.53, 1.007, 3);
  const SyncResult r = estimate_sync(measured, reference);
  EXPECT_TRUE(r.drift_estimated);
  EXPECT_NEAR(r.offset_s, 0.53, 0.005);
  EXPECT_NEAR(r.rate_ratio, 1.007, 0.0005);
  EXPECT_GT(r.correlation, 0.99);
  EXPECT_GT(r.confidence, 0.3);
}

TEST(Sync, WithoutDriftEstimationTheRatioStaysOne) {
  const SensorStream reference = synthetic(60, 20, 0, 1, 5);
  const SensorStream measured = synthetic(50, 15, -1.25, 1.0, 5);
  SyncOptions o;
  o.estimate_drift = false;
  const SyncResult r = estimate_sync(measured, reference, o);
  EXPECT_FALSE(r.drift_estimated);
  EXPECT_DOUBLE_EQ(r.rate_ratio, 1.0);
  EXPECT_NEAR(r.offset_s, -1.25, 0.005);
}

struct Trial {
  SensorStream measured, reference;
  double frame_s = 0;
};

Trial utd_trial(const std::string& take) {
  const auto rows = read_manifest(test::data_file("utd-mhad/manifest.csv"));
  const auto it = std::find_if(rows.begin(), rows.end(), [&](const ManifestRow& r) { return r.take == take; });
  EXPECT_NE(it, rows.end()) << take;
  const Take t = import_manifest_row(*it);
  Trial out;
  out.measured = t.sensors.at(0);
  out.reference = virtual_accelerometer(*t.markers, it->sensor_site);
  out.frame_s = 1.0 / t.markers->rate_hz;
  return out;
}

SensorStream retimed(SensorStream s, double shift, double scale) {
  for (double& t : s.times_s) t = t * scale + shift;
  classify_sample_times(s);
  return s;
}

class UtdSync : public ::testing::TestWithParam<const char*> {};

// The dataset has no clock, so the true offset is unknown; what is known exactly is the change:
// shifting the sensor's times by D must move the estimate by -D. One trial lasts about 3 s, too
// short to see a clock drift, so the ratio stays 1 here (see the session test below).
TEST_P(UtdSync, RecoversKnownShiftsOfOneTrial) {
  MG_REQUIRE_SHARED_DATA();
  const Trial tr = utd_trial(GetParam());
  const SyncResult base = estimate_sync(tr.measured, tr.reference);
  std::printf("%s: offset %+.3f s, r %.2f, confidence %.2f\n", GetParam(), base.offset_s, base.correlation,
              base.confidence);
  EXPECT_FALSE(base.drift_estimated);
  EXPECT_GT(base.correlation, 0.5);
  for (double shift : {-0.8, 0.37}) {
    const SyncResult s = estimate_sync(retimed(tr.measured, shift, 1.0), tr.reference);
    EXPECT_NEAR(s.offset_s, base.offset_s - shift, tr.frame_s) << "shift " << shift;
  }
}

INSTANTIATE_TEST_SUITE_P(Shared, UtdSync,
                         ::testing::Values("a05_s1_t1", "a13_s2_t1", "a17_s3_t2", "a14_s4_t1", "a15_s5_t3",
                                           "a07_s6_t2"));

// A studio session lasts minutes: all wrist-sensor trials of one subject played back to back
// (each trial's skeleton spans its sensor recording, so the joined timelines match). Over ~4
// minutes a 1 % clock error moves the end by seconds, and both offset and ratio must come back.
TEST(UtdSessionSync, RecoversKnownShiftsAndRateErrors) {
  MG_REQUIRE_SHARED_DATA();
  const auto rows = read_manifest(test::data_file("utd-mhad/manifest.csv"));
  SensorStream measured, reference;
  double t0 = 0, frame_s = 0;
  int trials = 0;
  for (const auto& row : rows) {
    if (row.metadata.at("subject") != "1" || row.sensor_site != "right_wrist") continue;
    const Take t = import_manifest_row(row);
    const SensorStream v = virtual_accelerometer(*t.markers, row.sensor_site);
    const SensorStream& s = t.sensors.at(0);
    // Virtual signal on a uniform 100 Hz grid over the trial, so the joined stream is regular.
    const double dur = s.samples() / s.rate_hz;
    std::vector<double> grid;
    for (double u = 0; u < dur; u += 0.01) grid.push_back(u);
    const SensorStream vg = resample(v, grid);
    for (std::size_t i = 0; i < grid.size(); ++i)
      reference.times_s.push_back(t0 + grid[i]), reference.acc_g.push_back(vg.acc_g[i]);
    for (int i = 0; i < s.samples(); ++i)
      measured.times_s.push_back(t0 + i / s.rate_hz), measured.acc_g.push_back(s.acc_g[ix(i)]);
    t0 += dur;
    frame_s = std::max(frame_s, 1.0 / t.markers->rate_hz);
    ++trials;
  }
  classify_sample_times(measured);
  classify_sample_times(reference);
  ASSERT_GT(trials, 70);
  const SyncResult base = estimate_sync(measured, reference);
  std::printf("session of %d trials, %.0f s: offset %+.3f s, ratio %.5f, r %.2f, confidence %.2f\n", trials, t0,
              base.offset_s, base.rate_ratio, base.correlation, base.confidence);
  EXPECT_TRUE(base.drift_estimated);
  EXPECT_GT(base.correlation, 0.5);
  for (double shift : {-0.8, 0.37}) {
    const SyncResult s = estimate_sync(retimed(measured, shift, 1.0), reference);
    EXPECT_NEAR(s.offset_s, base.offset_s - shift, frame_s) << "shift " << shift;
    EXPECT_NEAR(s.rate_ratio, base.rate_ratio, 0.002) << "shift " << shift;
  }
  for (double e : {-0.01, 0.01}) {
    const SyncResult s = estimate_sync(retimed(measured, 0.0, 1.0 + e), reference);
    std::printf("  rate error %+.2f: ratio %.5f (expected %.5f), offset %+.3f\n", e, s.rate_ratio,
                base.rate_ratio / (1 + e), s.offset_s);
    EXPECT_NEAR(s.rate_ratio, base.rate_ratio / (1.0 + e), 0.002) << "rate error " << e;
    EXPECT_NEAR(s.offset_s, base.offset_s, frame_s) << "rate error " << e;
  }
}

}  // namespace
}  // namespace mg
