#pragma once
// Candidate transitions without the exact scan's N^2 pairs, for databases past one machine's
// reach (an hour of capture is 2.3e10 pairs; ten hours, a hundred times that).
//
// Kovar's D is a weighted sum of squared point distances after the best rotation about the
// vertical and ground-plane translation. With each window's points centred on its own weighted
// ground-plane centroid and written as complex numbers c = sqrt(w) (x + i z), and the heights as
// y = sqrt(w) y, D(i, j) = |y_i - y_j|^2 + min over phi of |c_i - e^(i phi) c_j|^2: the rotation
// is a common phase. Each window becomes a short feature vector:
//   - its points at three frames of the window (first, middle, last) instead of all k;
//   - c projected onto the leading complex principal components of the database's windows (the
//     Hermitian covariance does not depend on which way anybody faced), and turned so that its
//     first coefficient is real and positive: a heading fixed by the body's own layout;
//   - y projected onto the leading real principal components.
// Random pairs measured exactly give the histogram (so the threshold's quantile) and the reach
// in feature space: the distance that 99 % of the sampled pairs at or below the threshold lie
// within, times a margin. A k-d tree (nanoflann) over the vectors gives each window its
// non-trivial neighbours within that reach, the nearest first, at most one per window length of
// frames (a valley of D runs along time) and at most `neighbours` of them. From each such pair
// the exact D is descended (8-neighbourhood, the exact scan's local-minimum rule) to a local
// minimum; those at or below the threshold are the candidates the exact scan would have found
// where the search reached their valley. The cost grows with the frames and with how many
// valleys each window has under the threshold, not with the pairs: it is for sparse graphs of
// large databases, where the exact scan's N^2 is what costs. Recall against the exact search:
// `mgtool bench candidates` (docs/performance.md).
#include <cstddef>
#include <cstdint>
#include <functional>

#include "core/graph/distance.h"

namespace mg {

struct ApproximateParams {
  int neighbours = 64;  ///< at most this many neighbours per window start descents
  /// Neighbours are sought within the feature distance that 99 % of the sampled pairs at or
  /// below the threshold lie within, times this.
  double radius_factor = 1.5;
  int components = 8;                    ///< principal components kept of the layout (complex) and of the heights
  double seed_factor = 2.0;              ///< a neighbour with exact D above this x the threshold starts no descent
  std::size_t sample_pairs = 2000000;    ///< random pairs measured exactly for the histogram
  std::uint64_t seed = 0x6b6f766172ull;  ///< of the random pairs
  unsigned threads = 0;                  ///< 0: all the machine has
};

struct ApproximateStats {
  int dimensions = 0;           ///< of the feature vectors
  std::uint64_t queries = 0;    ///< windows queried
  std::uint64_t seeds = 0;      ///< neighbour pairs within seed_factor x threshold
  std::uint64_t evaluated = 0;  ///< exact pair distances computed (descents and histogram)
  double threshold = 0;         ///< in effect
  float radius = 0;             ///< of the neighbour search, squared feature distance
  double sample_s = 0, features_s = 0, index_s = 0, search_s = 0;
};

/// The histogram of D over `pairs` random non-trivial pairs of valid windows (pairs closer than
/// `trivial_gap` frames in one take are trivial, as in the scan), its counts scaled to the number
/// of non-trivial pairs of the database: the same quantiles as the exact scan's, within sampling
/// error. Deterministic for a seed, whatever the thread count.
DistanceHistogram sample_histogram(const DistanceEngine& engine, int trivial_gap, std::size_t pairs, std::uint64_t seed,
                                   unsigned threads = 0);

/// A DistanceScan made without scanning every pair: the histogram from sample_histogram, the
/// minima those local minima of D (i < j, non-trivial) at or below the threshold that a descent
/// from a window's nearest neighbours reaches, with their exact distances; no image
/// (image_size 0). `threshold` > 0 is used as it is; otherwise the `quantile` of the histogram.
/// `progress(done, total)` over the windows queried, from worker threads; false cancels
/// (throws Cancelled).
DistanceScan approximate_scan(const DistanceEngine& engine, const ScanParams& scan, double threshold, double quantile,
                              const ApproximateParams& params, ApproximateStats* stats = nullptr,
                              const std::function<bool(std::size_t, std::size_t)>& progress = {});

}  // namespace mg
