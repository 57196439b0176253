#include "core/devices/device_manager.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/devices/driver.h"
#include "core/devices/recording.h"

namespace mg {

std::string device_identity(const HidDeviceInfo& d) { return d.serial.empty() ? d.path : d.serial; }

struct DeviceManager::Slot {
  explicit Slot(std::size_t capacity) : ring(capacity) {}
  SpscRing<ImuSample> ring;
  std::string identity;
  HidDeviceInfo info;
  std::thread thread;
  std::atomic<bool> connected{false}, stop{false};
  std::atomic<int> battery{-1};
  std::atomic<std::int64_t> samples{0}, dropped{0};
  std::atomic<double> rate{0};
  std::atomic<bool> calibrated{false};
  std::atomic<int> rumble_ms{0};  // a pulse asked for, not yet started
  int connections = 0;            // under the manager's mutex
  DeviceRecording recording;      // under the manager's mutex
};

DeviceManager::DeviceManager(DeviceBackend& backend, Options options) : backend_(backend), options_(options) {}

DeviceManager::~DeviceManager() { stop(); }

void DeviceManager::start() {
  if (running_.exchange(true)) return;
  discovery_ = std::thread([this] { discovery_loop(); });
}

void DeviceManager::stop() {
  {
    const std::lock_guard lock(mutex_);
    running_ = false;
  }
  wake_.notify_all();
  if (discovery_.joinable()) discovery_.join();
  const int n = count_.load(std::memory_order_acquire);
  for (int i = 0; i < n; ++i) {
    Slot& s = *slots_[static_cast<std::size_t>(i)];
    s.stop = true;
    if (s.thread.joinable()) s.thread.join();
  }
}

void DeviceManager::discovery_loop() {
  std::unique_lock lock(mutex_);
  while (running_) {
    lock.unlock();
    discover();
    lock.lock();
    wake_.wait_for(lock, options_.discovery_period, [this] { return !running_; });
  }
}

void DeviceManager::post(DeviceEvent e) {
  const std::lock_guard lock(mutex_);
  events_.push_back(std::move(e));
  if (events_.size() > 1000) events_.pop_front();  // nobody is listening: keep the latest
}

void DeviceManager::discover() {
  const std::lock_guard discovering(discover_mutex_);
  std::vector<HidDeviceInfo> found;
  try {
    found = backend_.enumerate();
  } catch (const std::exception& e) {
    post({DeviceEvent::Kind::failed, -1, "", fmt::format("looking for controllers failed: {}", e.what())});
    return;
  }
  for (const HidDeviceInfo& info : found) {
    const std::string identity = device_identity(info);
    int n = count_.load(std::memory_order_acquire);
    Slot* slot = nullptr;
    int index = -1;
    for (int i = 0; i < n; ++i)
      if (slots_[static_cast<std::size_t>(i)]->identity == identity) {
        slot = slots_[static_cast<std::size_t>(i)].get();
        index = i;
      }
    if (slot && slot->connected) continue;
    if (!slot) {
      if (n == kMaxDevices) continue;
      slots_[static_cast<std::size_t>(n)] = std::make_unique<Slot>(options_.ring_capacity);
      slot = slots_[static_cast<std::size_t>(n)].get();
      slot->identity = identity;
      {
        const std::lock_guard lock(mutex_);
        slot->recording.identity = identity;
      }
      index = n;
      count_.store(n + 1, std::memory_order_release);
    }
    if (slot->thread.joinable()) slot->thread.join();  // the last connection's reader has ended
    std::unique_ptr<HidTransport> transport;
    try {
      transport = backend_.open(info);
    } catch (const std::exception& e) {
      post({DeviceEvent::Kind::failed, index, identity, e.what()});
      continue;
    }
    {
      const std::lock_guard lock(mutex_);
      slot->info = info;
    }
    slot->stop = false;
    slot->connected = true;
    slot->thread = std::thread([this, slot, index, t = std::move(transport)]() mutable {
      reader(*slot, std::move(t), std::min(index + 1, 4));
    });
  }
}

void DeviceManager::reader(Slot& slot, std::unique_ptr<HidTransport> transport, int player) {
  const std::string name = fmt::format("{} {}", controller_name(slot.info.kind), slot.identity);
  std::unique_ptr<RecordingTransport> recorder;
  HidTransport* t = transport.get();
  if (options_.record) {
    recorder = std::make_unique<RecordingTransport>(*transport, slot.info);
    t = recorder.get();
  }
  const auto driver = make_driver(slot.info.kind, slot.info.bus, *t);
  const std::string problem = driver->start(player);
  const auto finish = [&](DeviceEvent e) {
    if (recorder) {
      const std::lock_guard lock(mutex_);
      slot.recording.info = slot.info;
      slot.recording.captures.push_back(recorder->snapshot());
    }
    slot.connected = false;
    post(std::move(e));
  };
  if (!problem.empty()) {
    finish({DeviceEvent::Kind::failed, -1, slot.identity, fmt::format("{}: {}", name, problem)});
    return;
  }
  slot.calibrated = driver->calibrated();
  {
    const std::lock_guard lock(mutex_);
    ++slot.connections;
  }
  post({DeviceEvent::Kind::connected, player - 1, slot.identity,
        fmt::format(
            "{}: connected{}", name,
            driver->calibrated() ? ", calibrated" : ", nominal calibration (" + driver->calibration_problem() + ")")});
  std::deque<double> last_second;
  int battery = -1;
  const auto deliver = [&](const ImuSample& sample) {
    if (!slot.ring.push(sample)) ++slot.dropped;
    ++slot.samples;
    if (recorder) {
      const std::lock_guard lock(mutex_);
      slot.recording.samples.push_back(sample);
    }
    last_second.push_back(sample.time_s);
    while (!last_second.empty() && last_second.front() < sample.time_s - 1.0) last_second.pop_front();
    slot.rate = static_cast<double>(last_second.size());
    if (driver->battery_percent() != battery) {
      battery = driver->battery_percent();
      slot.battery = battery;
      post({DeviceEvent::Kind::battery, player - 1, slot.identity, fmt::format("{}: battery {} %", name, battery)});
    }
  };
  while (!slot.stop && !driver->gone()) {
    if (const int ms = slot.rumble_ms.exchange(0); ms > 0) driver->rumble_pulse(std::chrono::milliseconds(ms));
    if (const auto s = driver->next(options_.read_timeout)) deliver(*s);
  }
  // Samples of the last report read that the driver still holds (a Joy-Con's three): the
  // recording has the report, so the samples go too.
  while (const auto s = driver->next(std::chrono::milliseconds(0))) deliver(*s);
  if (recorder) {
    const std::lock_guard lock(mutex_);
    if (!slot.recording.samples.empty() && slot.recording.samples.back().gyro_dps) slot.recording.gyro = true;
  }
  finish({DeviceEvent::Kind::disconnected, player - 1, slot.identity,
          fmt::format("{}: {}", name, slot.stop ? "closed" : "disconnected")});
}

void DeviceManager::assign(const std::string& identity, const std::string& site) {
  const std::lock_guard lock(mutex_);
  sites_[identity] = site;
}

void DeviceManager::rumble(int device, std::chrono::milliseconds duration) {
  if (device < 0 || device >= count_.load(std::memory_order_acquire)) return;
  const auto ms = std::clamp<long long>(duration.count(), 1, 5000);
  slots_[static_cast<std::size_t>(device)]->rumble_ms = static_cast<int>(ms);
}

std::size_t DeviceManager::drain(std::vector<DeviceSample>& out) {
  std::size_t taken = 0;
  const int n = count_.load(std::memory_order_acquire);
  for (int i = 0; i < n; ++i)
    while (auto s = slots_[static_cast<std::size_t>(i)]->ring.pop()) {
      out.push_back({i, std::move(*s)});
      ++taken;
    }
  return taken;
}

std::vector<DeviceEvent> DeviceManager::events() {
  const std::lock_guard lock(mutex_);
  std::vector<DeviceEvent> out(events_.begin(), events_.end());
  events_.clear();
  return out;
}

std::vector<DeviceStatus> DeviceManager::devices() const {
  std::vector<DeviceStatus> out;
  const std::lock_guard lock(mutex_);
  const int n = count_.load(std::memory_order_acquire);
  for (int i = 0; i < n; ++i) {
    const Slot& s = *slots_[static_cast<std::size_t>(i)];
    DeviceStatus d;
    d.device = i;
    d.identity = s.identity;
    const auto site = sites_.find(s.identity);
    d.site = site == sites_.end() ? "" : site->second;
    d.info = s.info;
    d.connected = s.connected;
    d.battery_percent = s.battery;
    d.rate_hz = s.rate;
    d.samples = s.samples;
    d.dropped = s.dropped;
    d.connections = s.connections;
    d.calibrated = s.calibrated;
    out.push_back(d);
  }
  return out;
}

std::vector<DeviceRecording> DeviceManager::recordings() const {
  std::vector<DeviceRecording> out;
  const std::lock_guard lock(mutex_);
  const int n = count_.load(std::memory_order_acquire);
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out.push_back(slots_[static_cast<std::size_t>(i)]->recording);
  return out;
}

}  // namespace mg
