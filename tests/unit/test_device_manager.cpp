// The device manager over scripted controllers on the wall clock: discovery, one reader per
// device, samples through lock-free rings, status events, stable identities across replugs
// (100 unplug/replug cycles during a recording, no sample lost), recordings that replay
// bit-exact through the same driver, and devices that cannot be opened.
#include <gtest/gtest.h>

#include <thread>

#include "core/devices/device_manager.h"
#include "core/devices/driver.h"
#include "core/devices/fake_backend.h"
#include "core/devices/fake_wiimote.h"
#include "core/devices/recording.h"
#include "core/devices/spsc_ring.h"

namespace mg {
namespace {

using namespace std::chrono_literals;

// Waits (on the wall clock, at most `limit`) until `done` holds, draining samples meanwhile.
template <typename Done>
bool wait_for(DeviceManager& m, std::vector<DeviceSample>& drained, Done done, std::chrono::milliseconds limit = 10s) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    m.drain(drained);
    if (done()) return true;
    std::this_thread::sleep_for(1ms);
  }
  m.drain(drained);
  return done();
}

TEST(SpscRing, HandsEveryElementOverInOrderAndRefusesWhenFull) {
  SpscRing<int> small(3);
  EXPECT_EQ(small.capacity(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(small.push(i));
  EXPECT_FALSE(small.push(4)) << "full: the new element is refused, none overwritten";
  EXPECT_EQ(*small.pop(), 0);
  EXPECT_TRUE(small.push(4));

  SpscRing<int> ring(1024);
  constexpr int kCount = 200000;
  std::thread producer([&] {
    for (int i = 0; i < kCount;)
      if (ring.push(i)) ++i;
  });
  int expected = 0;
  while (expected < kCount)
    if (const auto v = ring.pop()) {
      ASSERT_EQ(*v, expected);
      ++expected;
    }
  producer.join();
  EXPECT_FALSE(ring.pop());
}

TEST(DeviceManager, FindsControllersOfEveryKindStreamsThemAndSaysWhatHappened) {
  FakeBackend backend(std::chrono::steady_clock::now(), 4.0);
  backend.plug(ControllerKind::wii_remote, "00:17:ab:29:ae:a3");
  backend.plug(ControllerKind::dualshock4, "1c:66:6d:e2:d4:d2");
  backend.plug(ControllerKind::joycon_left, "d4:f0:57:cd:7b:05");
  DeviceManager manager(backend, {});
  manager.discover();
  std::vector<DeviceSample> drained;
  std::array<int, 3> per_device{};
  ASSERT_TRUE(wait_for(manager, drained,
                       [&] {
                         per_device = {};
                         for (const auto& s : drained) ++per_device[static_cast<std::size_t>(s.device)];
                         return per_device[0] > 50 && per_device[1] > 50 && per_device[2] > 50;
                       }))
      << per_device[0] << " " << per_device[1] << " " << per_device[2];
  const auto all = manager.devices();
  ASSERT_EQ(all.size(), 3u);
  for (const auto& d : all) {
    EXPECT_TRUE(d.connected) << d.identity;
    EXPECT_TRUE(d.calibrated) << d.identity;
    EXPECT_EQ(d.dropped, 0);
    EXPECT_GE(d.battery_percent, 0) << d.identity;
  }
  // Samples are in the device frame: every fake lies face up.
  for (const auto& s : drained) ASSERT_NEAR(s.sample.acc_g.y(), 1.0, 0.02) << "device " << s.device;
  manager.stop();
  int connected = 0, closed = 0;
  for (const auto& e : manager.events()) {
    connected += e.kind == DeviceEvent::Kind::connected;
    closed += e.kind == DeviceEvent::Kind::disconnected && e.text.find("closed") != std::string::npos;
  }
  EXPECT_EQ(connected, 3);
  EXPECT_EQ(closed, 3);
}

TEST(DeviceManager, AHundredUnplugsDuringARecordingLoseNoSampleAndKeepTheSite) {
  FakeBackend backend(std::chrono::steady_clock::now(), 20.0);
  DeviceManager::Options options;
  options.record = true;
  DeviceManager manager(backend, options);
  const std::string remote = "8c:56:c5:5d:d6:87";
  manager.assign(remote, "rwrist");
  std::vector<DeviceSample> drained;
  std::int64_t last = 0;
  for (int cycle = 0; cycle < 100; ++cycle) {
    backend.plug(ControllerKind::wii_remote, remote);
    manager.discover();
    ASSERT_TRUE(wait_for(manager, drained,
                         [&] {
                           const auto d = manager.devices();
                           return !d.empty() && d[0].connected && d[0].samples >= last + 5;
                         }))
        << "cycle " << cycle;
    backend.unplug(remote);
    ASSERT_TRUE(wait_for(manager, drained, [&] { return !manager.devices()[0].connected; })) << "cycle " << cycle;
    last = manager.devices()[0].samples;
  }
  manager.stop();
  manager.drain(drained);
  const auto all = manager.devices();
  ASSERT_EQ(all.size(), 1u) << "one controller, one slot, however often it came back";
  EXPECT_EQ(all[0].connections, 100);
  EXPECT_EQ(all[0].site, "rwrist");
  EXPECT_EQ(all[0].dropped, 0);
  EXPECT_EQ(static_cast<std::int64_t>(drained.size()), all[0].samples) << "every sample reached the consumer";
  const auto rec = manager.recordings();
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_EQ(rec[0].captures.size(), 100u) << "a capture per connection";
  ASSERT_EQ(static_cast<std::int64_t>(rec[0].samples.size()), all[0].samples)
      << "every sample read before each unplug is recorded";
  const std::string csv = samples_csv(rec[0].samples, rec[0].gyro);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), all[0].samples + 1);
  for (std::size_t i = 1; i < rec[0].samples.size(); ++i)
    ASSERT_GT(rec[0].samples[i].time_s, rec[0].samples[i - 1].time_s) << "one session clock across connections";
}

