// The DualShock 4 / DualSense and Joy-Con / Pro Controller protocols and drivers: every shared
// capture of a Sony or Switch controller decodes to the values its README lists (raw counts
// exactly, calibrated values to its four decimals), every Bluetooth CRC is checked, corrupt
// calibrations fall back to nominal values, and the drivers' bring-up runs over scripted fakes on
// a virtual clock (the Bluetooth DS4 that streams only after its feature read, Joy-Con
// subcommands retried when no ack comes, padded reads).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/devices/driver.h"
#include "core/devices/fake_pads.h"
#include "core/devices/hid_capture.h"
#include "core/devices/motion_decoder.h"
#include "core/devices/sony.h"
#include "core/devices/switch_hid.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

using std::chrono::milliseconds;
using Bytes = std::vector<std::uint8_t>;

#define SKIP_WITHOUT_CAPTURES()                                  \
  if (!std::filesystem::exists(test::data_file("hid-captures"))) \
  GTEST_SKIP() << "no " << test::data_file("hid-captures")

HidCapture capture(const std::string& name) { return read_hid_capture(test::data_file("hid-captures/" + name)); }

void expect_near(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol, const std::string& what) {
  EXPECT_LE((got - want).cwiseAbs().maxCoeff(), tol)
      << what << ": got " << got.transpose() << ", want " << want.transpose();
}

struct FirstMotion {
  std::string file;
  Eigen::Vector3i gyro, accel;
  std::uint32_t timestamp;
  std::optional<Eigen::Vector3d> acc_g, gyro_dps;  // README values (gyro: convention B), when calibrated
};

TEST(SonyCaptures, EveryCaptureDecodesToItsReadmeValuesAndEveryBluetoothCrcHolds) {
  SKIP_WITHOUT_CAPTURES();
  const std::vector<FirstMotion> cases{
      {"ds4-bt-1C666D-steam.txt",
       {18, 79, -30},
       {361, 7209, -4199},
       47801,
       Eigen::Vector3d(0.0448, 0.8766, -0.5003),
       Eigen::Vector3d(0.3059, 0.9772, -1.7751)},
      {"ds4-bt-F4939F-ubuntu-page.txt",
       {22, 67, -31},
       {1855, 7505, -2478},
       33864,
       Eigen::Vector3d(0.2101, 0.9254, -0.3053),
       Eigen::Vector3d(0.9147, 3.8386, -2.5620)},
      {"ds4-usb-clone1-run1.txt", {-23, -7, -19}, {84, 7922, 1359}, 4979, std::nullopt, std::nullopt},
      {"ds4-usb-clone1-run2.txt",
       {-16, -7, -18},
       {234, 8040, 1294},
       3110,
       Eigen::Vector3d(0.0286, 0.9814, 0.1580),
       Eigen::Vector3d(-0.9836, -0.4303, -1.1065)},
      {"dualsense-bt-4CB99B-blueretro.txt", {7, -3, -3}, {160, 8054, -2171}, 22348638, std::nullopt, std::nullopt},
      {"dualsense-bt-steam-ledchange.txt",
       {6, 23, 9},
       {468, 5062, -6435},
       444681459,
       Eigen::Vector3d(0.0571, 0.6118, -0.7838),
       Eigen::Vector3d(-0.0610, 1.4043, 0.8401)},
      {"dualsense-usb-nondebug.txt", {-14, 10, -14}, {-72, 7679, 2206}, 2934476762u, std::nullopt, std::nullopt}};
  for (const FirstMotion& c : cases) {
    SCOPED_TRACE(c.file);
    const HidCapture cap = capture(c.file);
    const auto kind = controller_kind(cap.vendor_id, cap.product_id);
    ASSERT_TRUE(kind);
    const auto model = *kind == ControllerKind::dualshock4 ? sony::Model::dualshock4 : sony::Model::dualsense;
    auto decoder = make_decoder(*kind, cap.bus);
    calibrate_from_capture(*decoder, cap);
    EXPECT_EQ(decoder->calibrated(), c.acc_g.has_value()) << decoder->calibration_problem();
    std::optional<ImuSample> first;
    std::size_t bluetooth_reports = 0;
    for (const HidReport& r : cap.input) {
      const auto m = sony::parse_motion(model, r.bytes);
      if (m && cap.bus == HidBus::bluetooth) ++bluetooth_reports;
      auto samples = decoder->decode(r.bytes, 0);
      if (!first && !samples.empty()) {
        first = samples.front();
        EXPECT_EQ(m->timestamp, c.timestamp);
      }
    }
    EXPECT_EQ(decoder->crc_failures(), 0) << "of " << bluetooth_reports << " Bluetooth reports";
    ASSERT_TRUE(first);
    EXPECT_EQ(first->acc_raw, c.accel);
    EXPECT_EQ(*first->gyro_raw, c.gyro);
    EXPECT_EQ(first->device_time_s, 0.0) << "the first report starts the device clock";
    if (c.acc_g) {
      expect_near(first->acc_g, *c.acc_g, 6e-5, "acceleration in g");
      expect_near(*first->gyro_dps, *c.gyro_dps, 6e-5, "angular rate in deg/s (bias taken off)");
      EXPECT_NEAR(first->acc_g.norm(), 1.0, 0.02) << "a resting pad reads 1 g";
    } else {
      expect_near(first->acc_g, c.accel.cast<double>() / 8192.0, 1e-12, "nominal 8192 counts per g");
    }
  }
}

