// libFuzzer target for project files (.mgproj): any input must load or be refused with a
// ParseError naming the file. What loads must hold what the rest of the program assumes of a
// project (restated here, independently of the reader: names unique and non-empty, every number
// finite and in its range, labels ordered), and must save and reload to the same text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

#include "core/base/error.h"
#include "core/base/limits.h"
#include "core/database/project.h"

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

void check_invariants(const mg::Project& p) {
  require(in(p.database.rate_hz, mg::kMinCaptureRateHz, 1000));
  require(p.database.point_weights.empty() || p.database.point_weights.size() == p.database.points.size());
  for (double w : p.database.point_weights) require(in(w, 0, 1000));
  require(p.takes.size() <= mg::kMaxTakes);
  std::set<std::string> names;
  for (const mg::TakeEntry& t : p.takes) {
    require(!t.name.empty() && names.insert(t.name).second);
    if (t.amc_rate_hz) require(in(*t.amc_rate_hz, mg::kMinCaptureRateHz, mg::kMaxCaptureRateHz));
    if (t.bvh_metres_per_unit) require(in(*t.bvh_metres_per_unit, 1e-5, 1e3));
    for (const mg::Label& l : t.labels)
      require(!l.name.empty() && 0 <= l.begin && l.begin <= l.end && l.end <= mg::kMaxLabelFrame);
    for (const mg::SensorEntry& s : t.sensors) {
      require(in(s.sync.offset_s, -mg::kMaxRecordingSeconds, mg::kMaxRecordingSeconds));
      require(in(s.sync.rate_ratio, 0.5, 2.0) && in(s.sync.confidence, 0, 1));
      require(std::abs(s.orientation.norm() - 1) < 1e-6);
    }
  }
  require(in(p.evaluation.rest_s, 0.5, 60));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mg::Project p = mg::project_from_json(text, "fuzz.mgproj", "/nonexistent");
    check_invariants(p);
    const std::string saved = mg::project_to_json(p, "/nonexistent");
    if (mg::project_to_json(mg::project_from_json(saved, "saved.mgproj", "/nonexistent"), "/nonexistent") != saved)
      std::abort();
  } catch (const mg::ParseError&) {
  }
  return 0;
}
