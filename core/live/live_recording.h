#pragma once
// A recorded live session as a take: the avatar's synthesized walk as the motion and what the
// controllers read as its sensor file, so that a supervisor can label it and run it through
// the evaluation like any take (the editor's Live dock writes it when Record is on).
#include <string>
#include <vector>

#include "core/devices/imu_sample.h"

namespace mg {

/// One accelerometer CSV of every site's samples: the first site's samples as they came, the
/// others linearly interpolated at its times (held at their first and last values beyond their
/// ends); columns `SITE_acc_x_g`... (and `SITE_gyro_x_dps`... when `gyro`), times less `t0_s`.
/// Sites without samples are left out. Each device's own samples, every one at its own time,
/// are in its own CSV beside it (recording_files).
std::string sites_csv(const std::vector<std::string>& sites, const std::vector<std::vector<ImuSample>>& samples,
                      double t0_s, bool gyro);

}  // namespace mg
