#include "core/devices/sony.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace mg::sony {
namespace {

std::int16_t i16(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::int16_t>(b[at] | (b[at + 1] << 8));
}
std::uint32_t u32(std::span<const std::uint8_t> b, std::size_t at) {
  return static_cast<std::uint32_t>(b[at]) | static_cast<std::uint32_t>(b[at + 1]) << 8 |
         static_cast<std::uint32_t>(b[at + 2]) << 16 | static_cast<std::uint32_t>(b[at + 3]) << 24;
}
Eigen::Vector3i vec3(std::span<const std::uint8_t> b, std::size_t at) {
  return {i16(b, at), i16(b, at + 2), i16(b, at + 4)};
}

// Where the fields of a motion report start, relative to byte 0.
struct Layout {
  std::size_t buttons, timestamp, gyro, battery;
  bool bluetooth, timestamp32;
};
std::optional<Layout> layout_of(Model model, std::span<const std::uint8_t> r) {
  if (r.empty()) return std::nullopt;
  if (model == Model::dualshock4) {
    if (r[0] == kUsbReport && r.size() >= 31) return Layout{5, 10, 13, 30, false, false};
    if (r[0] == kDs4BtReport && r.size() >= kBtInputBytes) return Layout{7, 12, 15, 32, true, false};
  } else {
    if (r[0] == kUsbReport && r.size() >= 54) return Layout{8, 28, 16, 53, false, true};
    if (r[0] == kDualSenseBtReport && r.size() >= kBtInputBytes) return Layout{9, 29, 17, 54, true, true};
  }
  return std::nullopt;
}

}  // namespace

std::uint8_t calibration_report_id(Model model, HidBus bus) {
  if (model == Model::dualsense) return kDualSenseCalibration;
  return bus == HidBus::bluetooth ? kBtCalibration : kDs4UsbCalibration;
}

std::uint32_t bt_crc(std::uint8_t seed, std::span<const std::uint8_t> bytes) {
  uLong crc = crc32(0L, &seed, 1);
  crc = crc32(crc, bytes.data(), static_cast<uInt>(bytes.size()));
  return static_cast<std::uint32_t>(crc);
}

bool bt_crc_ok(std::uint8_t seed, std::span<const std::uint8_t> report, std::size_t size) {
  if (report.size() < size || size < 5) return false;
  return bt_crc(seed, report.first(size - 4)) == u32(report, size - 4);
}

void set_bt_crc(std::uint8_t seed, std::vector<std::uint8_t>& report, std::size_t size) {
  if (report.size() < size) report.resize(size);
  const std::uint32_t crc = bt_crc(seed, std::span<const std::uint8_t>(report).first(size - 4));
  for (int i = 0; i < 4; ++i) report[size - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

std::optional<MotionReport> parse_motion(Model model, std::span<const std::uint8_t> r) {
  const auto l = layout_of(model, r);
  if (!l) return std::nullopt;
  MotionReport m;
  m.gyro = vec3(r, l->gyro);
  m.accel = vec3(r, l->gyro + 6);
  m.timestamp =
      l->timestamp32 ? u32(r, l->timestamp) : static_cast<std::uint32_t>(r[l->timestamp] | r[l->timestamp + 1] << 8);
  m.buttons = static_cast<std::uint32_t>(r[l->buttons]) | static_cast<std::uint32_t>(r[l->buttons + 1]) << 8 |
              static_cast<std::uint32_t>(r[l->buttons + 2] & (model == Model::dualshock4 ? 0x03 : 0xFF)) << 16;
  m.battery = r[l->battery];
  if (l->bluetooth) m.crc_ok = bt_crc_ok(kInputSeed, r, kBtInputBytes);
  return m;
}

double tick_seconds(Model model) { return model == Model::dualshock4 ? 16.0 / 3.0 * 1e-6 : 1.0 / 3.0 * 1e-6; }
int tick_bits(Model model) { return model == Model::dualshock4 ? 16 : 32; }

int battery_percent(std::uint8_t status) { return std::min(100, (status & 0x0F) * 10 + 5); }

Eigen::Vector3d Calibration::gyro_dps(const Eigen::Vector3i& raw) const {
  return (raw - gyro_bias).cast<double>().cwiseQuotient(gyro_counts_per_dps);
}

Eigen::Vector3d Calibration::acc_g(const Eigen::Vector3i& raw) const {
  return (raw.cast<double>() - acc_bias).cwiseQuotient(acc_counts_per_g);
}

Calibration parse_calibration(Model model, HidBus bus, std::span<const std::uint8_t> f) {
  Calibration nominal;
  const auto refuse = [&](std::string why) {
    nominal.problem = std::move(why);
    return nominal;
  };
  const std::uint8_t id = calibration_report_id(model, bus);
  const bool ds4_bt_layout = model == Model::dualshock4 && bus == HidBus::bluetooth;
  if (f.empty() || (f[0] != id && !(ds4_bt_layout && f[0] == kDs4UsbCalibration)))
    return refuse(fmt::format("no calibration feature report 0x{:02x}", id));
  if (f.size() < 35)
    return refuse(fmt::format("calibration report 0x{:02x} of {} bytes (35 or more expected)", f[0], f.size()));
  if (bus == HidBus::bluetooth && f[0] == kBtCalibration && !bt_crc_ok(kFeatureSeed, f, kCalibrationBytes))
    return refuse("calibration report 0x05 fails its CRC");

  Calibration c;
  c.gyro_bias = vec3(f, 1);
  Eigen::Vector3i plus, minus;
  if (ds4_bt_layout) {
    plus = vec3(f, 7);
    minus = vec3(f, 13);
  } else {
    plus = {i16(f, 7), i16(f, 11), i16(f, 15)};
    minus = {i16(f, 9), i16(f, 13), i16(f, 17)};
  }
  const int speed = i16(f, 19) + i16(f, 21);
  std::string problem;
  for (int a = 0; a < 3; ++a) {
    const int span = plus[a] - minus[a];
    const double per_dps = speed > 0 ? static_cast<double>(span) / speed : 0;
    // A real gyro reads about 16.4 counts per deg/s (+/-2000 deg/s); allow half to twice that.
    if ((!(per_dps >= 8 && per_dps <= 33) || std::abs(c.gyro_bias[a]) > 2048) && problem.empty())
      problem = fmt::format("gyro axis {}: plus {} minus {} speed {} bias {} are not a real calibration", a, plus[a],
                            minus[a], speed, c.gyro_bias[a]);
    c.gyro_counts_per_dps[a] = per_dps;
    const int ap = i16(f, 23 + 4 * a), am = i16(f, 25 + 4 * a);
    const int range = ap - am;  // counts between +1 g and -1 g: about 16384
    if ((range < 8192 || range > 32768) && problem.empty())
      problem = fmt::format("accelerometer axis {}: plus {} minus {} are not a real calibration", a, ap, am);
    const int bias = ap - range / 2;  // integer halving, as the drivers do
    c.acc_bias[a] = bias;
    c.acc_counts_per_g[a] = range / 2.0;
  }
  if (!problem.empty()) return refuse(problem);
  c.calibrated = true;
  return c;
}

}  // namespace mg::sony
