#pragma once
// The device manager: finds controllers as they come and go, runs one reader thread per device
// (its driver over its transport, reads with a bounded timeout), and hands their samples to one
// consumer through a lock-free single-producer/single-consumer ring per device. Status changes
// (connected, disconnected, a failed start, battery) go through a small locked queue: they are
// rare, samples are not. Each controller has a stable identity (its serial: the Bluetooth
// address for a paired pad; its path when it has none), so a replugged controller gets its slot,
// its sensor site and its recording back.
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/devices/controllers.h"
#include "core/devices/imu_sample.h"
#include "core/devices/spsc_ring.h"
#include "core/devices/transport.h"

namespace mg {

/// Where devices come from: hidapi (HidapiBackend) or scripted fakes (FakeBackend).
class DeviceBackend {
 public:
  virtual ~DeviceBackend() = default;
  /// The supported controllers present now.
  virtual std::vector<HidDeviceInfo> enumerate() = 0;
  /// Opens one; throws InvalidArgument (naming the device and why) when it cannot.
  virtual std::unique_ptr<HidTransport> open(const HidDeviceInfo& device) = 0;
};

/// The stable identity of a controller: its serial when it reports one, else its path.
std::string device_identity(const HidDeviceInfo& device);

struct DeviceSample {
  int device = 0;  ///< the manager's slot, stable per identity
  ImuSample sample;
};

struct DeviceEvent {
  enum class Kind { connected, disconnected, failed, battery };
  Kind kind = Kind::connected;
  int device = 0;
  std::string identity;
  std::string text;  ///< what to tell the user ("DualShock 4 1c:66:...: connected, calibrated")
};

/// A snapshot of one device slot.
struct DeviceStatus {
  int device = 0;
  std::string identity, site;
  HidDeviceInfo info;
  bool connected = false;
  int battery_percent = -1;
  double rate_hz = 0;                     ///< samples per second over the last second
  std::int64_t samples = 0, dropped = 0;  ///< read, and refused by a full ring
  int connections = 0;                    ///< times it came up
  bool calibrated = false;
};

/// What a recording session kept of one device: a capture per connection and every sample read.
struct DeviceRecording {
  std::string identity;
  HidDeviceInfo info;
  bool gyro = false;
  std::vector<HidCapture> captures;
  std::vector<ImuSample> samples;
};

class DeviceManager {
 public:
  struct Options {
    std::chrono::milliseconds discovery_period{500};
    std::chrono::milliseconds read_timeout{100};
    std::size_t ring_capacity = 8192;  ///< samples per device (about 30 s of a 250 Hz pad)
    bool record = false;               ///< keep captures and samples (recordings())
  };
  static constexpr int kMaxDevices = 16;

  DeviceManager(DeviceBackend& backend, Options options);
  ~DeviceManager();
  DeviceManager(const DeviceManager&) = delete;
  DeviceManager& operator=(const DeviceManager&) = delete;

  /// Starts discovery (at once, then every discovery_period) on its own thread.
  void start();
  /// Stops discovery and every reader, closing the devices. Idempotent.
  void stop();
  /// Runs one discovery pass now, on the caller's thread (tests; the thread does the same).
  void discover();

  /// The sensor site of the controller `identity`, kept across replugs.
  void assign(const std::string& identity, const std::string& site);

  /// Asks the controller in slot `device` for a rumble pulse of `duration` (so the performer
  /// knows which controller is which); its reader starts it before its next read. Controllers
  /// whose driver drives no motor (ControllerDriver::rumble_pulse) ignore it. At most 5 s.
  void rumble(int device, std::chrono::milliseconds duration);

  /// Consumer side (one thread): appends every waiting sample, per device in arrival order.
  std::size_t drain(std::vector<DeviceSample>& out);
  /// Status changes since the last call.
  std::vector<DeviceEvent> events();
  std::vector<DeviceStatus> devices() const;
  /// With Options::record: what each device sent so far (complete for devices that are gone).
  std::vector<DeviceRecording> recordings() const;

 private:
  struct Slot;
  void reader(Slot& slot, std::unique_ptr<HidTransport> transport, int player);
  void post(DeviceEvent e);
  void discovery_loop();

  DeviceBackend& backend_;
  Options options_;
  std::array<std::unique_ptr<Slot>, kMaxDevices> slots_;
  std::atomic<int> count_{0};
  mutable std::mutex mutex_;  // slot metadata (site, recordings), events, and discovery itself
  std::deque<DeviceEvent> events_;
  std::map<std::string, std::string> sites_;  // identity -> sensor site
  std::condition_variable wake_;
  std::thread discovery_;
  std::atomic<bool> running_{false};
  std::mutex discover_mutex_;
};

}  // namespace mg
