#include "core/devices/fake_wiimote.h"

#include <algorithm>
#include <cmath>

namespace mg {

FakeWiimote::FakeWiimote() {
  // WiiBrew's calibration sample in both copies: zero (521, 521, 521), one g (627, 626, 632).
  const std::array<std::uint8_t, 10> block{0x82, 0x82, 0x82, 0x15, 0x9C, 0x9C, 0x9E, 0x38, 0x40, 0x3E};
  poke_eeprom(wiimote::kCalibrationAddress, block);
  poke_eeprom(wiimote::kCalibrationBackupAddress, block);
  motion_ = [](double) { return wiimote::Accel10{521, 521, 632}; };
}

void FakeWiimote::poke_eeprom(std::uint32_t address, std::span<const std::uint8_t> bytes) {
  for (std::size_t i = 0; i < bytes.size() && address + i < eeprom_.size(); ++i) eeprom_[address + i] = bytes[i];
}

std::vector<std::uint8_t> FakeWiimote::status_report() const {
  return {wiimote::kStatus, 0, 0, static_cast<std::uint8_t>(leds_ << 4), 0, 0, battery_};
}

bool FakeWiimote::write(std::span<const std::uint8_t> r) {
  if (!accept_write(r)) return false;
  if (r.empty()) return true;
  if (r.size() >= 2) {  // every output report sets the rumble motor from bit 0 of its byte 1
    const bool on = (r[1] & 0x01) != 0;
    if (on && !rumbling_) rumble_started_.push_back(now_);
    if (!on && rumbling_) rumble_stopped_.push_back(now_);
    rumbling_ = on;
  }
  const double at = now_ + kReplyDelayS;
  switch (r[0]) {
    case 0x12:
      if (r.size() >= 3) {
        continuous_ = (r[1] & 0x04) != 0;
        mode_ = r[2];
        next_stream_ = std::max(next_stream_, at);
      }
      break;
    case 0x15:
      reply_at(at, status_report());
      break;
    case 0x11:
      if (r.size() >= 2) leds_ = static_cast<std::uint8_t>(r[1] >> 4);
      break;
    case 0x17:
      if (r.size() >= 7) {
        const std::uint32_t address = static_cast<std::uint32_t>(r[3] << 8 | r[4]);
        std::size_t size = static_cast<std::size_t>(r[5] << 8 | r[6]);
        std::uint32_t a = address;
        double t = at;
        do {
          std::vector<std::uint8_t> reply(22, 0);
          reply[0] = wiimote::kReadReply;
          reply[4] = static_cast<std::uint8_t>(a >> 8);
          reply[5] = static_cast<std::uint8_t>(a & 0xFF);
          const std::size_t n = std::min<std::size_t>(16, size);
          if (a + n > eeprom_.size() || n == 0) {
            reply[3] = 0x08;  // no such address
            size = 0;
          } else {
            reply[3] = static_cast<std::uint8_t>((n - 1) << 4);
            std::copy_n(eeprom_.begin() + a, n, reply.begin() + 6);
            size -= n;
            a += static_cast<std::uint32_t>(n);
          }
          reply_at(t, std::move(reply));
          t += kReplyDelayS;
        } while (size > 0);
      }
      break;
    default:
      break;
  }
  return true;
}

void FakeWiimote::on_reply_sent(std::vector<std::uint8_t>& bytes) {
  if (bytes.front() != wiimote::kStatus) return;
  bytes = status_report();    // the battery and LEDs of now
  mode_ = wiimote::kButtons;  // what the real remote does after any status report
  continuous_ = false;
}

double FakeWiimote::next_stream_time() const {
  return continuous_ || mode_ != wiimote::kButtons ? next_stream_ : INFINITY;
}

std::vector<std::uint8_t> FakeWiimote::stream_report(double t) {
  next_stream_ = t + kPeriodS;
  if (mode_ != wiimote::kButtonsAccel) return {wiimote::kButtons, 0, 0};
  const wiimote::Accel10 a = motion_(t);
  return {wiimote::kButtonsAccel,
          static_cast<std::uint8_t>((a.x & 3) << 5),
          static_cast<std::uint8_t>((a.y & 2) << 4 | (a.z & 2) << 5),
          static_cast<std::uint8_t>(a.x >> 2),
          static_cast<std::uint8_t>(a.y >> 2),
          static_cast<std::uint8_t>(a.z >> 2)};
}

}  // namespace mg
