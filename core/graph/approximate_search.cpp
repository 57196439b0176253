#include "core/graph/approximate_search.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include "core/base/error.h"
#include "core/base/parallel.h"
#include "core/base/random.h"

namespace mg {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr float kInf = std::numeric_limits<float>::infinity();

// Pairs (a, b), a < b, closer than the trivial gap inside one take are not candidates.
struct Trivial {
  const DistanceEngine& engine;
  int gap;
  bool operator()(int a, int b) const {
    if (a > b) std::swap(a, b);
    return b < std::min(a + std::max(1, gap), engine.take_end(a));
  }
};

std::vector<int> valid_windows(const DistanceEngine& engine) {
  std::vector<int> v;
  for (int i = 0; i < engine.frames(); ++i)
    if (engine.valid(i)) v.push_back(i);
  return v;
}

// ---- the pose features ----

struct Features {
  int dim = 0;
  std::vector<int> window;  ///< per row: the window start
  std::vector<float> data;  ///< rows x dim
};

// A window's points at its first, middle and last frame: the complex layout about the window's
// ground-plane centroid and the heights, both scaled by the square roots of the weights.
class WindowSampler {
 public:
  explicit WindowSampler(const DistanceEngine& e) : e_(e) {
    const int k = e.window();
    frames_ = {0};
    if ((k - 1) / 2 > 0) frames_.push_back((k - 1) / 2);
    if (k - 1 > frames_.back()) frames_.push_back(k - 1);
    const auto w = e.window_weights();
    root_w_.resize(static_cast<std::size_t>(e.points()));
    for (int p = 0; p < e.points(); ++p) root_w_[ix(p)] = std::sqrt(std::max(0.0f, w[ix(p)]));
  }
  int size() const { return static_cast<int>(frames_.size()) * e_.points(); }
  void sample(int i, Eigen::VectorXcd& c, Eigen::VectorXd& y) const {
    thread_local std::vector<Eigen::Vector3f> pts;
    e_.window_points(i, pts);
    const int J = e_.points();
    c.resize(size());
    y.resize(size());
    double sw = 0, sx = 0, sz = 0;
    for (const int frame : frames_)
      for (int p = 0; p < J; ++p) {
        const auto& q = pts[ix(frame) * J + p];
        const double w = static_cast<double>(root_w_[ix(p)]) * root_w_[ix(p)];
        sw += w;
        sx += w * q.x();
        sz += w * q.z();
      }
    const double cx = sw > 0 ? sx / sw : 0, cz = sw > 0 ? sz / sw : 0;
    for (std::size_t f = 0; f < frames_.size(); ++f)
      for (int p = 0; p < J; ++p) {
        const auto& q = pts[ix(frames_[f]) * J + p];
        const double r = root_w_[ix(p)];
        const auto at = static_cast<Eigen::Index>(f * static_cast<std::size_t>(J) + static_cast<std::size_t>(p));
        c[at] = {r * (q.x() - cx), r * (q.z() - cz)};
        y[at] = r * q.y();
      }
  }

