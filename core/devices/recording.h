#pragma once
// Recording a live session so that it replays bit-exact through the same driver: a transport
// decorator that keeps every input report with its arrival time and every feature reply, and the
// writers of the two files a recorded controller becomes:
// - its capture, as hid-recorder text (`N:` name, `I:` bus vendor product, `E:` one input report
//   with its time) with the feature replies in a `# section: feature` block, which
//   read_hid_capture reads back and ReplayTransport plays through the driver;
// - its decoded samples as an accelerometer CSV (time_s, acc_*_g, gyro_*_dps when it has a gyro),
//   so that the session imports as a take's sensor.
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "core/devices/controllers.h"
#include "core/devices/device_manager.h"
#include "core/devices/hid_capture.h"
#include "core/devices/imu_sample.h"
#include "core/devices/transport.h"

namespace mg {

/// Passes everything through to `inner` and keeps what came back. Thread-safe to read from
/// another thread (snapshot()) while the reader uses it.
class RecordingTransport : public HidTransport {
 public:
  RecordingTransport(HidTransport& inner, const HidDeviceInfo& device);
  bool write(std::span<const std::uint8_t> report) override { return inner_.write(report); }
  HidRead read(std::chrono::milliseconds timeout) override;
  std::optional<std::vector<std::uint8_t>> get_feature(std::uint8_t id) override;
  double now() const override { return inner_.now(); }
  /// What was recorded so far, as a capture.
  HidCapture snapshot() const;

 private:
  HidTransport& inner_;
  HidCapture capture_;
  mutable std::mutex mutex_;
};

/// The capture as text (hid-recorder lines and a feature section); times as recorded.
std::string capture_text(const HidCapture& capture);
/// Samples as an accelerometer CSV with a header; gyro columns when `gyro`.
std::string samples_csv(const std::vector<ImuSample>& samples, bool gyro);

/// The files a recorded device becomes in `dir`: its capture per connection (KIND-IDENTITY.hid,
/// numbered -1, -2... when it reconnected) and every sample it sent as KIND-IDENTITY.accel.csv
/// (the identity with every character but letters and digits made '-'). None for a device that
/// never came up.
std::vector<std::pair<std::filesystem::path, std::string>> recording_files(const std::filesystem::path& dir,
                                                                           const DeviceRecording& recording);

}  // namespace mg
