// The Wii Remote driver over the scripted fake remote (virtual clock, no sleeping) and the replay
// transport over real captures: bring-up order, calibration with its backup, re-arming after an
// unsolicited status report, padded reads, a remote that never answers or goes away.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/base/error.h"
#include "core/devices/controllers.h"
#include "core/devices/fake_wiimote.h"
#include "core/devices/hidapi_transport.h"
#include "core/devices/transport.h"
#include "core/devices/wiimote_driver.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

using std::chrono::milliseconds;
using Bytes = std::vector<std::uint8_t>;

std::vector<ImuSample> samples_until(WiimoteDriver& d, double until_s, const HidTransport& t) {
  std::vector<ImuSample> out;
  while (t.now() < until_s)
    if (auto s = d.next(milliseconds(100)))
      out.push_back(*s);
    else if (d.gone())
      break;
  return out;
}

// Starts the driver as player 1 and collects its samples until `until_s`.
std::vector<ImuSample> start_and_stream(FakeWiimote& remote, WiimoteDriver& driver, double until_s) {
  EXPECT_EQ(driver.start(1), "");
  return samples_until(driver, until_s, remote);
}

TEST(WiimoteDriver, BringsTheRemoteUpAndStreamsCalibratedSamples) {
  FakeWiimote remote;
  WiimoteDriver driver(remote);
  ASSERT_EQ(driver.start(2), "");
  EXPECT_TRUE(driver.calibrated());
  EXPECT_EQ(driver.battery(), 0xC0);
  // Status first, then the calibration block, then the player's LED and the reporting mode.
  const auto& w = remote.written();
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0], (Bytes{0x15, 0x00}));
  EXPECT_EQ(w[1], (Bytes{0x17, 0x00, 0x00, 0x00, 0x16, 0x00, 0x0a}));
  EXPECT_EQ(w[2], (Bytes{0x11, 0x20}));
  EXPECT_EQ(w[3], (Bytes{0x12, 0x04, 0x31}));
  EXPECT_EQ(remote.leds(), 0x2);
  const auto samples = samples_until(driver, 1.0, remote);
  ASSERT_GE(samples.size(), 95u);  // 100 Hz
  for (std::size_t i = 1; i < samples.size(); ++i)
    EXPECT_NEAR(samples[i].time_s - samples[i - 1].time_s, FakeWiimote::kPeriodS, 1e-9);
  // Lying still face up: (0, 0, +1) g through WiiBrew's calibration. Y has no lowest bit on the
  // wire, so its zero point 521 arrives as 520: one count, 0.01 g.
  EXPECT_EQ(samples.back().acc_raw, Eigen::Vector3i(521, 520, 632));
  // Remote axes (0, -1/105, 1) g: face up, tilted a hair; in the device frame up is +Y, back -Y_remote.
  EXPECT_NEAR(samples.back().acc_g.x(), 0.0, 1e-12);
  EXPECT_NEAR(samples.back().acc_g.y(), 1.0, 1e-12);
  EXPECT_NEAR(samples.back().acc_g.z(), 1.0 / 105, 1e-12);
}

TEST(WiimoteDriver, ABrokenCalibrationBlockFallsBackToTheBackupThenToNominalValues) {
  Bytes broken{0x82, 0x82, 0x82, 0x15, 0x9C, 0x9C, 0x9E, 0x38, 0x40, 0x00};  // checksum wrong
  {
    FakeWiimote remote;
    remote.poke_eeprom(wiimote::kCalibrationAddress, broken);
    WiimoteDriver driver(remote);
    ASSERT_EQ(driver.start(1), "");
    EXPECT_TRUE(driver.calibrated());
    EXPECT_EQ(driver.calibration().one_g, (wiimote::Accel10{627, 626, 632}));
    EXPECT_EQ(remote.written()[2], (Bytes{0x17, 0x00, 0x00, 0x00, 0x20, 0x00, 0x0a})) << "the backup was read";
  }
  FakeWiimote remote;
  remote.poke_eeprom(wiimote::kCalibrationAddress, broken);
  remote.poke_eeprom(wiimote::kCalibrationBackupAddress, broken);
  WiimoteDriver driver(remote);
  ASSERT_EQ(driver.start(1), "") << "a remote without calibration still streams";
  EXPECT_FALSE(driver.calibrated());
  const auto s = driver.next(milliseconds(100));
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->acc_g.y(), (632 - 512) / 100.0, 1e-12) << "nominal: 512 at 0 g, 100 counts per g (remote Z is up)";
}

