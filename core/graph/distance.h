#pragma once
// Kovar's frame distance over a whole database, fast.
//
// D(i, j) compares the window of k frames starting at global frame i with the window starting
// at j: every point of every window frame, weighted, after the rotation about the vertical axis
// and the ground-plane translation that best map window j onto window i (alignment.h). D is the
// weighted sum of squared distances after that alignment; it is symmetric.
//
// The fast path never aligns a pair. With every frame's points moved to the frame's own
// ground-plane centroid, all terms of the closed-form optimum are sums over the window of
// per-frame inner products (three Gram matrices: the xz dot, the xz cross and the height
// products), summed along diagonals, plus a per-window term of the centroid paths (inner
// products of 2k-vectors). Those Gram matrices come from single-precision GEMM (OpenBLAS),
// tile by tile, so nothing N x N is ever held: per tile we keep the local minima, a histogram
// of the distances and a min-pooled image for display. The centring keeps the GEMM operands at
// body size, and a per-point mean pose is taken out of them (its terms are per-frame scalars,
// summed in double); the diagonal sums run in double. Single precision is then good to 1.5e-7
// of the operands' size; rows of
// a tile holding a pair whose distance is below kRefineRatio of that size are recomputed with
// double-precision GEMM, so every value agrees with a direct per-pair computation to 1e-4
// relative while most of the work stays in single precision.
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "core/base/index.h"
#include "core/database/database.h"
#include "core/graph/alignment.h"

namespace mg {

struct ScanParams;
struct DistanceScan;
struct ScanScratch;
class DistanceEngine;
DistanceScan scan_distances(const DistanceEngine& engine, const ScanParams& params,
                            const std::function<bool(std::size_t, std::size_t)>& progress);

/// The per-frame and per-window features of one database for one window length.
class DistanceEngine {
 public:
  /// Throws InvalidArgument when window < 1 or the database has no frames or points.
  DistanceEngine(const Database& db, int window);
  ~DistanceEngine();
  DistanceEngine(const DistanceEngine&) = delete;
  DistanceEngine& operator=(const DistanceEngine&) = delete;

  int frames() const { return frames_; }
  int window() const { return k_; }
  int points() const { return points_; }
  /// The window starting at global frame i lies inside one take.
  bool valid(int i) const { return i >= 0 && i < frames_ && valid_[ix(i)] != 0; }
  /// Take index of each global frame.
  int take_of(int i) const { return take_[ix(i)]; }
  /// One past the last frame of the take holding frame i.
  int take_end(int i) const;
  /// Flops of the matrix-product formulation per (unordered) pair: 2 (5 J + 4 k).
  double flops_per_pair() const { return 2.0 * (5.0 * points_ + 4.0 * k_); }

  /// Exact distance and alignment of one pair of valid windows, in double precision straight
  /// from the points (the alignment maps window j onto window i).
  Alignment pair(int i, int j) const;
  /// Both windows' points (frame-major: k frames x points) and the point weights repeated per
  /// window frame, as the distance uses them.
  void window_points(int i, std::vector<Eigen::Vector3f>& out) const;
  std::vector<float> window_weights() const;

  /// Full-resolution block of D for window starts [r0, r1) x [c0, c1), row-major (r1 - r0 rows).
  /// Pairs with an invalid window are +infinity.
  /// `refine` false: single precision only (for measuring what the refinement buys).
  std::vector<float> block(int r0, int r1, int c0, int c1, bool refine = true) const;
  /// The squared size of window i's GEMM operands (what single-precision errors scale with).
  double energy(int i) const { return energy_[ix(i)]; }

  /// A pair is recomputed in double precision when its single-precision distance is below this
  /// fraction of the two windows' operand energy. Single precision errs by at most 1.5e-7 of
  /// that energy (measured on CMU, HDM05 and UTD-MHAD takes), so what is kept is within 1.5e-5.
  static constexpr double kRefineRatio = 0.01;

