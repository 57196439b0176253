#include "core/devices/recording.h"

#include <cctype>

#include <fmt/format.h>

namespace mg {

RecordingTransport::RecordingTransport(HidTransport& inner, const HidDeviceInfo& device) : inner_(inner) {
  capture_.name = device.product.empty() ? std::string(controller_name(device.kind)) : device.product;
  capture_.vendor_id = device.vendor_id;
  capture_.product_id = device.product_id;
  capture_.bus = device.bus;
}

HidRead RecordingTransport::read(std::chrono::milliseconds timeout) {
  HidRead r = inner_.read(timeout);
  if (r.status == HidRead::Status::report && !r.bytes.empty()) {
    const std::lock_guard lock(mutex_);
    capture_.input.push_back({r.time_s, r.bytes, 0, "stream"});
  }
  return r;
}

std::optional<std::vector<std::uint8_t>> RecordingTransport::get_feature(std::uint8_t id) {
  auto f = inner_.get_feature(id);
  if (f && !f->empty()) {
    const std::lock_guard lock(mutex_);
    capture_.feature.push_back({inner_.now(), *f, 0, "feature"});
  }
  return f;
}

HidCapture RecordingTransport::snapshot() const {
  const std::lock_guard lock(mutex_);
  return capture_;
}

std::string capture_text(const HidCapture& c) {
  std::string out =
      fmt::format("# Motion Graph Studio controller capture (hid-recorder lines; feature replies below)\n");
  out += fmt::format("N: {}\n", c.name.empty() ? "unknown" : c.name);
  out += fmt::format("I: {:x} {:04x} {:04x}\n",
                     c.bus == HidBus::usb         ? 3
                     : c.bus == HidBus::bluetooth ? 5
                                                  : 0,
                     c.vendor_id, c.product_id);
  if (!c.descriptor.empty()) {
    out += fmt::format("R: {}", c.descriptor.size());
    for (std::uint8_t b : c.descriptor) out += fmt::format(" {:02x}", b);
    out += '\n';
  }
  if (!c.feature.empty()) {
    out += "# section: feature\n";
    for (const HidReport& r : c.feature) {
      for (std::uint8_t b : r.bytes) out += fmt::format("{:02x}", b);
      out += '\n';
    }
    out += "# section: stream\n";
  }
  for (const HidReport& r : c.input) {
    const double t = r.time_s.value_or(0);
    out += fmt::format("E: {:.6f} {}", t, r.bytes.size());
    for (std::uint8_t b : r.bytes) out += fmt::format(" {:02x}", b);
    out += '\n';
  }
  return out;
}

std::string samples_csv(const std::vector<ImuSample>& samples, bool gyro) {
  std::string out =
      gyro ? "time_s,acc_x_g,acc_y_g,acc_z_g,gyro_x_dps,gyro_y_dps,gyro_z_dps\n" : "time_s,acc_x_g,acc_y_g,acc_z_g\n";
  for (const ImuSample& s : samples) {
    // + 0.0 turns a negative zero into a zero: "-0.000000" reads oddly in a file people open.
    const Eigen::Vector3d a = s.acc_g + Eigen::Vector3d::Zero();
    out += fmt::format("{:.6f},{:.6f},{:.6f},{:.6f}", s.time_s, a.x() + 0.0, a.y() + 0.0, a.z() + 0.0);
    if (gyro) {
      const Eigen::Vector3d g = s.gyro_dps.value_or(Eigen::Vector3d::Zero()) + Eigen::Vector3d::Zero();
      out += fmt::format(",{:.5f},{:.5f},{:.5f}", g.x() + 0.0, g.y() + 0.0, g.z() + 0.0);
    }
    out += '\n';
  }
  return out;
}

namespace {
// A file name part from an identity (a Bluetooth address, a path): letters, digits, '-'.
std::string file_part(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const char k = std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
    if (k != '-' || out.empty() || out.back() != '-') out += k;  // one '-' for a run of others
    if (out.size() == 60) break;
  }
  return out;
}
}  // namespace

std::vector<std::pair<std::filesystem::path, std::string>> recording_files(const std::filesystem::path& dir,
                                                                           const DeviceRecording& r) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  if (r.captures.empty()) return files;
  const std::string base = fmt::format("{}-{}", controller_id(r.info.kind), file_part(r.identity));
  for (std::size_t c = 0; c < r.captures.size(); ++c)
    files.emplace_back(dir / (r.captures.size() == 1 ? base + ".hid" : fmt::format("{}-{}.hid", base, c + 1)),
                       capture_text(r.captures[c]));
  files.emplace_back(dir / (base + ".accel.csv"), samples_csv(r.samples, r.gyro));
  return files;
}

}  // namespace mg
