#pragma once
// A model of each motion learnt from its own recordings, for the match search's rejection of
// motions that are not in the graph: how well one repetition of a motion is matched by the
// others. For every moving frame of a class, the least d of its window (the search's metric, at
// tempo 1) against the windows of that class's other takes; the class's acceptance limit is the
// `quantile` of those leave-one-take-out distances times `scale`. A start of the class is
// accepted only when the input matches it at least as well as the recordings match each other.
// A class with a single take has no limit (infinity): nothing to learn its spread from.
#include <vector>

#include "core/database/database.h"
#include "core/runtime/frame_table.h"

namespace mg {

struct AcceptanceLimits {
  std::vector<double> acc;   ///< per class: the limit on d from accelerations only
  std::vector<double> full;  ///< per class: with the rates weighted by gyro_weight (gyro databases)
};

/// `window` in database frames. At most `samples` frames of each class are matched (evenly
/// spread), so the cost stays bounded on large databases.
AcceptanceLimits acceptance_limits(const Database& db, const FrameTable& table, int window, double gyro_weight,
                                   double quantile, double scale, int samples = 600);

}  // namespace mg