 private:
  template <typename T>
  friend class DistanceTileWorker;
  friend struct ScanScratch;
  friend DistanceScan scan_distances(const DistanceEngine&, const ScanParams&,
                                     const std::function<bool(std::size_t, std::size_t)>&);
  /// Operands of the matrix products, in one precision.
  template <typename T>
  struct Features {
    std::vector<T> xz, v, y;  ///< frames x 2J, 2J, J: sqrt(w) times the offset from the mean pose
    std::vector<T> e, f;      ///< frames x 2k: window-centred centroid path, scaled by sqrt(W)
  };
  const Database* db_;
  int frames_ = 0, k_ = 0, points_ = 0;
  double weight_sum_ = 0;
  std::vector<std::uint8_t> valid_;
  std::vector<int> invalid_;  ///< frames that start no full window, ascending
  std::vector<int> take_;
  Features<float> single_;
  Features<double> double_;
  std::vector<double> self_;     ///< per window: sum w |q - centroid|^2 (y about the mean pose)
  std::vector<double> energy_;   ///< per window: the squared size of its GEMM operands
  std::vector<double> pa_, qb_;  ///< per window: the mean-pose terms of the dot and cross sums
  std::vector<float> limit_;     ///< per window: kRefineRatio * energy (-inf where invalid)
  // Per-thread scan buffers kept between scans (scan_distances is const and may run on
  // several threads at once, hence the lock).
  std::unique_ptr<ScanScratch> take_scratch() const;
  void give_scratch(std::unique_ptr<ScanScratch> s) const;
  mutable std::mutex scratch_mutex_;
  mutable std::vector<std::unique_ptr<ScanScratch>> scratch_;
};

struct LocalMinimum {
  int i = 0, j = 0;  ///< window starts, i < j
  float distance = 0;
};

/// Counts of distances in 32 logarithmic bins per octave (bin = top bits of the float).
struct DistanceHistogram {
  std::vector<std::uint64_t> counts;
  std::uint64_t total = 0;
  void merge(const DistanceHistogram& o);
  /// Counts n more distances d (the bins are made on first use).
  void add(float d, std::uint64_t n = 1);
  /// The distance below which a fraction q of the counted pairs lie (to within 1/32 octave).
  double quantile(double q) const;
  /// The fraction of the counted pairs below distance d (the inverse of quantile, to within the
  /// same bins).
  double fraction_below(double d) const;
};

struct ScanParams {
  /// Pairs of the same take closer than this many frames are trivial: they take part in the
  /// local-minimum test but are neither candidates nor counted in the histogram.
  int trivial_gap = 30;
  int tile = 384;         ///< window starts per tile side (384 measured best here: 256 and 512 are 5-10 % slower)
  int threads = 0;        ///< 0: all hardware threads
  int image_size = 1024;  ///< side of the min-pooled display image (at most the frame count)
  /// Local minima above this are dropped (infinite: keep all).
  float keep_below = std::numeric_limits<float>::infinity();
};

struct DistanceScan {
  int frames = 0, window = 0;
  std::vector<LocalMinimum> minima;  ///< non-trivial local minima, i < j, sorted by (i, j)
  DistanceHistogram histogram;       ///< all non-trivial pairs i < j with valid windows
  int image_size = 0;                ///< image is image_size^2, row-major, symmetric
  std::vector<float> image;          ///< min of D over each pixel's block (+inf where none valid)
  std::uint64_t pairs = 0;           ///< pairs computed (tiles i <= j, incl. their halos)
  std::uint64_t refined = 0;         ///< of those, recomputed in double precision

  /// The minima's distances, ascending (what the distance view counts candidates with).
  std::vector<float> sorted_minimum_distances() const;
};

/// D over all pairs of valid windows, tile by tile on `threads` threads. `progress(done, total)`
/// (tiles) is called from worker threads; returning false cancels (throws Cancelled).
DistanceScan scan_distances(const DistanceEngine& engine, const ScanParams& params,
                            const std::function<bool(std::size_t, std::size_t)>& progress = {});

}  // namespace mg
