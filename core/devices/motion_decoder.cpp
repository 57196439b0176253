#include "core/devices/motion_decoder.h"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "core/devices/sony.h"
#include "core/devices/switch_hid.h"
#include "core/devices/wiimote.h"

namespace mg {
namespace {

// Wii Remote: axes as wiimote::to_device_frame says.
class WiiDecoder : public MotionDecoder {
 public:
  bool take_reply(std::span<const std::uint8_t> report) override {
    const auto reply = wiimote::parse_read_reply(report);
    return reply && reply->error == 0 && take_memory(reply->address, reply->data);
  }
  bool take_memory(std::uint32_t address, std::span<const std::uint8_t> bytes) override {
    if (address != wiimote::kCalibrationAddress && address != wiimote::kCalibrationBackupAddress) return false;
    const auto c = wiimote::parse_calibration(bytes);
    if (!c) {
      if (!calibrated_) problem_ = "the EEPROM calibration block fails its checksum";
      return false;
    }
    if (calibrated_from_primary_) return false;  // the primary block wins over its backup
    calibration_ = *c;
    calibrated_ = true;
    calibrated_from_primary_ = address == wiimote::kCalibrationAddress;
    problem_.clear();
    return true;
  }
  std::vector<ImuSample> decode(std::span<const std::uint8_t> report, double time_s) override {
    if (const auto s = wiimote::parse_status(report)) battery_ = s->battery * 100 / 255;
    const auto core = wiimote::parse_core(report);
    if (!core || !core->accel) return {};
    ImuSample s;
    s.time_s = time_s;
    s.acc_raw = Eigen::Vector3i(core->accel->x, core->accel->y, core->accel->z);
    s.acc_g = wiimote::to_device_frame(calibration_.to_g(*core->accel));
    s.buttons = core->buttons;
    return {s};
  }
  bool calibrated() const override { return calibrated_; }
  std::string calibration_problem() const override { return calibrated_ ? "" : problem_; }
  bool has_gyro() const override { return false; }
  const wiimote::Calibration& calibration() const { return calibration_; }

 private:
  wiimote::Calibration calibration_{{512, 512, 512}, {612, 612, 612}};  // nominal: ~100 counts per g
  bool calibrated_ = false, calibrated_from_primary_ = false;
  std::string problem_ = "no EEPROM calibration read";
};

// DualShock 4 and DualSense: the sensor axes are the device frame already (SDL passes them on
// unchanged): a pad lying face up reads +1 g on Y, as the shared captures of resting pads show.
class SonyDecoder : public MotionDecoder {
 public:
  SonyDecoder(sony::Model model, HidBus bus) : model_(model), bus_(bus), unwrap_(sony::tick_bits(model)) {
    calibration_.problem =
        fmt::format("no calibration feature report 0x{:02x} read", sony::calibration_report_id(model, bus));
  }
  bool take_feature(std::span<const std::uint8_t> report) override {
    auto c = sony::parse_calibration(model_, bus_, report);
    if (!c.calibrated) {
      if (!calibration_.calibrated) calibration_.problem = c.problem;
      return false;
    }
    calibration_ = c;
    return true;
  }
  std::vector<ImuSample> decode(std::span<const std::uint8_t> report, double time_s) override {
    const auto m = sony::parse_motion(model_, report);
    if (!m) return {};
    if (!m->crc_ok) {
      ++crc_failures_;
      return {};
    }
    battery_ = sony::battery_percent(m->battery);
    ImuSample s;
    s.time_s = time_s;
    s.acc_raw = m->accel;
    s.acc_g = calibration_.acc_g(m->accel);
    s.gyro_raw = m->gyro;
    s.gyro_dps = calibration_.gyro_dps(m->gyro);
    s.device_time_s = static_cast<double>(unwrap_(m->timestamp)) * sony::tick_seconds(model_);
    s.buttons = m->buttons;
    return {s};
  }
  bool calibrated() const override { return calibration_.calibrated; }
  std::string calibration_problem() const override { return calibration_.problem; }
  bool has_gyro() const override { return true; }