// Hands the manager a fake remote the test can still look at once the manager has stopped.
class SharedRemote : public HidTransport {
 public:
  explicit SharedRemote(std::shared_ptr<FakeWiimote> remote) : remote_(std::move(remote)) {}
  bool write(std::span<const std::uint8_t> report) override { return remote_->write(report); }
  HidRead read(std::chrono::milliseconds timeout) override { return remote_->read(timeout); }
  std::optional<std::vector<std::uint8_t>> get_feature(std::uint8_t id) override { return remote_->get_feature(id); }
  double now() const override { return remote_->now(); }

 private:
  std::shared_ptr<FakeWiimote> remote_;
};

TEST(DeviceManager, ARumblePulseReachesTheRemoteAndOtherPadsIgnoreIt) {
  FakeBackend backend(std::chrono::steady_clock::now(), 1.0);
  auto remote = std::make_shared<FakeWiimote>();
  HidDeviceInfo info;
  info.kind = ControllerKind::wii_remote;
  info.bus = HidBus::bluetooth;
  info.serial = "00:19:1d:11:22:33";
  info.path = "fake:remote";
  info.vendor_id = 0x057e;
  info.product_id = 0x0306;
  backend.plug(info, [remote] { return std::make_unique<SharedRemote>(remote); });
  backend.plug(ControllerKind::dualshock4, "1c:66:6d:e2:d4:d2");
  DeviceManager manager(backend, {});
  manager.discover();
  std::vector<DeviceSample> drained;
  const auto streaming = [&] {
    const auto d = manager.devices();
    return d.size() == 2 && d[0].samples > 10 && d[1].samples > 10;
  };
  ASSERT_TRUE(wait_for(manager, drained, streaming));
  manager.rumble(0, 100ms);
  manager.rumble(1, 100ms);   // a DualShock 4: its motor is not driven, nothing happens
  manager.rumble(7, 100ms);   // no such slot
  manager.rumble(-1, 100ms);  // nor this
  const auto samples_before = manager.devices()[0].samples;
  ASSERT_TRUE(wait_for(manager, drained, [&] { return manager.devices()[0].samples > samples_before + 30; }));
  manager.stop();
  ASSERT_EQ(remote->rumble_started().size(), 1u);
  ASSERT_EQ(remote->rumble_stopped().size(), 1u);
  const double length = remote->rumble_stopped()[0] - remote->rumble_started()[0];
  EXPECT_GE(length, 0.1 - 1e-9);
  EXPECT_LE(length, 0.1 + 2 * FakeWiimote::kPeriodS) << "off within a report or two of its end";
}

