#include "core/devices/fake_backend.h"

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/devices/fake_pads.h"
#include "core/devices/fake_wiimote.h"
#include "core/devices/paced_transport.h"

namespace mg {
namespace {

// Owns the fake and its pacing, and reports the device gone once it is unplugged.
class PluggedTransport : public HidTransport {
 public:
  PluggedTransport(std::unique_ptr<HidTransport> fake, std::chrono::steady_clock::time_point opened,
                   std::chrono::steady_clock::time_point session, double speed,
                   std::shared_ptr<std::atomic<bool>> unplugged,
                   std::shared_ptr<std::atomic<std::int64_t>> reports = nullptr)
      : fake_(std::move(fake)),
        paced_(*fake_, opened, speed, session),
        unplugged_(std::move(unplugged)),
        reports_(std::move(reports)) {}
  bool write(std::span<const std::uint8_t> r) override { return !*unplugged_ && paced_.write(r); }
  HidRead read(std::chrono::milliseconds timeout) override {
    if (*unplugged_) return gone();
    HidRead r = paced_.read(timeout);
    if (*unplugged_) return gone();
    if (reports_ && r.status == HidRead::Status::report) ++*reports_;
    return r;
  }
  std::optional<std::vector<std::uint8_t>> get_feature(std::uint8_t id) override {
    if (*unplugged_) return std::nullopt;
    return paced_.get_feature(id);
  }
  double now() const override { return paced_.now(); }

 private:
  HidRead gone() const {
    HidRead r;
    r.status = HidRead::Status::gone;
    r.time_s = paced_.now();
    return r;
  }
  std::unique_ptr<HidTransport> fake_;
  PacedTransport paced_;
  std::shared_ptr<std::atomic<bool>> unplugged_;
  std::shared_ptr<std::atomic<std::int64_t>> reports_;
};

std::uint16_t product_of(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::wii_remote:
      return 0x0306;
    case ControllerKind::wii_remote_plus:
      return 0x0330;
    case ControllerKind::joycon_left:
      return 0x2006;
    case ControllerKind::joycon_right:
      return 0x2007;
    case ControllerKind::pro_controller:
      return 0x2009;
    case ControllerKind::dualshock4:
      return 0x09cc;
    case ControllerKind::dualsense:
      return 0x0ce6;
    case ControllerKind::dualsense_edge:
      return 0x0df2;
  }
  return 0;
}

}  // namespace

void FakeBackend::plug(ControllerKind kind, const std::string& serial, HidBus bus) {
  HidDeviceInfo info;
  info.kind = kind;
  info.bus = bus;
  info.serial = serial;
  info.vendor_id =
      kind == ControllerKind::dualshock4 || kind == ControllerKind::dualsense || kind == ControllerKind::dualsense_edge
          ? 0x054c
          : 0x057e;
  info.product_id = product_of(kind);
  info.path = "fake:" + serial;
  info.product = std::string(controller_name(kind));
  plug(info, [kind, bus]() -> std::unique_ptr<HidTransport> {
    switch (kind) {
      case ControllerKind::wii_remote:
      case ControllerKind::wii_remote_plus:
        return std::make_unique<FakeWiimote>();
      case ControllerKind::dualshock4:
        return std::make_unique<FakeSonyPad>(sony::Model::dualshock4, bus);
      case ControllerKind::dualsense:
      case ControllerKind::dualsense_edge:
        return std::make_unique<FakeSonyPad>(sony::Model::dualsense, bus);
      default:
        return std::make_unique<FakeSwitchPad>(kind);
    }
  });
}

void FakeBackend::plug(const HidDeviceInfo& info, Factory factory) {
  const std::lock_guard lock(mutex_);
  plugged_.push_back({info, std::move(factory), std::make_shared<std::atomic<bool>>(false)});
}

void FakeBackend::unplug(const std::string& serial) {
  const std::lock_guard lock(mutex_);
  for (auto it = plugged_.begin(); it != plugged_.end();)
    if (it->info.serial == serial) {
      *it->unplugged = true;
      it = plugged_.erase(it);
    } else {
      ++it;
    }
}

std::vector<HidDeviceInfo> FakeBackend::enumerate() {
  const std::lock_guard lock(mutex_);
  std::vector<HidDeviceInfo> out;
  for (const auto& p : plugged_) out.push_back(p.info);
  return out;
}

std::unique_ptr<HidTransport> FakeBackend::open(const HidDeviceInfo& device) {
  const std::lock_guard lock(mutex_);
  if (refuse_) throw InvalidArgument(fmt::format("{}: cannot open the device: permission denied", device.path));
  for (const auto& p : plugged_)
    if (p.info.path == device.path) {
      ++opens_;
      // The fake's clock starts now: its virtual time 0 is this moment on the session's clock.
      const auto now = std::chrono::steady_clock::now();
      return std::make_unique<PluggedTransport>(p.factory(), now, origin_, speed_, p.unplugged, reports_);
    }
  throw InvalidArgument(fmt::format("{}: cannot open the device: it is gone", device.path));
}

ReplayBackend::ReplayBackend(const std::vector<std::pair<std::string, HidCapture>>& captures,
                             std::chrono::steady_clock::time_point origin, double speed)
    : origin_(origin), speed_(speed) {
  for (const auto& [path, capture] : captures) {
    const auto kind = controller_kind(capture.vendor_id, capture.product_id);
    if (!kind)
      throw InvalidArgument(fmt::format("{}: vendor {:04x} product {:04x} is not a supported controller", path,
                                        capture.vendor_id, capture.product_id));
    HidDeviceInfo info;
    info.path = path;
    info.serial = path;
    info.vendor_id = capture.vendor_id;
    info.product_id = capture.product_id;
    info.bus = capture.bus;
    info.kind = *kind;
    info.product = capture.name;
    entries_.push_back({info, capture, false});
  }
}

std::vector<HidDeviceInfo> ReplayBackend::enumerate() {
  const std::lock_guard lock(mutex_);
  std::vector<HidDeviceInfo> out;
  for (const auto& e : entries_)
    if (!e.opened) out.push_back(e.info);
  return out;
}

std::unique_ptr<HidTransport> ReplayBackend::open(const HidDeviceInfo& device) {
  const std::lock_guard lock(mutex_);
  for (auto& e : entries_)
    if (e.info.path == device.path && !e.opened) {
      e.opened = true;
      return std::make_unique<PluggedTransport>(std::make_unique<ReplayTransport>(e.capture), origin_, origin_, speed_,
                                                std::make_shared<std::atomic<bool>>(false));
    }
  throw InvalidArgument(fmt::format("{}: cannot open the capture twice", device.path));
}

}  // namespace mg