TEST(SonyCaptures, BluetoothStreamsCarryTheirDeviceClockUnwrapped) {
  SKIP_WITHOUT_CAPTURES();
  // ~5 s of 0x11 at ~250 Hz: the 16-bit clock of 16/3 us ticks wraps every 0.35 s, about 14 times.
  const HidCapture cap = capture("ds4-bt-F4939F-ubuntu-page.txt");
  auto decoder = make_decoder(ControllerKind::dualshock4, HidBus::bluetooth);
  calibrate_from_capture(*decoder, cap);
  std::vector<std::pair<double, double>> times;  // host, device
  for (const HidReport& r : cap.input)
    for (const ImuSample& s : decoder->decode(r.bytes, *r.time_s)) times.emplace_back(s.time_s, *s.device_time_s);
  ASSERT_GT(times.size(), 1000u);
  for (std::size_t i = 1; i < times.size(); ++i) ASSERT_GT(times[i].second, times[i - 1].second) << i;
  const double host = times.back().first - times.front().first, device = times.back().second;
  EXPECT_GT(device, 4.0);
  EXPECT_NEAR(device / host, 1.0, 0.01) << "device " << device << " s over host " << host << " s";
}

TEST(SonyCaptures, CalibrationReportsOfEveryLayoutReadAsTheReadmeSays) {
  SKIP_WITHOUT_CAPTURES();
  const HidCapture hidtools = capture("sony-feature-reports-hidtools.txt");
  // hid-tools' DS4: one controller's calibration in the USB layout (0x02) and the Bluetooth one (0x05).
  std::vector<sony::Calibration> ds4;
  for (const HidReport& f : hidtools.feature) {
    if (f.bytes[0] == 0x02) ds4.push_back(sony::parse_calibration(sony::Model::dualshock4, HidBus::usb, f.bytes));
    if (f.bytes[0] == 0x05 && f.bytes.size() == 41 && sony::bt_crc_ok(sony::kFeatureSeed, f.bytes, 41))
      ds4.push_back(sony::parse_calibration(sony::Model::dualshock4, HidBus::bluetooth, f.bytes));
  }
  ASSERT_EQ(ds4.size(), 2u);
  for (const auto& c : ds4) {
    ASSERT_TRUE(c.calibrated) << c.problem;
    EXPECT_EQ(c.gyro_bias, Eigen::Vector3i(30, 5, -30));
    // pitch: plus 8946, minus -8881, speed 540 + 540.
    EXPECT_NEAR(c.gyro_counts_per_dps.x(), (8946.0 + 8881.0) / 1080.0, 1e-12);
    EXPECT_NEAR(c.acc_counts_per_g.y(), (7820.0 + 8524.0) / 2.0, 1e-12);
    EXPECT_NEAR(c.acc_bias.y(), 7820 - (7820 + 8524) / 2, 1e-12);
  }
  const HidCapture ts = capture("dualsense-calibration-dualsense-ts.txt");
  ASSERT_EQ(ts.feature.size(), 2u);
  const auto usb = sony::parse_calibration(sony::Model::dualsense, HidBus::usb, ts.feature[0].bytes);
  const auto bt = sony::parse_calibration(sony::Model::dualsense, HidBus::bluetooth, ts.feature[1].bytes);
  ASSERT_TRUE(usb.calibrated && bt.calibrated) << usb.problem << bt.problem;
  EXPECT_EQ(usb.gyro_bias, Eigen::Vector3i(0, -1, -4));
  EXPECT_EQ(bt.gyro_bias, Eigen::Vector3i(2, -6, -10));
  EXPECT_NEAR(usb.acc_counts_per_g.z(), (8180.0 + 8209.0) / 2.0, 1e-12);
}

