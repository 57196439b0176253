// mgtool record: a live session of the attached controllers written as a capture per device
// (replays bit-exact through the same driver, readable as hid-recorder text) and the decoded
// samples as an accelerometer CSV, so that the session imports as a take's sensor.
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include <fmt/format.h>

#include "app/mgtool/commands.h"
#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/limits.h"
#include "core/devices/device_manager.h"
#include "core/devices/fake_backend.h"
#include "core/devices/hidapi_transport.h"
#include "core/devices/recording.h"

namespace mgtool {
namespace {

namespace fs = std::filesystem;

struct RecordArgs {
  std::vector<std::string> devices, fakes;
  double seconds = 0;
  std::string out;
};

std::atomic<bool> stopped{false};

void check_output_folder(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(dir, ec)))
    throw mg::InvalidArgument(fmt::format("-o {}: is a link; give a new folder", dir.string()));
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir, ec))
    throw mg::InvalidArgument(fmt::format("-o {}: exists and is not a folder; give a new folder", dir.string()));
  if (!fs::is_empty(dir, ec))
    throw mg::InvalidArgument(
        fmt::format("-o {}: is not empty; give a new folder, so that no earlier recording is replaced", dir.string()));
}

bool wanted(const mg::DeviceStatus& d, const std::vector<std::string>& ids) {
  if (ids.empty()) return true;
  for (const auto& id : ids)
    if (id == d.identity || id == d.info.path) return true;
  return false;
}

int record(const RecordArgs& a) {
  check_output_folder(a.out);
  std::unique_ptr<mg::DeviceBackend> backend;
  if (!a.fakes.empty()) {
    auto fake = std::make_unique<mg::FakeBackend>();
    int n = 0;
    for (const auto& id : a.fakes) {
      const auto kind = mg::controller_kind_from_id(id);
      if (!kind)
        throw mg::InvalidArgument(fmt::format(
            "--fake {}: not a controller kind (wii-remote, joycon-left, joycon-right, pro-controller, dualshock4, "
            "dualsense)",
            id));
      fake->plug(*kind, fmt::format("fake-{}-{}", id, ++n));
    }
    backend = std::move(fake);
  } else {
    backend = std::make_unique<mg::HidapiBackend>();
  }
  mg::DeviceManager::Options options;
  options.record = true;
  mg::DeviceManager manager(*backend, options);
  std::signal(SIGINT, [](int) { stopped = true; });
  manager.start();
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.seconds);
  while (!stopped && std::chrono::steady_clock::now() < until) {
    for (const auto& e : manager.events()) fmt::print(stderr, "{}\n", e.text);
    std::vector<mg::DeviceSample> drop;  // the rings are for live consumers: empty them
    manager.drain(drop);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  manager.stop();
  for (const auto& e : manager.events())
    if (e.kind != mg::DeviceEvent::Kind::battery) fmt::print(stderr, "{}\n", e.text);

  const auto status = manager.devices();
  const auto recordings = manager.recordings();
  std::vector<std::pair<fs::path, std::string>> files;
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    const auto& r = recordings[i];
    if (!wanted(status[i], a.devices) || r.captures.empty()) continue;
    const auto mine = mg::recording_files(a.out, r);
    files.insert(files.end(), mine.begin(), mine.end());
    const std::string base = mine.back().first.stem().stem().string();
    fmt::print("{}: {} samples over {} connection{}\n", base, r.samples.size(), r.captures.size(),
               r.captures.size() == 1 ? "" : "s");
  }
  if (files.empty())
    throw mg::InvalidArgument(fmt::format("no controller{} came up in {} s; nothing written (see `mgtool devices`)",
                                          a.devices.empty() ? "" : " of those given", a.seconds));
  fs::create_directories(a.out);
  for (const auto& [path, text] : files) mg::write_file_atomic(path, text);
  fmt::print("wrote {} files to {}\n", files.size(), a.out);
  return 0;
}

}  // namespace

Action add_record_command(CLI::App& app) {
  auto a = std::make_shared<RecordArgs>();
  CLI::App* c = app.add_subcommand(
      "record", "Record the attached controllers: a capture (replayable) and an accelerometer CSV per device");
  c->add_option("--device", a->devices,
                "record only this controller (its serial or path, as `mgtool devices` lists them)");
  c->add_option("--seconds", a->seconds, "how long to record")
      ->required()
      ->check(CLI::Range(0.1, mg::kMaxRecordingSeconds));
  c->add_option("-o,--output", a->out, "a new (or empty) folder for the files")->required();
  c->add_option("--fake", a->fakes,
                "record scripted controllers of this kind instead (wii-remote, dualshock4, ...): to try the "
                "command without hardware");
  return [a]() { return record(*a); };
}

}  // namespace mgtool
