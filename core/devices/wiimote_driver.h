#pragma once
// The Wii Remote driver: brings a remote up over any transport (status, calibration from the
// EEPROM with its backup, player LEDs, continuous accelerometer reports), then turns its reports
// into samples, re-arming the reporting mode after every status report (after one the remote
// falls back to buttons only). Samples are in the device frame (wiimote::to_device_frame): a
// remote lying face up reads about +1 g on Y.
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/devices/driver.h"
#include "core/devices/imu_sample.h"
#include "core/devices/transport.h"
#include "core/devices/wiimote.h"

namespace mg {

class WiimoteDriver : public ControllerDriver {
 public:
  explicit WiimoteDriver(HidTransport& transport) : t_(transport) {}

  /// Brings the remote up as player `player` (1-4). Returns an empty string when it streams, else
  /// why not ("no status reply within 1 s: not a Wii Remote, or asleep"). A remote whose two
  /// calibration blocks both fail their checksum still starts, on nominal values
  /// (calibrated() false).
  std::string start(int player) override;

  /// The next sample, reading at most `timeout` in all; nullopt on timeout or when the remote is
  /// gone (gone() then). Status reports met on the way update battery() and re-arm the mode.
  std::optional<ImuSample> next(std::chrono::milliseconds timeout) override;

  bool calibrated() const override { return calibrated_; }
  std::string calibration_problem() const override {
    return calibrated_ ? "" : "both EEPROM calibration blocks are unreadable or fail their checksum";
  }
  int battery_percent() const override { return battery_known_ ? battery_ * 100 / 255 : -1; }
  const wiimote::Calibration& calibration() const { return calibration_; }
  std::uint8_t battery() const { return battery_; }
  bool extension() const { return extension_; }
  bool gone() const override { return gone_; }
  int rearms() const { return rearms_; }
  int reports_ignored() const override { return ignored_; }
  /// Rumble on now (bit 0 of an output report 0x10), off in the first next() after `duration`.
  /// Every other output report carries the rumble bit too, so a re-arm does not cut it short.
  bool rumble_pulse(std::chrono::milliseconds duration) override;
  bool rumbling() const { return rumble_; }

 private:
  /// Turns the motor off when its pulse is over; false when the remote is gone.
  bool end_rumble_if_due();
  std::optional<std::vector<std::uint8_t>> await(std::uint8_t id, std::optional<std::uint16_t> address,
                                                 std::chrono::milliseconds timeout);
  std::optional<wiimote::Calibration> read_block(std::uint32_t address);
  void on_status(const wiimote::Status& s);

  HidTransport& t_;
  wiimote::Calibration calibration_{{512, 512, 512}, {612, 612, 612}};  // nominal: ~100 counts per g
  bool calibrated_ = false, extension_ = false, gone_ = false, rumble_ = false, battery_known_ = false;
  std::uint8_t battery_ = 0;
  double rumble_off_s_ = 0;  // on the transport's clock
  int rearms_ = 0, ignored_ = 0;
};

}  // namespace mg
