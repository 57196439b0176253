#pragma once
// A scripted Wii Remote on a virtual clock, for tests and demonstrations without hardware: it
// answers a status request with 0x20, a memory read with 0x21 replies from its EEPROM (16 bytes
// each), streams 0x31 reports every 10 ms once continuous mode 0x31 is set, and can be told to
// send an unsolicited 0x20 (after which, like the real remote, it streams buttons only until the
// mode is set again), to pad its reads, or to disappear. Reads never sleep: time advances to the
// next report, or by the timeout.
#include <array>
#include <deque>
#include <functional>
#include <optional>

#include "core/devices/transport.h"
#include "core/devices/wiimote.h"

namespace mg {

class FakeWiimote : public HidTransport {
 public:
  FakeWiimote();

  /// The accelerometer counts streamed at time t (default: lying still, face up: +1 g on Z).
  void set_motion(std::function<wiimote::Accel10(double t)> motion) { motion_ = std::move(motion); }
  /// EEPROM bytes from `address` on (the calibration block lives at 0x0016 and 0x0020).
  void poke_eeprom(std::uint32_t address, std::span<const std::uint8_t> bytes);
  void set_battery(std::uint8_t level) { battery_ = level; }
  /// An unsolicited status report at time t (as when an extension is plugged in).
  void send_status_at(double t) { unsolicited_.push_back(t); }
  /// From time t on every read says the device is gone.
  void disconnect_at(double t) { gone_at_ = t; }
  /// Pad every input report with zeros to `bytes` (what hidapi does on Windows).
  void pad_reads_to(std::size_t bytes) { pad_ = bytes; }

  bool write(std::span<const std::uint8_t> report) override;
  HidRead read(std::chrono::milliseconds timeout) override;
  std::optional<std::vector<std::uint8_t>> get_feature(std::uint8_t) override { return std::nullopt; }
  double now() const override { return now_; }

  const std::vector<std::vector<std::uint8_t>>& written() const { return written_; }
  std::uint8_t mode() const { return mode_; }
  std::uint8_t leds() const { return leds_; }

  static constexpr double kPeriodS = 0.01;       ///< the stream's report period
  static constexpr double kReplyDelayS = 0.004;  ///< a reply follows its request by this

 private:
  std::vector<std::uint8_t> status_report() const;
  HidRead deliver(std::vector<std::uint8_t> bytes, double t);

  std::function<wiimote::Accel10(double)> motion_;
  std::array<std::uint8_t, 0x1700> eeprom_{};
  std::deque<std::pair<double, std::vector<std::uint8_t>>> replies_;
  std::vector<double> unsolicited_;
  std::optional<double> gone_at_;
  std::vector<std::vector<std::uint8_t>> written_;
  std::uint8_t mode_ = wiimote::kButtons, leds_ = 0, battery_ = 0xC0;
  bool continuous_ = false;
  double now_ = 0, next_stream_ = 0;
  std::size_t pad_ = 0;
};

}  // namespace mg
