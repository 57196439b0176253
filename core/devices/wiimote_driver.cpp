#include "core/devices/wiimote_driver.h"

#include <algorithm>
#include <cmath>

namespace mg {

using std::chrono::milliseconds;

std::optional<std::vector<std::uint8_t>> WiimoteDriver::await(std::uint8_t id, std::optional<std::uint16_t> address,
                                                              milliseconds timeout) {
  const Deadline deadline(t_, timeout);
  while (!deadline.passed()) {
    HidRead r = t_.read(deadline.left());
    if (r.status == HidRead::Status::gone) {
      gone_ = true;
      return std::nullopt;
    }
    if (r.status == HidRead::Status::timeout) continue;
    if (r.bytes.front() == wiimote::kStatus && id != wiimote::kStatus) {
      if (const auto s = wiimote::parse_status(r.bytes)) on_status(*s);
      continue;
    }
    if (r.bytes.front() != id) continue;  // stream reports while waiting
    if (address) {
      const auto reply = wiimote::parse_read_reply(r.bytes);
      if (!reply || reply->address != *address) continue;
    }
    return std::move(r.bytes);
  }
  return std::nullopt;
}

std::optional<wiimote::Calibration> WiimoteDriver::read_block(std::uint32_t address) {
  for (int attempt = 0; attempt < 2 && !gone_; ++attempt) {  // once more if the reply got lost
    if (!t_.write(wiimote::read_eeprom(address, wiimote::kCalibrationBytes, rumble_))) {
      gone_ = true;
      return std::nullopt;
    }
    const auto bytes = await(wiimote::kReadReply, static_cast<std::uint16_t>(address), milliseconds(500));
    if (!bytes) continue;
    const auto reply = wiimote::parse_read_reply(*bytes);
    if (!reply || reply->error != 0) return std::nullopt;
    return wiimote::parse_calibration(reply->data);
  }
  return std::nullopt;
}

void WiimoteDriver::on_status(const wiimote::Status& s) {
  battery_ = s.battery;
  battery_known_ = true;
  extension_ = s.extension;
}

std::string WiimoteDriver::start(int player) {
  if (!t_.write(wiimote::status_request(rumble_))) return "the remote is gone";
  const auto status = await(wiimote::kStatus, std::nullopt, milliseconds(1000));
  if (!status) return gone_ ? "the remote is gone" : "no status reply within 1 s: not a Wii Remote, or asleep";
  on_status(*wiimote::parse_status(*status));
  if (auto c = read_block(wiimote::kCalibrationAddress)) {
    calibration_ = *c;
    calibrated_ = true;
  } else if (auto b = read_block(wiimote::kCalibrationBackupAddress)) {
    calibration_ = *b;
    calibrated_ = true;
  }
  if (gone_) return "the remote is gone";
  if (!t_.write(wiimote::player_leds(player, rumble_)) ||
      !t_.write(wiimote::report_mode(wiimote::kButtonsAccel, true, rumble_)))
    return "the remote is gone";
  return {};
}

bool WiimoteDriver::rumble_pulse(milliseconds duration) {
  if (gone_) return false;
  if (!t_.write(wiimote::rumble(true))) {
    gone_ = true;
    return false;
  }
  rumble_ = true;
  rumble_off_s_ = t_.now() + static_cast<double>(duration.count()) / 1000.0;
  return true;
}

bool WiimoteDriver::end_rumble_if_due() {
  if (!rumble_ || t_.now() < rumble_off_s_) return true;
  rumble_ = false;
  if (t_.write(wiimote::rumble(false))) return true;
  gone_ = true;
  return false;
}

std::optional<ImuSample> WiimoteDriver::next(milliseconds timeout) {
  const Deadline deadline(t_, timeout);
  while (!gone_) {
    if (!end_rumble_if_due()) break;
    if (deadline.passed()) return std::nullopt;
    milliseconds budget = deadline.left();
    if (rumble_)  // wake in time to end the pulse
      budget = std::min(budget, milliseconds(std::max<long long>(
                                    1, static_cast<long long>(std::ceil((rumble_off_s_ - t_.now()) * 1000)))));
    HidRead r = t_.read(budget);
    if (r.status == HidRead::Status::gone) {
      gone_ = true;
      break;
    }
    if (r.status == HidRead::Status::timeout) continue;
    if (const auto s = wiimote::parse_status(r.bytes)) {
      on_status(*s);
      // The remote now reports buttons only: ask for the accelerometer again.
      ++rearms_;
      if (!t_.write(wiimote::report_mode(wiimote::kButtonsAccel, true, rumble_))) gone_ = true;
      continue;
    }
    const auto core = wiimote::parse_core(r.bytes);
    if (!core || !core->accel) {
      ++ignored_;
      continue;
    }
    ImuSample s;
    s.time_s = r.time_s;
    s.acc_raw = Eigen::Vector3i(core->accel->x, core->accel->y, core->accel->z);
    s.acc_g = wiimote::to_device_frame(calibration_.to_g(*core->accel));
    s.buttons = core->buttons;
    return s;
  }
  return std::nullopt;
}

}  // namespace mg
