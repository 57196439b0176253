#pragma once
// A scripted Wii Remote on a virtual clock, for tests and demonstrations without hardware: it
// answers a status request with 0x20, a memory read with 0x21 replies from its EEPROM (16 bytes
// each), streams 0x31 reports every 10 ms once continuous mode 0x31 is set, and can be told to
// send an unsolicited 0x20 (after which, like the real remote after any status report, it
// streams buttons only until the mode is set again), to pad its reads, or to disappear.
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "core/devices/scripted_device.h"
#include "core/devices/wiimote.h"

namespace mg {

class FakeWiimote : public ScriptedDevice {
 public:
  FakeWiimote();

  /// The accelerometer counts streamed at time t (default: lying still, face up: +1 g on Z).
  void set_motion(std::function<wiimote::Accel10(double t)> motion) { motion_ = std::move(motion); }
  /// EEPROM bytes from `address` on (the calibration block lives at 0x0016 and 0x0020).
  void poke_eeprom(std::uint32_t address, std::span<const std::uint8_t> bytes);
  void set_battery(std::uint8_t level) { battery_ = level; }
  /// An unsolicited status report at time t (as when an extension is plugged in).
  void send_status_at(double t) { reply_at(t, status_report()); }

  bool write(std::span<const std::uint8_t> report) override;
  std::optional<std::vector<std::uint8_t>> get_feature(std::uint8_t) override { return std::nullopt; }
  std::uint8_t mode() const { return mode_; }
  std::uint8_t leds() const { return leds_; }
  bool rumbling() const { return rumbling_; }
  /// When the motor went on and off (virtual seconds), in order.
  const std::vector<double>& rumble_started() const { return rumble_started_; }
  const std::vector<double>& rumble_stopped() const { return rumble_stopped_; }

  static constexpr double kPeriodS = 0.01;       ///< the stream's report period
  static constexpr double kReplyDelayS = 0.004;  ///< a reply follows its request by this

 private:
  std::vector<std::uint8_t> status_report() const;
  double next_stream_time() const override;
  std::vector<std::uint8_t> stream_report(double t) override;
  void on_reply_sent(std::vector<std::uint8_t>& bytes) override;

  std::function<wiimote::Accel10(double)> motion_;
  std::array<std::uint8_t, 0x1700> eeprom_{};
  std::uint8_t mode_ = wiimote::kButtons, leds_ = 0, battery_ = 0xC0;
  bool continuous_ = false, rumbling_ = false;
  double next_stream_ = 0;
  std::vector<double> rumble_started_, rumble_stopped_;
};

}  // namespace mg
