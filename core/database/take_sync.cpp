#include "core/database/take_sync.h"

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <thread>

#include "core/base/error.h"
#include "core/sensors/virtual_accel.h"

namespace mg {

SensorStream virtual_sensor(const Take& take, const std::string& site) {
  if (take.skeleton && take.motion && take.skeleton->find(site) >= 0) {
    VirtualSensorSpec spec;
    spec.site = site;
    return virtual_accelerometer(*take.skeleton, *take.motion, spec);
  }
  if (take.markers && take.markers->find(site) >= 0) return virtual_accelerometer(*take.markers, site);
  throw InvalidArgument("take '" + take.name + "' has no joint or marker named '" + site + "'");
}

std::vector<std::string> sensor_sites(const Take& take) {
  std::vector<std::string> out;
  if (take.skeleton && take.motion)
    for (const Joint& j : take.skeleton->joints)
      if (!j.end_site) out.push_back(j.name);
  if (take.markers)
    for (int i = 0; i < take.markers->markers(); ++i) {
      // "UTD:right_wrist" as "right_wrist" when no other subject has a marker of that name.
      std::string m = take.markers->names[static_cast<std::size_t>(i)];
      if (const auto colon = m.rfind(':'); colon != std::string::npos && take.markers->find(m.substr(colon + 1)) == i)
        m = m.substr(colon + 1);
      if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
    }
  return out;
}

std::vector<TakeSyncReport> synchronise_project(Project& project, const SyncOptions& options, bool override_manual,
                                                unsigned threads,
                                                const std::function<bool(std::size_t, std::size_t)>& progress) {
  const std::size_t n = project.takes.size();
  std::vector<std::vector<TakeSyncReport>> per_take(n);
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex;
  auto work = [&]() {
    for (std::size_t i = next++; i < n && !cancelled; i = next++) {
      TakeEntry& entry = project.takes[i];
      std::vector<TakeSyncReport>& out = per_take[i];
      try {
        const Take take = load_take(entry);
        for (SensorEntry& se : entry.sensors) {
          TakeSyncReport r;
          r.take = entry.name;
          r.sensor = se.name;
          r.site = se.site;
          if (se.sync.source == SensorSync::Source::manual && !override_manual) {
            r.kept_manual = true;
            r.result.offset_s = se.sync.offset_s;
            r.result.rate_ratio = se.sync.rate_ratio;
            r.result.confidence = se.sync.confidence;
            out.push_back(r);
            continue;
          }
          const SensorStream* measured = nullptr;
          for (const auto& s : take.sensors)
            if (s.name == se.name) measured = &s;
          try {
            if (!measured) throw InvalidArgument("sensor '" + se.name + "' is not in the take's files");
            r.result = estimate_sync(*measured, virtual_sensor(take, se.site), options);
            se.sync.source = SensorSync::Source::automatic;
            se.sync.offset_s = r.result.offset_s;
            se.sync.rate_ratio = r.result.rate_ratio;
            se.sync.confidence = r.result.confidence;
          } catch (const std::exception& e) {
            r.error = e.what();
          }
          out.push_back(r);
        }
      } catch (const std::exception& e) {
        TakeSyncReport r;
        r.take = entry.name;
        r.error = e.what();
        out.push_back(r);
      }
      const std::size_t d = ++done;
      if (progress) {
        const std::lock_guard<std::mutex> lock(progress_mutex);
        if (!progress(d, n)) cancelled = true;
      }
    }
  };
  unsigned t = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  t = static_cast<unsigned>(std::min<std::size_t>(t, std::max<std::size_t>(n, 1)));
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  // Session prior for unsure estimates: the median of the confident ones, per sensor site.
  std::map<std::string, std::vector<double>> confident;
  for (const auto& v : per_take)
    for (const auto& r : v)
      if (r.error.empty() && !r.kept_manual && r.result.confidence >= kMinSyncConfidence)
        confident[r.site].push_back(r.result.offset_s);
  std::map<std::string, double> prior;
  for (auto& [name, offsets] : confident) {
    std::nth_element(offsets.begin(), offsets.begin() + static_cast<std::ptrdiff_t>(offsets.size() / 2), offsets.end());
    prior[name] = offsets[offsets.size() / 2];
  }
  std::vector<TakeSyncReport> all;
  for (std::size_t i = 0; i < n; ++i) {
    for (auto& r : per_take[i]) {
      if (r.error.empty() && !r.kept_manual && r.result.confidence < kMinSyncConfidence && !r.result.drift_estimated) {
        r.low_confidence = true;
        const auto it = prior.find(r.site);
        r.result.offset_s = it != prior.end() ? it->second : 0.0;
        for (SensorEntry& se : project.takes[i].sensors)
          if (se.name == r.sensor) se.sync.offset_s = r.result.offset_s;
      }
      all.push_back(r);
    }
  }
  return all;
}

}  // namespace mg
