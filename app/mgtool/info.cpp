// mgtool info: what a file (or a manifest) holds.
#include <fmt/format.h>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/mgtool/commands.h"
#include "core/base/error.h"
#include "core/database/import.h"
#include "core/database/manifest.h"

namespace mgtool {
namespace {

struct InfoArgs {
  std::string file;
  std::string skeleton;
  double rate = 0;
  double bvh_unit = 0;
  bool json = false;
};

nlohmann::json take_info(const mg::Take& t, mg::FileFormat f) {
  nlohmann::json j;
  j["format"] = std::string(mg::format_name(f));
  const bool sensor_only = !t.motion && !t.markers;
  if (sensor_only) {
    const auto& s = t.sensors.front();
    j["frames"] = s.samples();
    j["rate_hz"] = s.rate_hz;
    j["duration_s"] = s.duration_s();
    j["regular"] = s.regular;
    j["gyro"] = s.has_gyro();
  } else {
    j["frames"] = t.frames();
    j["rate_hz"] = t.rate_hz();
    j["duration_s"] = t.duration_s();
  }
  j["joints"] = t.skeleton ? t.skeleton->joint_count() : 0;
  j["markers"] = t.markers ? t.markers->markers() : 0;
  j["sensors"] = static_cast<int>(t.sensors.size());
  if (t.first_frame) j["first_frame"] = *t.first_frame;
  if (t.markers) j["gap_fraction"] = t.markers->gap_fraction();
  return j;
}

nlohmann::json manifest_info(const std::filesystem::path& path, const mg::ImportOptions& opt) {
  const auto takes = mg::import_manifest(path, opt);
  nlohmann::json j;
  j["format"] = "manifest";
  j["takes"] = takes.size();
  long frames = 0, samples = 0;
  double duration = 0;
  int joints = 0, markers = 0, sensors = 0;
  std::optional<double> rate;
  bool same_rate = true;
  std::map<std::string, int> actions;
  for (const auto& t : takes) {
    frames += t.frames();
    duration += t.duration_s();
    joints = std::max(joints, t.skeleton ? t.skeleton->joint_count() : 0);
    markers = std::max(markers, t.markers ? t.markers->markers() : 0);
    sensors += static_cast<int>(t.sensors.size());
    for (const auto& s : t.sensors) samples += s.samples();
    if (!rate)
      rate = t.rate_hz();
    else if (std::abs(*rate - t.rate_hz()) > 1e-9)
      same_rate = false;
    for (const auto& l : t.labels) ++actions[l.name];
  }
  j["frames"] = frames;
  j["rate_hz"] = same_rate && rate ? nlohmann::json(*rate) : nlohmann::json(nullptr);
  j["duration_s"] = duration;
  j["joints"] = joints;
  j["markers"] = markers;
  j["sensors"] = sensors;
  j["sensor_samples"] = samples;
  j["actions"] = actions;
  return j;
}

void print_text(const nlohmann::json& j, const std::string& file) {
  fmt::print("{}\n", file);
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it->is_object()) {
      fmt::print("  {:<14} {} entries\n", it.key(), it->size());
    } else if (it->is_number_float()) {
      fmt::print("  {:<14} {:.6g}\n", it.key(), it->get<double>());
    } else {
      fmt::print("  {:<14} {}\n", it.key(), it->dump());
    }
  }
}

}  // namespace

Action add_info_command(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand("info", "Show what a take file, sensor file or manifest holds");
  cmd->add_option("FILE", args->file, "BVH, ASF, AMC, C3D, Nexus CSV, accelerometer CSV or manifest CSV")->required();
  cmd->add_option("--skeleton", args->skeleton, "ASF skeleton for an AMC file (default: found beside it)");
  cmd->add_option("--rate", args->rate, "frame rate of an AMC file in Hz (default 120)")->check(CLI::PositiveNumber);
  cmd->add_option("--bvh-unit", args->bvh_unit, "metres per BVH unit (default: guessed from the figure's height)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--json", args->json, "print JSON");
  return [args]() {
    mg::ImportOptions opt;
    if (!args->skeleton.empty()) opt.skeleton = args->skeleton;
    if (args->rate > 0) opt.amc_rate_hz = args->rate;
    if (args->bvh_unit > 0) opt.bvh_metres_per_unit = args->bvh_unit;
    const std::filesystem::path path(args->file);
    const mg::FileFormat f = mg::detect_format(path);
    const nlohmann::json j =
        f == mg::FileFormat::manifest ? manifest_info(path, opt) : take_info(mg::import_take(path, opt), f);
    if (args->json)
      fmt::print("{}\n", j.dump(2));
    else
      print_text(j, args->file);
    return 0;
  };
}

}  // namespace mgtool