TEST(WiimoteDriver, AnUnsolicitedStatusReportIsFollowedByTheModeAgain) {
  FakeWiimote remote;
  remote.send_status_at(0.5);
  remote.set_battery(0x40);
  WiimoteDriver driver(remote);
  const auto samples = start_and_stream(remote, driver, 1.0);
  EXPECT_EQ(driver.rearms(), 1);
  EXPECT_EQ(driver.battery(), 0x40);
  EXPECT_EQ(remote.mode(), wiimote::kButtonsAccel);
  // No gap longer than two periods: the mode was sent again at once.
  double gap = 0;
  for (std::size_t i = 1; i < samples.size(); ++i) gap = std::max(gap, samples[i].time_s - samples[i - 1].time_s);
  EXPECT_LE(gap, 2 * FakeWiimote::kPeriodS + 1e-9);
  EXPECT_GE(samples.size(), 90u);
}

TEST(WiimoteDriver, PaddedReadsAndAVanishingRemote) {
  FakeWiimote remote;
  remote.pad_reads_to(22);
  remote.disconnect_at(0.3);
  WiimoteDriver driver(remote);
  const auto samples = start_and_stream(remote, driver, 1.0);
  EXPECT_TRUE(driver.gone());
  EXPECT_GE(samples.size(), 25u);
  EXPECT_LE(samples.back().time_s, 0.3);
  EXPECT_NEAR(samples.back().acc_g.y(), 1.0, 1e-12) << "padding is not read as data";
  EXPECT_FALSE(driver.next(milliseconds(100)));
}

TEST(WiimoteDriver, ARumblePulseEndsOnTimeAndSurvivesARearm) {
  FakeWiimote remote;
  remote.send_status_at(0.35);  // the re-arm inside the pulse must keep the motor on
  WiimoteDriver driver(remote);
  ASSERT_EQ(driver.start(1), "");
  samples_until(driver, 0.2, remote);
  ASSERT_TRUE(driver.rumble_pulse(milliseconds(250)));
  const double on_at = remote.now();
  EXPECT_TRUE(remote.rumbling());
  samples_until(driver, 0.4, remote);
  EXPECT_EQ(driver.rearms(), 1);
  EXPECT_TRUE(remote.rumbling()) << "the mode sent again carries the rumble bit";
  const auto samples = samples_until(driver, 1.0, remote);
  EXPECT_FALSE(remote.rumbling());
  EXPECT_FALSE(driver.rumbling());
  ASSERT_EQ(remote.rumble_started().size(), 1u);
  ASSERT_EQ(remote.rumble_stopped().size(), 1u);
  EXPECT_NEAR(remote.rumble_started()[0], on_at, 1e-12);
  // Off within one report period of the end, and the stream carried on through it.
  EXPECT_GE(remote.rumble_stopped()[0], on_at + 0.25 - 1e-9);
  EXPECT_LE(remote.rumble_stopped()[0], on_at + 0.25 + FakeWiimote::kPeriodS);
  EXPECT_GE(samples.size(), 55u);
  EXPECT_EQ(remote.mode(), wiimote::kButtonsAccel);
}

// A device that never answers.
class Silent : public HidTransport {
 public:
  bool write(std::span<const std::uint8_t>) override { return true; }
  HidRead read(milliseconds timeout) override {
    now_ += static_cast<double>(timeout.count()) / 1000.0;
    HidRead r;
    r.time_s = now_;
    return r;
  }
  std::optional<std::vector<std::uint8_t>> get_feature(std::uint8_t) override { return std::nullopt; }
  double now() const override { return now_; }

 private:
  double now_ = 0;
};

TEST(WiimoteDriver, ADeviceThatNeverAnswersIsNoWiiRemote) {
  Silent device;
  WiimoteDriver driver(device);
  EXPECT_EQ(driver.start(1), "no status reply within 1 s: not a Wii Remote, or asleep");
  EXPECT_LE(device.now(), 1.2) << "gave up after about a second";
}