TEST(Sony, ACorruptOrImpossibleCalibrationFallsBackToNominalValuesWithAReason) {
  Bytes good = FakeSonyPad::calibration_report(sony::Model::dualshock4, HidBus::bluetooth, Eigen::Vector3i(3, 4, 5),
                                               8829, -8829, 8192, -8192);
  ASSERT_TRUE(sony::parse_calibration(sony::Model::dualshock4, HidBus::bluetooth, good).calibrated);
  Bytes flipped = good;
  flipped[20] ^= 0x01;
  const auto bad_crc = sony::parse_calibration(sony::Model::dualshock4, HidBus::bluetooth, flipped);
  EXPECT_FALSE(bad_crc.calibrated);
  EXPECT_NE(bad_crc.problem.find("CRC"), std::string::npos) << bad_crc.problem;
  const auto flat = sony::parse_calibration(
      sony::Model::dualsense, HidBus::usb,
      FakeSonyPad::calibration_report(sony::Model::dualsense, HidBus::usb, Eigen::Vector3i::Zero(), 8829, -8829, 5, 5));
  EXPECT_FALSE(flat.calibrated);
  EXPECT_NE(flat.problem.find("accelerometer axis 0"), std::string::npos) << flat.problem;
  const auto no_speed =
      sony::parse_calibration(sony::Model::dualshock4, HidBus::usb,
                              FakeSonyPad::calibration_report(sony::Model::dualshock4, HidBus::usb,
                                                              Eigen::Vector3i::Zero(), 0, 0, 8192, -8192));
  EXPECT_FALSE(no_speed.calibrated);
  EXPECT_NE(no_speed.problem.find("gyro axis 0"), std::string::npos) << no_speed.problem;
  // Nominal values are the sensor's datasheet scales, not whatever the report held.
  expect_near(no_speed.acc_g(Eigen::Vector3i(0, 8192, -4096)), Eigen::Vector3d(0, 1, -0.5), 1e-12, "nominal accel");
  expect_near(no_speed.gyro_dps(Eigen::Vector3i(32768, 0, 0)), Eigen::Vector3d(2000, 0, 0), 1e-9, "nominal gyro");
  EXPECT_FALSE(sony::parse_calibration(sony::Model::dualshock4, HidBus::usb, Bytes{0x02, 0x01}).calibrated);
  EXPECT_FALSE(sony::parse_motion(sony::Model::dualshock4, Bytes{0x11, 0xC0, 0x00}))
      << "a short 0x11 is no motion report";
}