 private:
  const DistanceEngine& e_;
  std::vector<int> frames_;
  std::vector<float> root_w_;
};

Features make_features(const DistanceEngine& engine, const std::vector<int>& windows, int components,
                       unsigned threads) {
  const WindowSampler sampler(engine);
  const int P = sampler.size();
  const int mc = std::clamp(components, 1, P), my = std::clamp(components, 1, P);
  // Principal components from up to 20,000 windows spread over the database.
  const std::size_t n = windows.size(), step = std::max<std::size_t>(1, n / 20000);
  Eigen::MatrixXcd H = Eigen::MatrixXcd::Zero(P, P);
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(P, P);
  Eigen::VectorXd mean_y = Eigen::VectorXd::Zero(P);
  Eigen::VectorXcd c;
  Eigen::VectorXd y;
  std::size_t used = 0;
  for (std::size_t r = 0; r < n; r += step, ++used) {
    sampler.sample(windows[r], c, y);
    H.selfadjointView<Eigen::Lower>().rankUpdate(c);
    mean_y += y;
  }
  mean_y /= static_cast<double>(std::max<std::size_t>(1, used));
  for (std::size_t r = 0; r < n; r += step) {
    sampler.sample(windows[r], c, y);
    y -= mean_y;
    Y.selfadjointView<Eigen::Lower>().rankUpdate(y);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eh(H.selfadjointView<Eigen::Lower>());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ey(Y.selfadjointView<Eigen::Lower>());
  // Eigenvalues ascend: the leading components are the last columns.
  const Eigen::MatrixXcd Vc = eh.eigenvectors().rightCols(mc).rowwise().reverse();
  const Eigen::MatrixXd Vy = ey.eigenvectors().rightCols(my).rowwise().reverse();

  Features f;
  f.dim = 1 + 2 * (mc - 1) + my;
  f.window = windows;
  f.data.resize(n * static_cast<std::size_t>(f.dim));
  parallel_for(
      n,
      [&](std::size_t r) {
        thread_local Eigen::VectorXcd cc;
        thread_local Eigen::VectorXd yy;
        sampler.sample(windows[r], cc, yy);
        const Eigen::VectorXcd a = Vc.adjoint() * cc;
        const Eigen::VectorXd b = Vy.transpose() * (yy - mean_y);
        // The heading: the first coefficient's phase, taken out of all of them.
        const std::complex<double> turn = std::abs(a[0]) > 0 ? std::conj(a[0]) / std::abs(a[0]) : 1.0;
        float* out = f.data.data() + r * static_cast<std::size_t>(f.dim);
        int d = 0;
        out[d++] = static_cast<float>(std::abs(a[0]));
        for (int m = 1; m < mc; ++m) {
          const std::complex<double> z = a[m] * turn;
          out[d++] = static_cast<float>(z.real());
          out[d++] = static_cast<float>(z.imag());
        }
        for (int m = 0; m < my; ++m) out[d++] = static_cast<float>(b[m]);
      },
      threads);
  return f;
}

// ---- the index ----

struct FeatureRows {
  const Features& f;
  std::size_t kdtree_get_point_count() const { return f.window.size(); }
  float kdtree_get_pt(std::size_t row, std::size_t d) const {
    return f.data[row * static_cast<std::size_t>(f.dim) + d];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FeatureRows>, FeatureRows, -1,
                                                 std::uint32_t>;

// The k nearest rows whose windows make a non-trivial pair with the query's, at most one per
// stretch of `spread` frames: a valley of D runs along time, and without this the k nearest
// would be a few frames of the same one or two valleys (nanoflann's result set protocol: the
// tree offers every row closer than worstDist()).
class NearestNonTrivial {
 public:
  using DistanceType = float;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;
  NearestNonTrivial(std::size_t capacity, int query, int spread, float radius, const Features& f,
                    const Trivial& trivial)
      : cap_(capacity),
        query_(query),
        spread_(std::max(1, spread)),
        radius_(radius),
        f_(f),
        trivial_(trivial),
        dist_(capacity, kInf),
        row_(capacity, 0) {}
  std::size_t size() const { return count_; }
  bool full() const { return count_ == cap_; }
  float worstDist() const { return std::min(radius_, dist_[cap_ - 1]); }
  bool addPoint(float d, std::uint32_t row) {
    if (d > radius_) return true;
    const int j = f_.window[row];
    if (trivial_(query_, j)) return true;
    // One of the same stretch already: keep the nearer, in its place.
    std::size_t at = count_;
    for (std::size_t k = 0; k < count_; ++k)
      if (f_.window[row_[k]] / spread_ == j / spread_) {
        if (d >= dist_[k]) return true;
        at = k;
        break;
      }
    if (at == count_) {
      if (count_ == cap_) {
        if (d >= dist_[cap_ - 1]) return true;
        at = cap_ - 1;
      } else {
        ++count_;
      }
    }
    for (; at > 0 && dist_[at - 1] > d; --at) {
      dist_[at] = dist_[at - 1];
      row_[at] = row_[at - 1];
    }
    dist_[at] = d;
    row_[at] = row;
    return true;
  }
  std::uint32_t row(std::size_t k) const { return row_[k]; }

 private:
  std::size_t cap_, count_ = 0;
  int query_, spread_;
  float radius_;
  const Features& f_;
  const Trivial& trivial_;
  std::vector<float> dist_;
  std::vector<std::uint32_t> row_;
};

// ---- the descent ----

// Exact D over the whole matrix with the scan's conventions (+inf outside the database and for
// invalid windows, symmetric), memoised for one block of queries.
class ExactD {
 public:
  explicit ExactD(const DistanceEngine& e) : e_(e) {}
  float operator()(int a, int b) {
    if (a > b) std::swap(a, b);
    if (a < 0 || b >= e_.frames() || !e_.valid(a) || !e_.valid(b)) return kInf;
    if (a == b) return 0;
    const auto [it, fresh] = memo_.try_emplace(key(a, b), 0.0f);
    if (fresh) {
      it->second = static_cast<float>(e_.pair(a, b).distance);
      ++evaluated;
    }
    return it->second;
  }
  static std::uint64_t key(int a, int b) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
  }
  void clear() { memo_.clear(); }
  std::uint64_t evaluated = 0;

 private:
  const DistanceEngine& e_;
  std::unordered_map<std::uint64_t, float> memo_;
};

// Steepest descent on D from (a, b) to the local minimum the scan would report there: below
// the neighbours before it in raster order, not above those after. Pairs walked through are
// remembered with where they lead, so later walks through them stop at once.
class Descent {
 public:
  Descent(ExactD& d, const Trivial& trivial, float limit) : d_(d), trivial_(trivial), limit_(limit) {}
  /// The minimum reached, if it is non-trivial and at or below the limit.
  std::optional<LocalMinimum> from(int a, int b) {
    path_.clear();
    std::optional<LocalMinimum> found;
    for (int step = 0; step < 100000; ++step) {
      if (a >= b || trivial_(a, b)) break;  // into the band by the diagonal: no candidate there
      const std::uint64_t here = ExactD::key(a, b);
      if (const auto it = leads_.find(here); it != leads_.end()) {
        found = it->second;
        break;
      }
      path_.push_back(here);
      const float v = d_(a, b);
      // Neighbours in raster order: four before (row above, and the left one), four after.
      static constexpr int kStep[8][2] = {{-1, -1}, {-1, 0}, {-1, 1}, {0, -1}, {0, 1}, {1, -1}, {1, 0}, {1, 1}};
      float before = kInf, after = kInf, low = kInf;
      int best = -1;
      for (int n = 0; n < 8; ++n) {
        const float w = d_(a + kStep[n][0], b + kStep[n][1]);
        (n < 4 ? before : after) = std::min(n < 4 ? before : after, w);
        if (w < low) {  // ties: the first in raster order
          low = w;
          best = n;
        }
      }
      if (v < before && v <= after) {
        if (v <= limit_) found = LocalMinimum{a, b, v};
        break;
      }
      if (best < 0) break;  // nothing finite around: no valley to follow
      a += kStep[best][0];
      b += kStep[best][1];
    }
    for (const auto p : path_) leads_[p] = found;
    return found;
  }
  void clear() { leads_.clear(); }

 private:
  ExactD& d_;
  const Trivial& trivial_;
  float limit_;
  std::vector<std::uint64_t> path_;
  std::unordered_map<std::uint64_t, std::optional<LocalMinimum>> leads_;
};

}  // namespace

namespace {

struct SampledPair {
  int a = 0, b = 0;
  float d = 0;
};

// `pairs` random non-trivial pairs of valid windows with their exact D, and how many
// non-trivial pairs the database has. Fixed blocks with their own seeds: the same pairs whatever
// the threads.
std::vector<SampledPair> sample_pairs(const DistanceEngine& engine, int trivial_gap, std::size_t pairs,
                                      std::uint64_t seed, unsigned threads, double* nontrivial) {
  const std::vector<int> v = valid_windows(engine);
  const Trivial trivial{engine, trivial_gap};
  *nontrivial = 0;
  if (v.size() < 2 || pairs == 0) return {};
  // All pairs, less each window's trivial followers.
  std::vector<int> valid_before(static_cast<std::size_t>(engine.frames()) + 1, 0);
  for (int i = 0; i < engine.frames(); ++i) valid_before[ix(i) + 1] = valid_before[ix(i)] + (engine.valid(i) ? 1 : 0);
  double n = 0.5 * static_cast<double>(v.size()) * static_cast<double>(v.size() - 1);
  for (int i : v) {
    const int end = std::min(i + std::max(1, trivial_gap), engine.take_end(i));
    n -= valid_before[ix(end)] - valid_before[ix(i) + 1];
  }
  *nontrivial = std::max(0.0, n);
  if (n < 1) return {};
  constexpr std::size_t kBlock = 4096;
  const std::size_t blocks = (pairs + kBlock - 1) / kBlock;
  std::vector<SampledPair> out(pairs);
  std::vector<std::uint8_t> ok(pairs, 0);
  parallel_for(
      blocks,
      [&](std::size_t b) {
        SeededRandom rng(seed ^ (0x9E3779B97F4A7C15ull * (b + 1)));
        for (std::size_t s = b * kBlock; s < std::min(pairs, (b + 1) * kBlock); ++s) {
          int a = 0, c = 0;
          for (int tries = 0; tries < 1000; ++tries) {
            a = v[rng.below(v.size())];
            c = v[rng.below(v.size())];
            if (a != c && !trivial(a, c)) break;
          }
          if (a == c || trivial(a, c)) continue;
          if (a > c) std::swap(a, c);
          out[s] = {a, c, static_cast<float>(engine.pair(a, c).distance)};
          ok[s] = 1;
        }
      },
      threads, 1);
  std::size_t kept = 0;
  for (std::size_t s = 0; s < pairs; ++s)
    if (ok[s]) out[kept++] = out[s];
  out.resize(kept);
  return out;
}

DistanceHistogram histogram_of(const std::vector<SampledPair>& samples, double nontrivial) {
  DistanceHistogram sampled, out;
  for (const auto& p : samples) sampled.add(p.d);
  if (sampled.total == 0) return out;
  const double scale = nontrivial / static_cast<double>(sampled.total);
  out.counts.assign(sampled.counts.size(), 0);
  for (std::size_t b = 0; b < sampled.counts.size(); ++b) {
    out.counts[b] = static_cast<std::uint64_t>(std::llround(static_cast<double>(sampled.counts[b]) * scale));
    out.total += out.counts[b];
  }
  return out;
}

}  // namespace

DistanceHistogram sample_histogram(const DistanceEngine& engine, int trivial_gap, std::size_t pairs, std::uint64_t seed,
                                   unsigned threads) {
  double nontrivial = 0;
  const auto samples = sample_pairs(engine, trivial_gap, pairs, seed, threads, &nontrivial);
  return histogram_of(samples, nontrivial);
}

DistanceScan approximate_scan(const DistanceEngine& engine, const ScanParams& scan, double threshold, double quantile,
                              const ApproximateParams& params, ApproximateStats* stats,
                              const std::function<bool(std::size_t, std::size_t)>& progress) {
  if (params.neighbours < 1) throw InvalidArgument("the approximate search needs at least 1 neighbour per window");
  ApproximateStats st;
  DistanceScan out;
  out.frames = engine.frames();
  out.window = engine.window();
  const Trivial trivial{engine, scan.trivial_gap};

  auto t = Clock::now();
  double nontrivial = 0;
  const std::vector<SampledPair> samples =
      sample_pairs(engine, scan.trivial_gap, params.sample_pairs, params.seed, params.threads, &nontrivial);
  out.histogram = histogram_of(samples, nontrivial);
  st.sample_s = since(t);
  st.threshold = threshold > 0 ? threshold : out.histogram.quantile(quantile);
  const auto limit = static_cast<float>(st.threshold * (1 + 1e-4));  // as select_candidates takes them

  t = Clock::now();
  const std::vector<int> windows = valid_windows(engine);
  const Features f = make_features(engine, windows, params.components, params.threads);
  st.dimensions = f.dim;
  st.features_s = since(t);
  if (windows.size() < 2) {
    if (stats) *stats = st;
    return out;
  }

  t = Clock::now();
  const FeatureRows rows{f};
  const Tree tree(static_cast<std::size_t>(f.dim), rows, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  st.index_s = since(t);

  // How far apart in feature space the pairs within the threshold are: the sampled pairs at or
  // below it (at least the 1,000 closest, for a threshold few random pairs fall under), their
  // feature distances' 99th percentile, times the margin. A window's seeds are its neighbours
  // within that radius, up to `neighbours` of them.
  std::vector<int> row_of(static_cast<std::size_t>(engine.frames()), -1);
  for (std::size_t r = 0; r < windows.size(); ++r) row_of[ix(windows[r])] = static_cast<int>(r);
  std::vector<SampledPair> close = samples;
  std::sort(close.begin(), close.end(), [](const SampledPair& x, const SampledPair& y) { return x.d < y.d; });
  std::size_t within = 0;
  while (within < close.size() && close[within].d <= st.threshold) ++within;
  close.resize(std::min(close.size(), std::max<std::size_t>(within, 1000)));
  std::vector<float> gaps;
  for (const auto& p : close) {
    const float* x = f.data.data() + static_cast<std::size_t>(row_of[ix(p.a)]) * static_cast<std::size_t>(f.dim);
    const float* y = f.data.data() + static_cast<std::size_t>(row_of[ix(p.b)]) * static_cast<std::size_t>(f.dim);
    float g = 0;
    for (int d = 0; d < f.dim; ++d) g += (x[d] - y[d]) * (x[d] - y[d]);
    gaps.push_back(g);
  }
  float radius = std::numeric_limits<float>::max();
  if (!gaps.empty()) {
    const auto at = gaps.begin() + static_cast<std::ptrdiff_t>(std::min(gaps.size() - 1, gaps.size() * 99 / 100));
    std::nth_element(gaps.begin(), at, gaps.end());
    radius = static_cast<float>(*at * params.radius_factor);
  }
  st.radius = radius;

  // Blocks of consecutive windows: neighbouring queries descend into the same valleys, so each
  // block keeps its distances and walks.
  t = Clock::now();
  constexpr std::size_t kBlock = 512;
  const std::size_t blocks = (windows.size() + kBlock - 1) / kBlock;
  std::vector<std::vector<LocalMinimum>> found(blocks);
  std::atomic<std::uint64_t> seeds{0}, evaluated{0};
  std::atomic<std::size_t> done{0};
  std::atomic<bool> cancelled{false};
  const auto neighbours = static_cast<std::size_t>(params.neighbours);
  const auto seed_limit = static_cast<float>(params.seed_factor * st.threshold);
  parallel_for(
      blocks,
      [&](std::size_t b) {
        if (cancelled) return;
        ExactD d(engine);
        Descent walk(d, trivial, limit);
        std::uint64_t block_seeds = 0;
        const std::size_t r1 = std::min(windows.size(), (b + 1) * kBlock);
        for (std::size_t r = b * kBlock; r < r1; ++r) {
          const int i = windows[r];
          NearestNonTrivial near(neighbours, i, engine.window(), radius, f, trivial);
          tree.findNeighbors(near, f.data.data() + r * static_cast<std::size_t>(f.dim), nanoflann::SearchParams());
          for (std::size_t k = 0; k < near.size(); ++k) {
            const int j = f.window[near.row(k)];
            const int a = std::min(i, j), c = std::max(i, j);
            if (d(a, c) > seed_limit) continue;
            ++block_seeds;
            if (const auto m = walk.from(a, c)) found[b].push_back(*m);
          }
        }
        seeds += block_seeds;
        evaluated += d.evaluated;
        const std::size_t now = done.fetch_add(r1 - b * kBlock) + (r1 - b * kBlock);
        if (progress && !progress(now, windows.size())) cancelled = true;
      },
      params.threads, 1);
  if (cancelled) throw Cancelled();
  for (auto& v : found) out.minima.insert(out.minima.end(), v.begin(), v.end());
  std::sort(out.minima.begin(), out.minima.end(),
            [](const LocalMinimum& x, const LocalMinimum& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  out.minima.erase(std::unique(out.minima.begin(), out.minima.end(),
                               [](const LocalMinimum& x, const LocalMinimum& y) { return x.i == y.i && x.j == y.j; }),
                   out.minima.end());
  st.search_s = since(t);
  st.queries = windows.size();
  st.seeds = seeds;
  st.evaluated = evaluated + samples.size();
  out.pairs = st.evaluated;
  if (stats) *stats = st;
  return out;
}

}  // namespace mg