TEST(DeviceManager, RecordingsReplayBitExactThroughTheSameDriver) {
  for (const auto kind : {ControllerKind::wii_remote, ControllerKind::dualshock4, ControllerKind::pro_controller}) {
    SCOPED_TRACE(controller_id(kind));
    FakeBackend backend(std::chrono::steady_clock::now(), 4.0);
    backend.plug(kind, "aa:bb:cc:dd:ee:ff");
    DeviceManager::Options options;
    options.record = true;
    DeviceManager manager(backend, options);
    manager.discover();
    std::vector<DeviceSample> drained;
    ASSERT_TRUE(wait_for(manager, drained, [&] { return drained.size() > 100; }));
    manager.stop();
    const DeviceRecording rec = manager.recordings().at(0);
    ASSERT_EQ(rec.captures.size(), 1u);
    const std::string text = capture_text(rec.captures[0]);
    const HidCapture back = parse_hid_capture(text, "recorded.hid");
    EXPECT_EQ(back.vendor_id, rec.info.vendor_id);
    EXPECT_EQ(back.product_id, rec.info.product_id);
    EXPECT_EQ(back.bus, HidBus::bluetooth);
    ASSERT_EQ(back.input.size(), rec.captures[0].input.size());
    for (std::size_t i = 0; i < back.input.size(); ++i) ASSERT_EQ(back.input[i].bytes, rec.captures[0].input[i].bytes);
    // Replayed through a fresh driver: the same samples, in the same order, at the recorded times.
    ReplayTransport replay(back);
    const auto driver = make_driver(kind, back.bus, replay);
    ASSERT_EQ(driver->start(1), "");
    EXPECT_TRUE(driver->calibrated()) << driver->calibration_problem();
    std::vector<ImuSample> replayed;
    while (auto s = driver->next(100ms)) replayed.push_back(*s);
    ASSERT_EQ(replayed.size(), rec.samples.size());
    for (std::size_t i = 0; i < replayed.size(); ++i) {
      ASSERT_EQ(replayed[i].acc_raw, rec.samples[i].acc_raw) << i;
      ASSERT_EQ(replayed[i].acc_g, rec.samples[i].acc_g) << i;
      ASSERT_NEAR(replayed[i].time_s - replayed[0].time_s, rec.samples[i].time_s - rec.samples[0].time_s, 2e-6) << i;
    }
  }
}

TEST(DeviceManager, AControllerThatCannotBeOpenedIsReportedAndTriedAgain) {
  FakeBackend backend;
  backend.plug(ControllerKind::dualsense, "4c:b9:9b:12:13:b2", HidBus::usb);
  backend.refuse_opens(true);
  DeviceManager manager(backend, {});
  manager.discover();
  const auto events = manager.events();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, DeviceEvent::Kind::failed);
  EXPECT_NE(events[0].text.find("permission denied"), std::string::npos) << events[0].text;
  backend.refuse_opens(false);
  manager.discover();
  std::vector<DeviceSample> drained;
  EXPECT_TRUE(wait_for(manager, drained, [&] { return !drained.empty(); }));
  EXPECT_EQ(backend.opens(), 1);
}

}  // namespace
}  // namespace mg