TEST(SonyDriver, ABluetoothDualShock4StreamsOnlyAfterItsFeatureRead) {
  FakeSonyPad pad(sony::Model::dualshock4, HidBus::bluetooth);
  pad.pad_reads_to(547);  // what Windows hidapi does: reports are parsed by id, never by length
  for (int i = 0; i < 5; ++i) {
    const HidRead r = pad.read(milliseconds(50));
    ASSERT_EQ(r.status, HidRead::Status::report);
    EXPECT_EQ(r.bytes[0], 0x01) << "the short report until the feature read";
    EXPECT_FALSE(sony::parse_motion(sony::Model::dualshock4, std::span(r.bytes).first(10)));
  }
  SonyDriver driver(ControllerKind::dualshock4, HidBus::bluetooth, pad);
  ASSERT_EQ(driver.start(1), "");
  EXPECT_EQ(pad.features_read(), 1);
  EXPECT_TRUE(driver.calibrated()) << driver.calibration_problem();
  std::vector<ImuSample> samples;
  while (pad.now() < 1.0)
    if (auto s = driver.next(milliseconds(100))) samples.push_back(*s);
  ASSERT_GT(samples.size(), 200u);
  EXPECT_NEAR(static_cast<double>(samples.size()),
              (samples.back().time_s - samples.front().time_s) / FakeSonyPad::kPeriodS + 1, 1e-6)
      << "one sample every 4 ms, none lost";
  EXPECT_EQ(driver.crc_failures(), 0);
  expect_near(samples.back().acc_g, Eigen::Vector3d(0, 1, 0), 1e-12, "face up");
  // The 16-bit device clock wrapped twice in that second and reads on.
  EXPECT_NEAR(*samples.back().device_time_s - *samples.front().device_time_s,
              samples.back().time_s - samples.front().time_s, 1e-5);
}

TEST(SonyDriver, APadWhoseCalibrationCannotBeReadSaysWhyOverBluetoothAndRunsNominalOverUsb) {
  FakeSonyPad bt(sony::Model::dualsense, HidBus::bluetooth);
  bt.set_calibration_report({});
  SonyDriver bt_driver(ControllerKind::dualsense, HidBus::bluetooth, bt);
  EXPECT_NE(bt_driver.start(1).find("only once its calibration report has been read"), std::string::npos);
  EXPECT_EQ(bt.features_read(), 2) << "read once more before giving up";

  FakeSonyPad usb(sony::Model::dualsense, HidBus::usb);
  usb.set_calibration_report({});
  SonyDriver usb_driver(ControllerKind::dualsense, HidBus::usb, usb);
  ASSERT_EQ(usb_driver.start(1), "");
  EXPECT_FALSE(usb_driver.calibrated());
  EXPECT_NE(usb_driver.calibration_problem().find("no calibration feature report 0x05"), std::string::npos);
  const auto s = usb_driver.next(milliseconds(50));
  ASSERT_TRUE(s);
  expect_near(s->acc_g, Eigen::Vector3d(0, 1, 0), 1e-12, "nominal 8192 counts per g");
}

TEST(SwitchCaptures, TheProControllerDecodesToItsReadmeValuesInTheDeviceFrame) {
  SKIP_WITHOUT_CAPTURES();
  const HidCapture cap = capture("switch-pro-bt-E8DA20-steam.txt");
  auto decoder = make_decoder(ControllerKind::pro_controller, cap.bus);
  calibrate_from_capture(*decoder, cap);
  ASSERT_TRUE(decoder->calibrated()) << decoder->calibration_problem();
  std::vector<ImuSample> first;
  const HidReport* report = nullptr;
  for (const HidReport& r : cap.input) {
    first = decoder->decode(r.bytes, *r.time_s);
    if (!first.empty()) {
      report = &r;
      break;
    }
  }
  ASSERT_EQ(first.size(), 3u);
  EXPECT_NEAR(*report->time_s, 13.333270, 1e-6);
  EXPECT_EQ(first[0].acc_raw, Eigen::Vector3i(2405, -1349, 2947));
  EXPECT_EQ(*first[0].gyro_raw, Eigen::Vector3i(13, -148, 162));
  EXPECT_EQ(first[1].acc_raw, Eigen::Vector3i(2411, -1368, 2945));
  EXPECT_EQ(*first[2].gyro_raw, Eigen::Vector3i(5, -140, 124));
  // README, sensor axes: accel (0.5856, -0.3334, 0.7449) g, gyro (0.8545, -8.6638, 9.8880) deg/s.
  // Device frame: right = -Y, up = Z, back = -X.
  expect_near(first[0].acc_g, Eigen::Vector3d(0.3334, 0.7449, -0.5856), 6e-5, "acceleration");
  expect_near(*first[0].gyro_dps, Eigen::Vector3d(8.6638, 9.8880, -0.8545), 6e-5, "angular rate");
  EXPECT_NEAR(first[0].acc_g.norm(), 1.0, 0.02) << "a resting controller reads 1 g";
  EXPECT_NEAR(first[2].time_s - first[0].time_s, 0.010, 1e-12) << "three samples 5 ms apart, the last one now";
  EXPECT_EQ(decoder->battery_percent(), 100);
}

