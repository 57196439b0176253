#pragma once
// Synchronisation of every sensor of a project's takes with its motion, in parallel.
#include <functional>
#include <string>
#include <vector>

#include "core/database/project.h"
#include "core/sensors/sync.h"

namespace mg {

/// The virtual accelerometer at a site of a take: from the skeleton when the site is a joint,
/// else from the marker of that name. Throws InvalidArgument when the take has neither.
SensorStream virtual_sensor(const Take& take, const std::string& site);

/// The sites a sensor of `take` can be worn at (what virtual_sensor accepts): the skeleton's
/// joints that are not end sites, in skeleton order, then markers of other names (without the
/// subject prefix, "UTD:right_wrist" as "right_wrist", where that names one marker).
std::vector<std::string> sensor_sites(const Take& take);

/// Below this confidence an automatic estimate is not trusted (see synchronise_project).
inline constexpr double kMinSyncConfidence = 0.2;

struct TakeSyncReport {
  std::string take;
  std::string sensor;
  std::string site;
  SyncResult result;
  bool kept_manual = false;     ///< a manual offset was kept (not re-estimated)
  bool low_confidence = false;  ///< the estimate was unsure; the session's offset was used instead
  std::string error;            ///< empty on success
};

/// Estimates the offset (and drift, for long takes) of every sensor and stores it in the
/// project as an automatic sync; manual settings are kept unless `override_manual`.
/// Estimates with confidence below kMinSyncConfidence (short takes with little motion have
/// ambiguous correlation peaks) are replaced by the median offset of the confident estimates of
/// the sensors worn at the same site across the project (takes of one session share a clock relation), or
/// by 0 when there is none; they keep their low confidence so the editor can flag them.
/// `progress(done, total)` may return false to cancel; takes not reached keep their state.
/// Uses up to `threads` worker threads (0: the machine's cores).
std::vector<TakeSyncReport> synchronise_project(Project& project, const SyncOptions& options = {},
                                                bool override_manual = false, unsigned threads = 0,
                                                const std::function<bool(std::size_t, std::size_t)>& progress = {});

}  // namespace mg
