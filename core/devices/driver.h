#pragma once
// A controller driver: brings a controller up over a transport (its init exchange, calibration
// and quirks), then yields its motion samples one at a time, calibrated and in the device frame
// (core/devices/imu_sample.h). Drivers: Wii Remote (wiimote_driver.h), DualShock 4 / DualSense
// and Joy-Con / Pro Controller (here). None of them sleeps: all waiting is the transport's read.
#include <chrono>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "core/devices/controllers.h"
#include "core/devices/imu_sample.h"
#include "core/devices/motion_decoder.h"
#include "core/devices/transport.h"

namespace mg {

class ControllerDriver {
 public:
  virtual ~ControllerDriver() = default;
  /// Brings the controller up as player `player` (1-4). Empty when it streams, else why not.
  /// A controller whose calibration cannot be read or is impossible still starts, on nominal
  /// values: calibrated() false and calibration_problem() says why.
  virtual std::string start(int player) = 0;
  /// The next sample, reading at most `timeout` in all; nullopt on timeout or once the device is gone.
  virtual std::optional<ImuSample> next(std::chrono::milliseconds timeout) = 0;
  virtual bool calibrated() const = 0;
  virtual std::string calibration_problem() const = 0;
  virtual bool gone() const = 0;
  /// Battery in percent, or -1 before the controller said.
  virtual int battery_percent() const = 0;
  /// Input reports read that carried no motion data or failed their CRC.
  virtual int reports_ignored() const = 0;
  /// Runs the rumble motor for `duration` (a pulse that tells the performer which controller is
  /// which); next() stops it once the time is up. False when this driver does not drive the
  /// controller's motor (today only the Wii Remote's is driven) or the device is gone.
  virtual bool rumble_pulse(std::chrono::milliseconds /*duration*/) { return false; }
};

/// The driver for `kind` over `bus`, talking through `transport` (which must outlive it).
std::unique_ptr<ControllerDriver> make_driver(ControllerKind kind, HidBus bus, HidTransport& transport);

/// The part the Sony and Switch drivers share: a decoder, the samples of the last report not yet
/// handed out, and the stream loop.
class DecodingDriver : public ControllerDriver {
 public:
  DecodingDriver(HidTransport& t, std::unique_ptr<MotionDecoder> decoder) : t_(t), decoder_(std::move(decoder)) {}
  std::optional<ImuSample> next(std::chrono::milliseconds timeout) override;
  bool calibrated() const override { return decoder_->calibrated(); }
  std::string calibration_problem() const override { return decoder_->calibration_problem(); }
  bool gone() const override { return gone_; }
  int battery_percent() const override { return decoder_->battery_percent(); }
  int reports_ignored() const override { return ignored_; }
  int crc_failures() const { return decoder_->crc_failures(); }

 protected:
  /// Reads until a report passes `accept` or the budget is spent; nullopt then (gone() if gone).
  /// Motion reports met on the way are decoded and queued.
  template <typename Accept>
  std::optional<HidRead> await(std::chrono::milliseconds budget, Accept accept);
  /// Decodes a stream report, queueing its samples; false when it carried none.
  bool take(const HidRead& r);

  HidTransport& t_;
  std::unique_ptr<MotionDecoder> decoder_;
  std::deque<ImuSample> pending_;
  bool gone_ = false;
  int ignored_ = 0;
};

/// DualShock 4 and DualSense, USB and Bluetooth: reads the calibration feature report (which over
/// Bluetooth is also what makes the pad send its full reports, 0x11 / 0x31), then waits for the
/// first motion report. Bluetooth reports whose CRC fails are dropped and counted.
class SonyDriver : public DecodingDriver {
 public:
  SonyDriver(ControllerKind kind, HidBus bus, HidTransport& t);
  std::string start(int player) override;

 private:
  ControllerKind kind_;
  HidBus bus_;
};

/// Joy-Con (L), Joy-Con (R) and the Pro Controller: reads the factory and the user IMU
/// calibration from SPI flash, turns the IMU on, selects the full report 0x30 (three IMU samples
/// every 15 ms) and lights the player LED. Each subcommand waits for its ack and is sent again,
/// up to kAttempts times in all, when none comes.
class SwitchDriver : public DecodingDriver {
 public:
  SwitchDriver(ControllerKind kind, HidTransport& t);
  std::string start(int player) override;
  static constexpr int kAttempts = 3;
  static constexpr std::chrono::milliseconds kAckTimeout{100};
  int retries() const { return retries_; }

 private:
  /// Sends a subcommand until it is acked; the ack's report, or nullopt.
  std::optional<std::vector<std::uint8_t>> command(std::uint8_t id, std::span<const std::uint8_t> args);
  std::optional<std::vector<std::uint8_t>> command(std::vector<std::uint8_t> report, std::uint8_t id);
  std::uint8_t counter_ = 0;
  int retries_ = 0;
};

}  // namespace mg
