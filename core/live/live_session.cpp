#include "core/live/live_session.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/limits.h"

namespace mg {

double measured_rate(const std::deque<ImuSample>& samples, double fallback, const std::string& source) {
  std::vector<double> periods;
  for (std::size_t i = 1; i < samples.size(); ++i)
    if (samples[i].time_s > samples[i - 1].time_s) periods.push_back(samples[i].time_s - samples[i - 1].time_s);
  if (periods.size() < 2) return fallback;
  std::nth_element(periods.begin(), periods.begin() + static_cast<std::ptrdiff_t>(periods.size() / 2), periods.end());
  const double rate = 1.0 / periods[periods.size() / 2];
  if (!(rate >= kMinCaptureRateHz && rate <= kMaxCaptureRateHz))
    throw InvalidArgument(fmt::format("{}: its samples come at {:.3g} Hz, outside {} to {} Hz", source, rate,
                                      kMinCaptureRateHz, kMaxCaptureRateHz));
  return rate;
}

namespace {
bool has_gyro(ControllerKind kind) {
  return kind != ControllerKind::wii_remote && kind != ControllerKind::wii_remote_plus;
}
}  // namespace

LiveSession::LiveSession(const MotionGraph& graph, const Database& db, const SearchSettings& settings,
                         DeviceManager& manager, const std::map<int, int>& slot_site, Options options)
    : graph_(graph),
      db_(db),
      settings_(settings),
      manager_(manager),
      slot_site_(slot_site),
      options_(std::move(options)) {
  const auto sites = db_.sensor_sites.size();
  std::vector<int> worn(sites, 0);
  for (const auto& [slot, site] : slot_site_) {
    if (site < 0 || static_cast<std::size_t>(site) >= sites)
      throw InvalidArgument(fmt::format("controller slot {}: no sensor site {} in the graph's database", slot, site));
    ++worn[ix(site)];
  }
  std::vector<std::string> missing, twice;
  for (std::size_t s = 0; s < sites; ++s) {
    if (worn[s] == 0) missing.push_back(db_.sensor_sites[s]);
    if (worn[s] > 1) twice.push_back(db_.sensor_sites[s]);
  }
  if (!missing.empty())
    throw InvalidArgument(fmt::format("no controller is worn at {} (the graph's database has the sites {})",
                                      fmt::join(missing, ", "), fmt::join(db_.sensor_sites, ", ")));
  if (!twice.empty()) throw InvalidArgument(fmt::format("two controllers are worn at {}", fmt::join(twice, ", ")));
  rates_.assign(sites, 0);
  for (const auto& d : manager_.devices())
    if (const auto it = slot_site_.find(d.device); it != slot_site_.end()) {
      rates_[ix(it->second)] = nominal_rate_hz(d.info.kind);
      gyro_ = gyro_ && has_gyro(d.info.kind);
    }
  for (double& r : rates_)
    if (r <= 0) r = 100;  // a slot the manager does not know (yet): measured by the probe
  gyro_ = gyro_ && db_.gyro_everywhere();
  if (!options_.mounting.empty() && options_.mounting.size() != sites)
    throw InvalidArgument(
        fmt::format("{} mountings for the database's {} sensor sites", options_.mounting.size(), sites));
  probe_.resize(sites);
  samples_.assign(sites, 0);
}

ImuSample LiveSession::mounted(int site, ImuSample s) const {
  if (options_.mounting.empty()) return s;
  const Eigen::Quaterniond& q = options_.mounting[ix(site)];
  s.acc_g = q * s.acc_g;
  if (s.gyro_dps) s.gyro_dps = q * *s.gyro_dps;
  return s;
}

double LiveSession::latency_ms(const LiveStep& step, double done_s) const {
  return step.completed_s < started_s_ ? NAN : 1000.0 * std::max(0.0, done_s - step.completed_s);
}

bool LiveSession::any_connected() const {
  for (const auto& d : manager_.devices())
    if (d.connected && slot_site_.count(d.device)) return true;
  return false;
}

std::vector<LiveStep> LiveSession::poll(double now_s) {
  batch_.clear();
  manager_.drain(batch_);
  if (!runner_) {
    if (probe_until_ < 0) probe_until_ = now_s + options_.probe_s;
    for (auto& s : batch_)
      if (const auto it = slot_site_.find(s.device); it != slot_site_.end())
        probe_[ix(it->second)].push_back(mounted(it->second, std::move(s.sample)));
    const bool probed =
        std::all_of(probe_.begin(), probe_.end(), [](const auto& p) { return p.size() >= kRateProbeSamples; });
    if (!probed && now_s < probe_until_) return {};
    for (std::size_t site = 0; site < probe_.size(); ++site)
      rates_[site] = measured_rate(probe_[site], rates_[site], db_.sensor_sites[site]);
    runner_ =
        std::make_unique<LiveRunner>(graph_, db_, settings_, rates_, std::vector<double>{}, gyro_, options_.synthesize);
    for (std::size_t site = 0; site < probe_.size(); ++site) {
      for (const auto& s : probe_[site]) runner_->push(static_cast<int>(site), s);
      samples_[site] += static_cast<std::int64_t>(probe_[site].size());
      probe_[site].clear();
    }
    started_s_ = now_s;
    batch_.clear();
  }
  for (const auto& s : batch_)
    if (const auto it = slot_site_.find(s.device); it != slot_site_.end()) {
      runner_->push(it->second, mounted(it->second, s.sample));
      ++samples_[ix(it->second)];
    }
  // A frame is due once its time has passed by two frame periods: a stalled controller holds.
  return runner_->run_until(now_s - 2.0 / db_.rate_hz);
}

}  // namespace mg