// Three samples a report are dated back from its arrival, 5 ms apart; two reports held up and
// read 2 ms apart (a busy machine) must still give times that only go forward, or the recorded
// sensor CSV would not read back.
TEST(SwitchCaptures, ReportsReadCloseTogetherStillGiveSampleTimesThatOnlyGoForward) {
  SKIP_WITHOUT_CAPTURES();
  const HidCapture cap = capture("switch-pro-bt-E8DA20-steam.txt");
  auto decoder = make_decoder(ControllerKind::pro_controller, cap.bus);
  std::vector<ImuSample> all;
  double t = 10.0;
  int reports = 0;
  for (const HidReport& r : cap.input) {
    const auto samples = decoder->decode(r.bytes, t);
    if (samples.empty()) continue;
    all.insert(all.end(), samples.begin(), samples.end());
    t += ++reports % 2 ? 0.002 : 0.028;  // pairs read together, 15 ms a report on average
    if (reports == 20) break;
  }
  ASSERT_EQ(all.size(), 60u);
  for (std::size_t i = 1; i < all.size(); ++i) ASSERT_GT(all[i].time_s, all[i - 1].time_s) << i;
  EXPECT_NEAR(all[2].time_s - all[0].time_s, 0.010, 1e-12) << "spaced as before where the reports allow";
}

TEST(SwitchCaptures, JoyConCapturesHaveTheirImuOffAndTheirSpiRepliesRead) {
  SKIP_WITHOUT_CAPTURES();
  for (const char* file : {"joycon-l-bt-blueretro.txt", "joycon-r-bt-blueretro.txt"}) {
    SCOPED_TRACE(file);
    const HidCapture cap = capture(file);
    auto decoder = make_decoder(*controller_kind(cap.vendor_id, cap.product_id), cap.bus);
    calibrate_from_capture(*decoder, cap);
    EXPECT_FALSE(decoder->calibrated()) << "neither capture read 0x6020";
    std::size_t full = 0;
    for (const HidReport& r : cap.input) {
      if (const auto f = nx::parse_full(r.bytes); f && f->id == nx::kFullReport) {
        ++full;
        EXPECT_TRUE(f->imu.empty()) << "line " << r.line;
      }
      EXPECT_TRUE(decoder->decode(r.bytes, 0).empty());
    }
    EXPECT_GT(full, 10u);
    bool stick = false;
    for (const HidReport& r : cap.calibration)
      if (const auto spi = nx::parse_spi_reply(r.bytes); spi && spi->address == 0x603d) {
        stick = true;
        EXPECT_EQ(spi->bytes.size(), 18u);
      }
    EXPECT_TRUE(stick);
  }
  const HidCapture left = capture("joycon-l-bt-blueretro.txt");
  for (const HidReport& r : left.input)
    if (const auto f = nx::parse_full(r.bytes); f && f->id == nx::kFullReport) {
      EXPECT_EQ(f->timer, 65);
      EXPECT_EQ(f->battery_level, 4);
      EXPECT_FALSE(f->charging);
      break;
    }
}