 private:
  sony::Model model_;
  HidBus bus_;
  sony::Calibration calibration_;
  TickUnwrapper unwrap_;
};

// Joy-Con and Pro Controller: the sensor's X points out of the top (the shoulder buttons), Y to
// the left, Z out of the face. In the device frame (SDL's shuffle): right = -Y, up = Z,
// back = -X; the right Joy-Con's sensor is mounted turned half a turn about its X axis (its Y
// and Z read negated), so device X and Y are negated once more (SDL and hid-nintendo flip them).
class SwitchDecoder : public MotionDecoder {
 public:
  explicit SwitchDecoder(bool right_joycon) : right_(right_joycon) {
    calibration_.problem = "no SPI IMU calibration read";
  }
  bool take_reply(std::span<const std::uint8_t> report) override {
    const auto spi = nx::parse_spi_reply(report);
    if (!spi) return false;
    if (spi->address == nx::kUserImuMagicAddress) {
      auto user = nx::parse_user_imu_calibration(spi->bytes);
      if (!user || !user->calibrated) return false;
      calibration_ = *user;
      user_ = true;
      return true;
    }
    if (spi->address != nx::kFactoryImuAddress || user_) return false;
    auto c = nx::parse_imu_calibration(spi->bytes);
    if (!c.calibrated) {
      calibration_.problem = c.problem;
      return false;
    }
    calibration_ = c;
    return true;
  }
  std::vector<ImuSample> decode(std::span<const std::uint8_t> report, double time_s) override {
    const auto f = nx::parse_full(report);
    if (!f) return {};
    battery_ = f->battery_level * 100 / 8;
    std::vector<ImuSample> out;
    const int n = static_cast<int>(f->imu.size());
    for (int i = 0; i < n; ++i) {
      const nx::ImuRaw& r = f->imu[static_cast<std::size_t>(i)];
      ImuSample s;
      // Oldest first, 5 ms apart, the last one now; a report read soon after the one before
      // (both held up, then read at once) must not put its older samples before the last
      // sample already given: times only go forward.
      s.time_s = std::max(time_s - 0.005 * (n - 1 - i), last_time_ + kMinStepS);
      last_time_ = s.time_s;
      s.acc_raw = r.accel;
      s.gyro_raw = r.gyro;
      s.acc_g = to_device(calibration_.acc_g(r.accel));
      s.gyro_dps = to_device(calibration_.gyro_dps(r.gyro));
      s.buttons = f->buttons;
      out.push_back(s);
    }
    return out;
  }
  bool calibrated() const override { return calibration_.calibrated; }
  std::string calibration_problem() const override { return calibration_.problem; }
  bool has_gyro() const override { return true; }

 private:
  static constexpr double kMinStepS = 1e-6;  ///< between two samples' times, at least
  double last_time_ = -std::numeric_limits<double>::infinity();
  Eigen::Vector3d to_device(const Eigen::Vector3d& v) const {
    const Eigen::Vector3d d(-v.y(), v.z(), -v.x());
    return right_ ? Eigen::Vector3d(-d.x(), -d.y(), d.z()) : d;
  }
  bool right_, user_ = false;
  nx::ImuCalibration calibration_;
};

}  // namespace

std::unique_ptr<MotionDecoder> make_decoder(ControllerKind kind, HidBus bus) {
  switch (kind) {
    case ControllerKind::wii_remote:
    case ControllerKind::wii_remote_plus:
      return std::make_unique<WiiDecoder>();
    case ControllerKind::joycon_left:
    case ControllerKind::pro_controller:
      return std::make_unique<SwitchDecoder>(false);
    case ControllerKind::joycon_right:
      return std::make_unique<SwitchDecoder>(true);
    case ControllerKind::dualshock4:
      return std::make_unique<SonyDecoder>(sony::Model::dualshock4, bus);
    case ControllerKind::dualsense:
    case ControllerKind::dualsense_edge:
      return std::make_unique<SonyDecoder>(sony::Model::dualsense, bus);
  }
  return nullptr;
}

void calibrate_from_capture(MotionDecoder& decoder, const HidCapture& capture) {
  for (const HidReport& r : capture.feature) decoder.take_feature(r.bytes);
  for (const HidReport& r : capture.calibration) decoder.take_reply(r.bytes);
  // Our own recordings keep the replies in the stream, where the driver met them.
  for (const HidReport& r : capture.input) decoder.take_reply(r.bytes);
  for (const HidMemory& m : capture.memory) decoder.take_memory(m.address, m.bytes);
}

}  // namespace mg