TEST(ReplayTransport, PlaysACaptureAtItsTimesAndAnswersFeatureReads) {
  const auto dir = test::data_file("hid-captures");
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir;
  ReplayTransport replay(read_hid_capture(dir / "wii-remote-bt-0017AB-ubuntu-sync.txt"));
  HidRead first = replay.read(milliseconds(10));
  ASSERT_EQ(first.status, HidRead::Status::report);
  EXPECT_EQ(first.time_s, 0.0) << "times count from the first report (17.161814 s in the file)";
  const HidRead second = replay.read(milliseconds(10));
  EXPECT_NEAR(second.time_s, 17.163188 - 17.161814, 1e-9);
  int n = 2;
  while (replay.read(milliseconds(10)).status == HidRead::Status::report) ++n;
  EXPECT_EQ(n, 183) << "every report, then gone";
  EXPECT_FALSE(replay.write(Bytes{0x15, 0x00})) << "a finished replay is a device that is gone";
  // Feature replies come from the capture's feature section.
  ReplayTransport ds4(read_hid_capture(dir / "ds4-usb-clone1-run2.txt"));
  const auto feature = ds4.get_feature(0x02);
  ASSERT_TRUE(feature);
  EXPECT_EQ(feature->front(), 0x02);
  EXPECT_FALSE(ds4.get_feature(0x77));
}

}  // namespace
}  // namespace mg

namespace mg {
namespace {

TEST(Controllers, EverySharedCaptureIsAKnownController) {
  const auto dir = test::data_file("hid-captures");
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir;
  const std::vector<std::pair<std::string, ControllerKind>> files{
      {"wii-remote-bt-0017AB-ubuntu-sync.txt", ControllerKind::wii_remote},
      {"joycon-l-bt-blueretro.txt", ControllerKind::joycon_left},
      {"joycon-r-bt-blueretro.txt", ControllerKind::joycon_right},
      {"switch-pro-bt-E8DA20-steam.txt", ControllerKind::pro_controller},
      {"ds4-usb-clone1-run1.txt", ControllerKind::dualshock4},
      {"ds4-bt-1C666D-steam.txt", ControllerKind::dualshock4},
      {"dualsense-usb-nondebug.txt", ControllerKind::dualsense},
      {"dualsense-bt-4CB99B-blueretro.txt", ControllerKind::dualsense}};
  for (const auto& [file, kind] : files) {
    const HidCapture c = read_hid_capture(dir / file);
    EXPECT_EQ(controller_kind(c.vendor_id, c.product_id), kind) << file;
  }
  EXPECT_FALSE(controller_kind(0x046d, 0xc52b)) << "a Logitech receiver is no controller of ours";
  EXPECT_EQ(controller_name(ControllerKind::joycon_right), "Joy-Con (R)");
  EXPECT_EQ(controller_id(ControllerKind::dualsense_edge), "dualsense-edge");
}

TEST(Controllers, TheListingNamesEachControllerAndSaysWhenThereIsNone) {
  EXPECT_NE(controllers_table({}).find("no controllers attached"), std::string::npos);
  EXPECT_EQ(controllers_json({}), "{\n  \"controllers\": []\n}\n");
  HidDeviceInfo pad;
  pad.path = "/dev/hidraw3";
  pad.vendor_id = 0x054c;
  pad.product_id = 0x09cc;
  pad.bus = HidBus::bluetooth;
  pad.serial = "1c:66:6d:e2:d4:d2";
  pad.kind = ControllerKind::dualshock4;
  HidDeviceInfo remote;
  remote.path = "/dev/hidraw5";
  remote.vendor_id = 0x057e;
  remote.product_id = 0x0306;
  remote.bus = HidBus::bluetooth;
  remote.kind = ControllerKind::wii_remote;
  const std::string table = controllers_table({pad, remote});
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 3) << "a heading and one line per controller:\n" << table;
  EXPECT_NE(table.find("DualShock 4      054c:09cc bluetooth 1c:66:6d:e2:d4:d2  /dev/hidraw3"), std::string::npos)
      << table;
  EXPECT_NE(table.find("Wii Remote       057e:0306 bluetooth -                  /dev/hidraw5"), std::string::npos)
      << table;
  const std::string json = controllers_json({pad, remote});
  EXPECT_NE(json.find("\"kind\": \"dualshock4\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"product_id\": \"09cc\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"path\": \"/dev/hidraw5\""), std::string::npos) << json;
}

TEST(HidapiTransport, ADeviceThatCannotBeOpenedIsNamed) {
  try {
    HidapiTransport t("/dev/hidraw-none");
    ADD_FAILURE() << "opened a device that does not exist";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/hidraw-none: cannot open the device"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mg
