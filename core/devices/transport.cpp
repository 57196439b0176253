#include "core/devices/transport.h"

#include <algorithm>
#include <utility>

namespace mg {

ReplayTransport::ReplayTransport(HidCapture capture, double default_period_s)
    : capture_(std::move(capture)), period_(default_period_s) {
  // Times count from the first report, so a capture that starts at 17 s plays from 0.
  for (const HidReport& r : capture_.input)
    if (r.time_s) {
      start_ = *r.time_s;
      break;
    }
}

bool ReplayTransport::write(std::span<const std::uint8_t> report) {
  written_.emplace_back(report.begin(), report.end());
  return next_ < capture_.input.size();
}

HidRead ReplayTransport::read(std::chrono::milliseconds) {
  HidRead out;
  if (next_ >= capture_.input.size()) {
    out.status = HidRead::Status::gone;
    out.time_s = now_;
    return out;
  }
  const HidReport& r = capture_.input[next_++];
  now_ = r.time_s ? std::max(now_, *r.time_s - start_) : now_ + period_;
  out.status = HidRead::Status::report;
  out.bytes = r.bytes;
  out.time_s = now_;
  return out;
}

std::optional<std::vector<std::uint8_t>> ReplayTransport::get_feature(std::uint8_t id) {
  for (const HidReport& r : capture_.feature)
    if (r.bytes.front() == id) return r.bytes;
  return std::nullopt;
}

}  // namespace mg