TEST(Switch, OutputReportsAndCalibrationBlocksAsTheProtocolDocumentsThem) {
  const Bytes imu_on = nx::subcommand(0x13, nx::kEnableImu, Bytes{0x01});
  ASSERT_EQ(imu_on.size(), 49u);
  EXPECT_EQ(Bytes(imu_on.begin(), imu_on.begin() + 12),
            (Bytes{0x01, 0x03, 0x00, 0x01, 0x40, 0x40, 0x00, 0x01, 0x40, 0x40, 0x40, 0x01}))
      << "counter kept to 4 bits, neutral rumble, subcommand, argument";
  Bytes odd(49, 0);
  odd[0] = nx::kFullReport;
  odd[2] = 0xE0;  // a battery nibble above "full" (found by fuzz_pads): read as full, not 175 %
  EXPECT_EQ(nx::parse_full(odd)->battery_level, 8);
  const Bytes spi = nx::spi_read(0, 0x6020, 24);
  EXPECT_EQ(Bytes(spi.begin() + 10, spi.begin() + 16), (Bytes{0x10, 0x20, 0x60, 0x00, 0x00, 0x18}));
  // The Pro Controller's factory block from the capture (README): origins and sensitivities.
  const Bytes block{0xd4, 0xff, 0xc9, 0x00, 0x30, 0x02, 0x00, 0x40, 0x00, 0x40, 0x00, 0x40,
                    0xff, 0xff, 0xfa, 0xff, 0x00, 0x00, 0xe7, 0x3b, 0xe7, 0x3b, 0xe7, 0x3b};
  const auto c = nx::parse_imu_calibration(block);
  ASSERT_TRUE(c.calibrated) << c.problem;
  EXPECT_EQ(c.acc_origin, Eigen::Vector3i(-44, 201, 560));
  EXPECT_EQ(c.gyro_origin, Eigen::Vector3i(-1, -6, 0));
  EXPECT_EQ(c.gyro_sens, Eigen::Vector3i::Constant(15335));
  const auto unwritten = nx::parse_imu_calibration(Bytes(24, 0xFF));
  EXPECT_FALSE(unwritten.calibrated);
  EXPECT_NE(unwritten.problem.find("never written"), std::string::npos);
  Bytes absurd = block;
  absurd[6] = absurd[7] = 0;  // accel X sensitivity 0: below its origin
  EXPECT_FALSE(nx::parse_imu_calibration(absurd).calibrated);
  EXPECT_FALSE(nx::parse_user_imu_calibration(Bytes(26, 0xFF))) << "no magic, no user calibration";
  Bytes user(2 + block.size());
  user[0] = 0xB2;
  user[1] = 0xA1;
  std::copy(block.begin(), block.end(), user.begin() + 2);
  ASSERT_TRUE(nx::parse_user_imu_calibration(user));
}

TEST(Switch, TheRightJoyConsSensorIsTurnedOverAgainstTheLeftOnes) {
  // The same raw reading on a left and a right Joy-Con: X and Y of the device frame flip.
  Bytes r(49, 0);
  r[0] = nx::kFullReport;
  const Eigen::Vector3i acc(1000, 2000, 3000), gyro(100, 200, 300);
  for (std::size_t s = 0; s < 3; ++s)
    for (int a = 0; a < 3; ++a) {
      const std::size_t at = 13 + 12 * s + 2 * static_cast<std::size_t>(a);
      r[at] = static_cast<std::uint8_t>(acc[a] & 0xFF);
      r[at + 1] = static_cast<std::uint8_t>(acc[a] >> 8);
      r[at + 6] = static_cast<std::uint8_t>(gyro[a] & 0xFF);
      r[at + 7] = static_cast<std::uint8_t>(gyro[a] >> 8);
    }
  const auto left = make_decoder(ControllerKind::joycon_left, HidBus::bluetooth)->decode(r, 1.0);
  const auto right = make_decoder(ControllerKind::joycon_right, HidBus::bluetooth)->decode(r, 1.0);
  ASSERT_EQ(left.size(), 3u);
  ASSERT_EQ(right.size(), 3u);
  expect_near(left[0].acc_g, Eigen::Vector3d(-2000, 3000, -1000) / 4096.0, 1e-12, "left: (-Y, Z, -X), nominal");
  expect_near(right[0].acc_g, Eigen::Vector3d(2000, -3000, -1000) / 4096.0, 1e-12, "right: X and Y flipped");
  expect_near(*right[0].gyro_dps, Eigen::Vector3d(200, -300, -100) * 936.0 / 13371.0, 1e-12, "right gyro");
}

