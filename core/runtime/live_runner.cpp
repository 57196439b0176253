#include "core/runtime/live_runner.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/base/error.h"

namespace mg {
namespace {

std::vector<FrameAssembler::Site> sites_of(const Database& db, const std::vector<double>& rates,
                                           const std::vector<double>& offsets) {
  if (static_cast<int>(rates.size()) != db.sensor_count())
    throw InvalidArgument(
        fmt::format("{} controllers for the database's {} sensor sites", rates.size(), db.sensor_count()));
  if (!offsets.empty() && offsets.size() != rates.size())
    throw InvalidArgument("one clock offset per controller, or none");
  std::vector<FrameAssembler::Site> out;
  for (std::size_t i = 0; i < rates.size(); ++i) out.push_back({rates[i], offsets.empty() ? 0.0 : offsets[i]});
  return out;
}

}  // namespace

LiveRunner::LiveRunner(const MotionGraph& graph, const Database& db, const SearchSettings& settings,
                       const std::vector<double>& site_rates_hz, const std::vector<double>& offsets_s, bool gyro,
                       bool synthesize)
    : graph_(graph),
      search_(make_search(graph, db, settings)),
      assembler_(sites_of(db, site_rates_hz, offsets_s), db.rate_hz, gyro),
      gyro_(gyro) {
  if (synthesize) synth_.emplace(db);
  arrivals_.resize(static_cast<std::size_t>(db.sensor_count()));
}

void LiveRunner::push(int site, const ImuSample& s) {
  assembler_.push(site, s.time_s, s.acc_g, s.gyro_dps ? &*s.gyro_dps : nullptr);
  auto& a = arrivals_.at(static_cast<std::size_t>(site));
  a.push_back(s.time_s);
  if (a.size() > 4096) a.pop_front();  // a site far ahead of the others: its old times are never asked for
}

LiveStep LiveRunner::run(const AssembledFrame& f) {
  LiveStep out;
  out.frame = f.index;
  out.time_s = f.time_s;
  out.search = search_->step(f.acc.data(), gyro_ ? f.gyro.data() : nullptr);
  out.input = f.acc;
  if (out.search.clip >= 0) out.labels = &graph_.edge(out.search.clip).labels;
  for (bool h : f.held) out.held = out.held || h;
  out.completed_s = f.time_s;
  for (auto& a : arrivals_) {
    while (a.size() >= 2 && a[1] < f.time_s - 1e-9) a.pop_front();
    if (!a.empty() && a.front() < f.time_s - 1e-9) a.pop_front();
    if (!a.empty()) out.completed_s = std::max(out.completed_s, a.front());
  }
  if (synth_) {
    synth_->push(out.search.frame);
    out.pose = synth_->pose();
  }
  return out;
}

std::vector<LiveStep> LiveRunner::run_ready() {
  std::vector<LiveStep> out;
  while (const auto f = assembler_.pop()) out.push_back(run(*f));
  return out;
}

std::vector<LiveStep> LiveRunner::run_until(double session_time_s) {
  std::vector<LiveStep> out = run_ready();
  while (const auto f = assembler_.pop_until(session_time_s)) out.push_back(run(*f));
  return out;
}

}  // namespace mg
