#include "app/mgtool/bench_common.h"

#include "core/database/manifest.h"
#include "core/demo/demo.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/base/index.h"

namespace mgtool {

using mg::ix;

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

namespace {
double status_kb(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size()));
  return 0;
}
}  // namespace

nlohmann::json machine_json() {
  return {{"cpu", cpu_model()},
          {"hardware_threads", std::thread::hardware_concurrency()},
          {"memory_gb", status_kb("/proc/meminfo", "MemTotal:") / (1024.0 * 1024.0)}};
}

double peak_rss_mb() { return status_kb("/proc/self/status", "VmHWM:") / 1024.0; }

std::string self_executable() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

std::string env_or_unset(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "(unset)";
}

nlohmann::json child_json(const std::string& command, const std::string& what) {
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot start " + command);
  std::string out;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0;) out.append(buf.data(), n);
  if (pclose(pipe) != 0) throw std::runtime_error(what + " failed");
  return nlohmann::json::parse(out);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[ix(std::lround(q * static_cast<double>(v.size() - 1)))];  // nearest rank
}

void append_variation(mg::Database& db, const mg::Database& real, const mg::DatabaseTake& t, int copy, int room) {
  const double tempo = copy == 0 ? 1.0 : 0.85 + 0.3 * std::fmod(0.618034 * copy, 1.0);
  const double turn = 2.399963 * copy, c = std::cos(turn), s = std::sin(turn);
  const Eigen::Vector3f shift(static_cast<float>(1.5 * std::sin(copy)), 0.f, static_cast<float>(1.5 * std::cos(copy)));
  const int n = std::min(room, std::max(2, static_cast<int>((t.frames - 1) / tempo) + 1));
  const auto J = static_cast<std::size_t>(real.point_count());
  const auto S = static_cast<std::size_t>(real.sensor_count());
  mg::DatabaseTake dt;
  dt.name = t.name + "#" + std::to_string(copy);
  dt.first = db.frames;
  dt.frames = n;
  for (int f = 0; f < n; ++f) {
    const double src = std::min<double>(f * tempo, t.frames - 1);
    const int f0 = t.first + static_cast<int>(src), f1 = std::min(f0 + 1, t.first + t.frames - 1);
    const float u = static_cast<float>(src - std::floor(src));
    for (std::size_t q = 0; q < J; ++q) {
      const Eigen::Vector3f& a = real.point(f0, static_cast<int>(q));
      const Eigen::Vector3f v = a + u * (real.point(f1, static_cast<int>(q)) - a);
      db.clouds.emplace_back(static_cast<float>(c * v.x() + s * v.z()) + shift.x(), v.y(),
                             static_cast<float>(-s * v.x() + c * v.z()) + shift.z());
    }
    for (std::size_t q = 0; q < S; ++q) {
      const auto k = static_cast<int>(q);
      db.sensor_frames.push_back(real.sensor(f0, k) + u * (real.sensor(f1, k) - real.sensor(f0, k)));
      db.sensor_gyro.push_back(real.gyro(f0, k) + u * (real.gyro(f1, k) - real.gyro(f0, k)));
      db.sensor_source.push_back(real.sensor_source[ix(f0) * S + q]);
      db.gyro_measured.push_back(real.gyro_measured[ix(f0) * S + q]);
    }
  }
  for (const auto& l : real.labels)
    if (l.begin >= t.first && l.end <= t.first + t.frames) {
      const int b = std::min(n - 1, static_cast<int>(std::lround((l.begin - t.first) / tempo)));
      const int e = std::min(n, static_cast<int>(std::lround((l.end - t.first) / tempo)));
      if (e > b) db.labels.push_back({l.name, dt.first + b, dt.first + e});
    }
  db.takes.push_back(std::move(dt));
  db.frames += n;
}

mg::Database utd_database(const std::string& manifest, int frames) {
  std::vector<mg::Take> takes;
  std::vector<mg::TakeEntry> entries;
  double total = 0;
  for (const auto& row : mg::read_manifest(manifest)) {
    if (total >= frames) break;
    if (row.sensor_site != "right_wrist") continue;
    mg::Take t = mg::import_manifest_row(row);
    mg::TakeEntry e;
    e.name = row.take;
    e.labels = t.labels;
    for (const auto& s : t.sensors) e.sensors.push_back({s.name, s.site, Eigen::Quaterniond::Identity(), {}});
    total += t.duration_s() * 60.0;
    takes.push_back(std::move(t));
    entries.push_back(std::move(e));
  }
  mg::Database db = mg::build_database(takes, entries, mg::DatabaseParams{});
  if (db.frames >= frames || db.takes.empty()) return db;
  const mg::Database real = db;
  for (int copy = 1; db.frames < frames; ++copy)
    for (const auto& t : real.takes) {
      if (db.frames >= frames) break;
      append_variation(db, real, t, copy, frames - db.frames);
    }
  return db;
}

mg::Database demo_database() {
  std::vector<mg::Take> takes;
  std::vector<mg::TakeEntry> entries;
  for (auto& t : mg::demo::generate()) {
    mg::TakeEntry e;
    e.name = t.take.name;
    e.labels = t.take.labels;
    for (const auto& s : t.take.sensors)
      e.sensors.push_back({s.name,
                           s.site,
                           Eigen::Quaterniond::Identity(),
                           {mg::SensorSync::Source::manual, t.sensor_offset_s, 1.0, 1.0}});
    entries.push_back(e);
    takes.push_back(std::move(t.take));
  }
  return mg::build_database(takes, entries, mg::DatabaseParams{});
}

}  // namespace mgtool