TEST(SwitchDriver, BringsEitherJoyConUpAndStreamsThreeSamplesPerReportUpright) {
  for (const ControllerKind kind : {ControllerKind::joycon_left, ControllerKind::joycon_right}) {
    SCOPED_TRACE(controller_id(kind));
    FakeSwitchPad pad(kind);
    pad.pad_reads_to(362);
    SwitchDriver driver(kind, pad);
    ASSERT_EQ(driver.start(2), "");
    EXPECT_TRUE(pad.imu_on());
    EXPECT_EQ(pad.mode(), nx::kFullReport);
    EXPECT_EQ(pad.leds(), 0x02) << "player 2";
    EXPECT_TRUE(driver.calibrated()) << driver.calibration_problem();
    EXPECT_EQ(driver.retries(), 0);
    std::vector<ImuSample> samples;
    while (pad.now() < 1.0)
      if (auto s = driver.next(milliseconds(100))) samples.push_back(*s);
    EXPECT_NEAR(static_cast<double>(samples.size()), 3.0 / FakeSwitchPad::kPeriodS, 6);
    for (std::size_t i = 1; i < samples.size(); ++i)
      ASSERT_NEAR(samples[i].time_s - samples[i - 1].time_s, 0.005, 1e-9) << i;
    // Face up: the right one's sensor reads -1 g on its Z, and both read +1 g up in the device frame.
    expect_near(samples.back().acc_g, Eigen::Vector3d(0, 1, 0), 1e-12, "face up: +1 g up");
  }
}

TEST(SwitchDriver, SubcommandsWithoutAckAreSentAgainAndAControllerThatNeverAcksIsNamed) {
  FakeSwitchPad pad(ControllerKind::pro_controller);
  pad.drop_next_acks(2);
  SwitchDriver driver(ControllerKind::pro_controller, pad);
  ASSERT_EQ(driver.start(1), "");
  EXPECT_EQ(driver.retries(), 2);
  EXPECT_TRUE(driver.calibrated()) << "the third try of the SPI read was answered";
  EXPECT_TRUE(driver.next(milliseconds(100)));

  FakeSwitchPad mute(ControllerKind::joycon_right);
  mute.drop_next_acks(1000);
  SwitchDriver silent(ControllerKind::joycon_right, mute);
  EXPECT_EQ(silent.start(1), "no ack to subcommand 0x40 (turn the IMU on) after 3 tries");
  EXPECT_FALSE(silent.calibrated());
  EXPECT_EQ(mute.subcommands_received(), 3 * SwitchDriver::kAttempts);
}

TEST(SwitchDriver, AUserCalibrationReplacesTheFactoryOne) {
  FakeSwitchPad pad(ControllerKind::pro_controller);
  Bytes block(24, 0);
  const auto put = [&block](std::size_t at, int v) {
    block[at] = static_cast<std::uint8_t>(v & 0xFF);
    block[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
  };
  for (std::size_t a = 0; a < 3; ++a) {
    put(6 + 2 * a, 8192);  // twice as sensitive as the factory's nominal 16384
    put(18 + 2 * a, 13371);
  }
  Bytes user(2 + block.size());
  user[0] = 0xB2;
  user[1] = 0xA1;
  std::copy(block.begin(), block.end(), user.begin() + 2);
  pad.poke_flash(nx::kUserImuMagicAddress, user);
  SwitchDriver driver(ControllerKind::pro_controller, pad);
  ASSERT_EQ(driver.start(1), "");
  const auto s = driver.next(milliseconds(100));
  ASSERT_TRUE(s);
  expect_near(s->acc_g, Eigen::Vector3d(0, 2, 0), 1e-12, "4096 counts read as 2 g with the user block");
}

TEST(Devices, EveryKindHasADriver) {
  FakeSonyPad pad(sony::Model::dualshock4, HidBus::usb);
  for (ControllerKind k : {ControllerKind::wii_remote, ControllerKind::wii_remote_plus, ControllerKind::joycon_left,
                           ControllerKind::joycon_right, ControllerKind::pro_controller, ControllerKind::dualshock4,
                           ControllerKind::dualsense, ControllerKind::dualsense_edge}) {
    EXPECT_TRUE(make_driver(k, HidBus::usb, pad)) << controller_id(k);
    EXPECT_TRUE(make_decoder(k, HidBus::usb)) << controller_id(k);
  }
}

}  // namespace
}  // namespace mg
