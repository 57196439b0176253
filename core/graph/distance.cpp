#include "core/graph/distance.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <thread>
#include <type_traits>

#include <cblas.h>

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

void gemm_nt(int m, int n, int k, const float* a, int lda, const float* b, int ldb, float* c, int ldc) {
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, m, n, k, 1.f, a, lda, b, ldb, 0.f, c, ldc);
}
void gemm_nt(int m, int n, int k, const double* a, int lda, const double* b, int ldb, double* c, int ldc) {
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, m, n, k, 1.0, a, lda, b, ldb, 0.0, c, ldc);
}

// Per window row: the sums along the diagonal of the three frame Gram matrices over the k
// window frames, kept in double and carried from row to row (row a + 1 is row a shifted by one
// column, less the frame that leaves, plus the one that enters: two additions a value instead of
// k), then the closed-form optimum D = S_i + S_j - 2 Y - 2 sqrt(P^2 + Q^2).
struct RowTerms {
  double self, pa, qb;
  const double *self_cols, *pa_cols, *qb_cols;
};

// run[b] = sum over m < k of g[m][b + m], directly.
template <typename T>
inline __attribute__((always_inline)) void diagonal_start(const T* __restrict g, int ldg, int k, int n,
                                                          double* __restrict run) {
  std::fill_n(run, n, 0.0);
  for (int m = 0; m < k; ++m) {
    const T* __restrict r = g + static_cast<std::ptrdiff_t>(m) * ldg + m;
    for (int b = 0; b < n; ++b) run[b] += static_cast<double>(r[b]);
  }
}

// From the sums of row a (prev) to those of row a + 1 (next); g points at row a of the Gram.
template <typename T>
inline __attribute__((always_inline)) void diagonal_step(const T* __restrict g, int ldg, int k, int n,
                                                         const double* __restrict prev, double* __restrict next) {
  const T* __restrict leave = g;                                                   // g[a][b - 1]
  const T* __restrict enter = g + static_cast<std::ptrdiff_t>(k) * ldg + (k - 1);  // g[a + k][b + k - 1]
  for (int b = 1; b < n; ++b) next[b] = prev[b - 1] - static_cast<double>(leave[b - 1]) + static_cast<double>(enter[b]);
  double first = 0;  // column 0 has no left neighbour: summed directly
  for (int m = 0; m < k; ++m) first += static_cast<double>(g[static_cast<std::ptrdiff_t>(m + 1) * ldg + m]);
  next[0] = first;
}

template <typename T>
inline __attribute__((always_inline)) void advance_row_impl(const T* gp, const T* gq, const T* gy, int ldg, int ldy,
                                                            int k, int n, bool start, const double* prev, double* next,
                                                            const T* kp, const T* kq, const RowTerms* t,
                                                            double* __restrict scratch, float* __restrict out) {
  for (int c = 0; c < 3; ++c) {
    const T* g = c == 0 ? gp : c == 1 ? gq : gy;
    const int ld = c == 2 ? ldy : ldg;
    if (start)
      diagonal_start(g, ld, k, n, next + c * n);
    else
      diagonal_step(g - ld, ld, k, n, prev + c * n, next + c * n);  // g is row a + 1; the step starts at row a
  }
  if (!t) return;  // a row without a window: only the running sums matter
  const double* __restrict wp = next;
  const double* __restrict wq = next + n;
  const double* __restrict wy = next + 2 * n;
  const double* __restrict sc = t->self_cols;
  const double* __restrict pc = t->pa_cols;
  const double* __restrict qc = t->qb_cols;
  const T* __restrict kpp = kp;
  const T* __restrict kqq = kq;
  double* __restrict wk = scratch;  // the centroid-path terms, widened in a loop of their own
  for (int b = 0; b < n; ++b) wk[b] = static_cast<double>(kpp[b]);
  for (int b = 0; b < n; ++b) wk[n + b] = static_cast<double>(kqq[b]);
  const double self = t->self, pa = t->pa, qb = t->qb;
  // Written as GCC 12 vectorises it: all in double, the clamp as a conditional, then narrowed
  // in a loop of its own.
  double* __restrict dd = scratch + 2 * n;
  for (int b = 0; b < n; ++b) {
    const double p = wp[b] + wk[b] + pa + pc[b];
    const double q = wq[b] + wk[n + b] + qb - qc[b];
    const double d = self + sc[b] - 2.0 * wy[b] - 2.0 * __builtin_sqrt(p * p + q * q);
    dd[b] = d < 0.0 ? 0.0 : d;
  }
  for (int b = 0; b < n; ++b) out[b] = static_cast<float>(dd[b]);
}

// Built for several instruction sets; the loader picks the best this processor has.
__attribute__((target_clones("avx512f", "avx2", "default"))) void advance_row(
    const float* gp, const float* gq, const float* gy, int ldg, int ldy, int k, int n, bool start, const double* prev,
    double* next, const float* kp, const float* kq, const RowTerms* t, double* scratch, float* out) {
  advance_row_impl(gp, gq, gy, ldg, ldy, k, n, start, prev, next, kp, kq, t, scratch, out);
}
__attribute__((target_clones("avx512f", "avx2", "default"))) void advance_row(const double* gp, const double* gq,
                                                                              const double* gy, int ldg, int ldy, int k,
                                                                              int n, bool start, const double* prev,
                                                                              double* next, const double* kp,
                                                                              const double* kq, const RowTerms* t,
                                                                              double* scratch, float* out) {
  advance_row_impl(gp, gq, gy, ldg, ldy, k, n, start, prev, next, kp, kq, t, scratch, out);
}

}  // namespace

DistanceEngine::DistanceEngine(const Database& db, int window)
    : db_(&db), frames_(db.frames), k_(window), points_(db.point_count()) {
  if (window < 1) throw InvalidArgument("distance window must be at least 1 frame");
  if (frames_ < 1 || points_ < 1) throw InvalidArgument("distance needs a database with frames and points");
  const int J = points_, k = k_;
  const auto N = static_cast<std::size_t>(frames_);
  const auto uJ = static_cast<std::size_t>(J), uk = static_cast<std::size_t>(k);
  const std::size_t padded = N + uk + 2;  // rows read past the last frame are zero

  std::vector<double> w(uJ), sw(uJ);
  for (std::size_t p = 0; p < uJ; ++p) {
    w[p] = std::max(0.0, static_cast<double>(db.weights[p]));
    sw[p] = std::sqrt(w[p]);
    weight_sum_ += w[p];
  }
  if (!(weight_sum_ > 0)) throw InvalidArgument("distance needs positive point weights");

  valid_.assign(N, 0);
  take_.assign(N, 0);
  for (std::size_t t = 0; t < db.takes.size(); ++t) {
    const auto& take = db.takes[t];
    for (int f = 0; f < take.frames; ++f) {
      take_[ix(take.first + f)] = static_cast<int>(t);
      if (f + k <= take.frames) valid_[ix(take.first + f)] = 1;
    }
  }

  // Each frame about its own ground-plane centroid, then the mean of those poses (per point,
  // in world heading). Offsets from the mean pose are what the GEMM multiplies; the mean
  // pose's own terms are per-frame scalars kept in double.
  std::vector<Eigen::Vector2d> centroid(N);
  std::vector<Eigen::Vector3d> local(N * uJ), mean(uJ, Eigen::Vector3d::Zero());
  for (std::size_t f = 0; f < N; ++f) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (std::size_t p = 0; p < uJ; ++p) {
      const auto& q = db.point(static_cast<int>(f), static_cast<int>(p));
      c += w[p] * Eigen::Vector2d(q.x(), q.z());
    }
    c /= weight_sum_;
    centroid[f] = c;
    for (std::size_t p = 0; p < uJ; ++p) {
      const auto& q = db.point(static_cast<int>(f), static_cast<int>(p));
      local[f * uJ + p] = Eigen::Vector3d(q.x() - c.x(), q.y(), q.z() - c.y());
      mean[p] += local[f * uJ + p];
    }
  }
  for (auto& m : mean) m /= static_cast<double>(N);

  Features<double>& d = double_;
  d.xz.assign(padded * 2 * uJ, 0.0);
  d.v.assign(padded * 2 * uJ, 0.0);
  d.y.assign(padded * uJ, 0.0);
  std::vector<double> frame_self(N), frame_energy(N), alpha(N), beta(N);
  double mean_norm = 0;
  for (std::size_t p = 0; p < uJ; ++p) mean_norm += w[p] * (mean[p].x() * mean[p].x() + mean[p].z() * mean[p].z());
  for (std::size_t f = 0; f < N; ++f) {
    double s = 0, en = 0, al = 0, be = 0;
    for (std::size_t p = 0; p < uJ; ++p) {
      const Eigen::Vector3d& u = local[f * uJ + p];
      const double ax = u.x() - mean[p].x(), az = u.z() - mean[p].z(), ay = u.y() - mean[p].y();
      s += w[p] * (u.x() * u.x() + u.z() * u.z() + ay * ay);
      en += w[p] * (ax * ax + az * az + ay * ay);
      al += w[p] * (ax * mean[p].x() + az * mean[p].z());
      be += w[p] * (ax * mean[p].z() - az * mean[p].x());
      const std::size_t o = f * 2 * uJ + 2 * p;
      d.xz[o] = sw[p] * ax;
      d.xz[o + 1] = sw[p] * az;
      d.v[o] = sw[p] * az;
      d.v[o + 1] = -sw[p] * ax;
      d.y[f * uJ + p] = sw[p] * ay;
    }
    frame_self[f] = s;
    frame_energy[f] = en;
    alpha[f] = al;
    beta[f] = be;
  }

  // Per window: the centroid path about its own mean (scaled by sqrt(W)), the total squared
  // spread, the operand energy and the window sums of the mean-pose terms.
  d.e.assign(padded * 2 * uk, 0.0);
  d.f.assign(padded * 2 * uk, 0.0);
  self_.assign(padded, 0.0);
  energy_.assign(padded, 0.0);
  pa_.assign(padded, 0.0);
  qb_.assign(padded, 0.0);
  const double rw = std::sqrt(weight_sum_);
  for (std::size_t i = 0; i < N; ++i) {
    if (!valid_[i]) continue;
    Eigen::Vector2d cm = Eigen::Vector2d::Zero();
    double s = 0, en = 0, al = 0, be = 0;
    for (std::size_t m = 0; m < uk; ++m) {
      cm += centroid[i + m];
      s += frame_self[i + m];
      en += frame_energy[i + m];
      al += alpha[i + m];
      be += beta[i + m];
    }
    cm /= k;
    for (std::size_t m = 0; m < uk; ++m) {
      const Eigen::Vector2d dc = centroid[i + m] - cm;
      s += weight_sum_ * dc.squaredNorm();
      en += weight_sum_ * dc.squaredNorm();
      const std::size_t o = i * 2 * uk + 2 * m;
      d.e[o] = rw * dc.x();
      d.e[o + 1] = rw * dc.y();
      d.f[o] = rw * dc.y();
      d.f[o + 1] = -rw * dc.x();
    }
    self_[i] = s;
    energy_[i] = en;
    pa_[i] = al + 0.5 * k * mean_norm;
    qb_[i] = be;
  }
  for (std::size_t i = 0; i < N; ++i)
    if (!valid_[i]) invalid_.push_back(static_cast<int>(i));
  limit_.assign(padded, -std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < N; ++i)
    if (valid_[i]) limit_[i] = static_cast<float>(kRefineRatio * energy_[i]);
  auto to_float = [](const std::vector<double>& x) { return std::vector<float>(x.begin(), x.end()); };
  single_ = {to_float(d.xz), to_float(d.v), to_float(d.y), to_float(d.e), to_float(d.f)};
}

int DistanceEngine::take_end(int i) const {
  const auto& t = db_->takes[ix(take_of(i))];
  return t.first + t.frames;
}

void DistanceEngine::window_points(int i, std::vector<Eigen::Vector3f>& out) const {
  if (!valid(i)) throw InvalidArgument("frame " + std::to_string(i) + " does not start a full window inside one take");
  out.resize(static_cast<std::size_t>(k_) * points_);
  for (int m = 0; m < k_; ++m)
    for (int p = 0; p < points_; ++p) out[ix(m) * points_ + p] = db_->point(i + m, p);
}

std::vector<float> DistanceEngine::window_weights() const {
  std::vector<float> w(static_cast<std::size_t>(k_) * points_);
  for (int m = 0; m < k_; ++m)
    for (int p = 0; p < points_; ++p) w[ix(m) * points_ + p] = db_->weights[ix(p)];
  return w;
}

Alignment DistanceEngine::pair(int i, int j) const {
  // Each thread's buffers, kept between calls: the build asks for a pair per candidate and per
  // merged transition, hundreds of thousands of them.
  thread_local std::vector<Eigen::Vector3f> a, b;
  thread_local std::vector<float> w;
  window_points(i, a);
  window_points(j, b);
  w.resize(a.size());
  for (int m = 0; m < k_; ++m)
    for (int p = 0; p < points_; ++p) w[ix(m) * points_ + p] = db_->weights[ix(p)];
  return align_point_clouds(a.data(), b.data(), w.data(), static_cast<int>(w.size()));
}

template <typename T>
void grow(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

// The GEMM calls and scratch space for one tile in one precision; one per thread.
template <typename T>
class DistanceTileWorker {
 public:
  DistanceTileWorker(const DistanceEngine& e, const DistanceEngine::Features<T>& f) : e_(e), f_(f) {}

  /// D for window starts [ra, rb) x [ca, cb) into out (row-major, ldo columns).
  void compute(int ra, int rb, int ca, int cb, float* out, int ldo) {
    const int J = e_.points_, k = e_.k_;
    const int nr = rb - ra, nc = cb - ca;
    const int fr = nr + k - 1, fc = nc + k - 1;  // frames under the windows
    // Grow only: shrinking and regrowing would clear the buffers for every edge tile.
    grow(gpq_, 2 * static_cast<std::size_t>(fr) * fc);
    grow(gy_, static_cast<std::size_t>(fr) * fc);
    grow(kpq_, 2 * static_cast<std::size_t>(nr) * nc);
    grow(bx_, 2 * static_cast<std::size_t>(fc) * 2 * J);
    grow(be_, 2 * static_cast<std::size_t>(nc) * 2 * k);
    grow(run_, 6 * static_cast<std::size_t>(nc));
    grow(scratch_, 3 * static_cast<std::size_t>(nc));
    const T* xr = f_.xz.data() + static_cast<std::size_t>(ra) * 2 * J;
    const T* xc = f_.xz.data() + static_cast<std::size_t>(ca) * 2 * J;
    const T* vc = f_.v.data() + static_cast<std::size_t>(ca) * 2 * J;
    const T* yr = f_.y.data() + static_cast<std::size_t>(ra) * J;
    const T* yc = f_.y.data() + static_cast<std::size_t>(ca) * J;
    // The dot and cross products share their left operand: one GEMM against both right ones
    // stacked (the left panel is packed once), P in the first fc columns, Q in the next.
    std::copy_n(xc, static_cast<std::size_t>(fc) * 2 * J, bx_.data());
    std::copy_n(vc, static_cast<std::size_t>(fc) * 2 * J, bx_.data() + static_cast<std::size_t>(fc) * 2 * J);
    gemm_nt(fr, 2 * fc, 2 * J, xr, 2 * J, bx_.data(), 2 * J, gpq_.data(), 2 * fc);
    gemm_nt(fr, fc, J, yr, J, yc, J, gy_.data(), fc);
    const T* er = f_.e.data() + static_cast<std::size_t>(ra) * 2 * k;
    const T* ec = f_.e.data() + static_cast<std::size_t>(ca) * 2 * k;
    const T* fcw = f_.f.data() + static_cast<std::size_t>(ca) * 2 * k;
    std::copy_n(ec, static_cast<std::size_t>(nc) * 2 * k, be_.data());
    std::copy_n(fcw, static_cast<std::size_t>(nc) * 2 * k, be_.data() + static_cast<std::size_t>(nc) * 2 * k);
    gemm_nt(nr, 2 * nc, 2 * k, er, 2 * k, be_.data(), 2 * k, kpq_.data(), 2 * nc);
    double* run[2] = {run_.data(), run_.data() + 3 * static_cast<std::size_t>(nc)};
    for (int a = 0; a < nr; ++a) {
      float* row = out + static_cast<std::size_t>(a) * ldo;
      const auto i = static_cast<std::size_t>(ra + a);
      const std::size_t g = static_cast<std::size_t>(a) * 2 * fc, gy = static_cast<std::size_t>(a) * fc;
      const std::size_t w = static_cast<std::size_t>(a) * 2 * nc;
      const RowTerms t{e_.self_[i], e_.pa_[i], e_.qb_[i], e_.self_.data() + ca, e_.pa_.data() + ca, e_.qb_.data() + ca};
      const bool valid = e_.valid_[i] != 0;
      advance_row(gpq_.data() + g, gpq_.data() + g + fc, gy_.data() + gy, 2 * fc, fc, k, nc, a == 0, run[(a + 1) % 2],
                  run[a % 2], kpq_.data() + w, kpq_.data() + w + nc, valid ? &t : nullptr, scratch_.data(), row);
      if (!valid) {
        std::fill(row, row + nc, kInf);
        continue;
      }
      // Columns without a full window (the last k - 1 frames of each take): listed, not scanned.
      for (auto it = std::lower_bound(e_.invalid_.begin(), e_.invalid_.end(), ca); it != e_.invalid_.end() && *it < cb;
           ++it)
        row[*it - ca] = kInf;
    }
  }

 private:
  const DistanceEngine& e_;
  const DistanceEngine::Features<T>& f_;
  std::vector<T> gpq_, gy_, kpq_, bx_, be_;
  std::vector<double> run_, scratch_;
};

// What one thread of a scan works in; kept by the engine between scans.
struct ScanScratch {
  explicit ScanScratch(const DistanceEngine& e, const DistanceEngine::Features<float>& f,
                       const DistanceEngine::Features<double>& g)
      : fast(e, f), exact(e, g) {}
  DistanceTileWorker<float> fast;
  DistanceTileWorker<double> exact;
  std::vector<float> tile, block;
  std::vector<std::uint8_t> flag;
  std::vector<std::uint64_t> copies;
  std::vector<std::uint32_t> rowmin;
};

std::unique_ptr<ScanScratch> DistanceEngine::take_scratch() const {
  {
    std::lock_guard lock(scratch_mutex_);
    if (!scratch_.empty()) {
      auto s = std::move(scratch_.back());
      scratch_.pop_back();
      return s;
    }
  }
  return std::make_unique<ScanScratch>(*this, single_, double_);
}

void DistanceEngine::give_scratch(std::unique_ptr<ScanScratch> s) const {
  std::lock_guard lock(scratch_mutex_);
  scratch_.push_back(std::move(s));
}

DistanceEngine::~DistanceEngine() = default;

namespace {

// Computes a tile in single precision, then recomputes in double every run of rows holding a
// pair that single precision cannot resolve to 1e-4 (see kRefineRatio). Columns
// skip(row) = [s0, s1) of a row (its trivial pairs, in the scan) do not ask for refinement.
// Returns the pairs recomputed.
template <typename Skip>
std::uint64_t compute_tile(DistanceTileWorker<float>& fast, DistanceTileWorker<double>& exact,
                           const std::vector<float>& limit, int ra, int rb, int ca, int cb, float* out, int ldo,
                           Skip skip) {
  const int nr = rb - ra;
  fast.compute(ra, rb, ca, cb, out, ldo);
  std::uint64_t refined = 0;
  // Decided per run of rows and strip of kStrip columns, so one close pair costs one strip.
  constexpr int kStrip = 64;
  for (int c0 = ca; c0 < cb; c0 += kStrip) {
    const int c1 = std::min(cb, c0 + kStrip), nc = c1 - c0;
    const float* __restrict lc = limit.data() + c0;
    int run = -1;
    for (int a = 0; a <= nr; ++a) {
      bool need = false;
      if (a < nr) {
        const float* __restrict row = out + static_cast<std::size_t>(a) * ldo + (c0 - ca);
        const float li = limit[ix(ra + a)];
        const auto [s0, s1] = skip(ra + a);
        const int e0 = std::clamp(s0 - c0, 0, nc), e1 = std::clamp(s1 - c0, e0, nc);
        int hits = 0;
        for (int b = 0; b < e0; ++b) hits += row[b] < li + lc[b];
        for (int b = e1; b < nc; ++b) hits += row[b] < li + lc[b];
        need = hits > 0;
      }
      if (need && run < 0) run = a;
      if (!need && run >= 0) {
        exact.compute(ra + run, ra + a, c0, c1, out + static_cast<std::size_t>(run) * ldo + (c0 - ca), ldo);
        refined += static_cast<std::uint64_t>(a - run) * static_cast<std::uint64_t>(nc);
        run = -1;
      }
    }
  }
  return refined;
}

}  // namespace

std::vector<float> DistanceEngine::block(int r0, int r1, int c0, int c1, bool refine) const {
  if (r0 < 0 || c0 < 0 || r1 > frames_ || c1 > frames_ || r1 < r0 || c1 < c0)
    throw InvalidArgument("distance block outside the database");
  std::vector<float> out(static_cast<std::size_t>(r1 - r0) * (c1 - c0));
  DistanceTileWorker<float> fast(*this, single_);
  DistanceTileWorker<double> exact(*this, double_);
  constexpr int kStep = 512;
  for (int r = r0; r < r1; r += kStep)
    for (int c = c0; c < c1; c += kStep) {
      const int re = std::min(r1, r + kStep), ce = std::min(c1, c + kStep);
      compute_tile(fast, exact, limit_, r, re, c, ce,
                   out.data() + static_cast<std::size_t>(r - r0) * (c1 - c0) + (c - c0), c1 - c0, [&](int) {
                     return refine ? std::pair{0, 0} : std::pair{0, frames_};
                   });
    }
  return out;
}

// ---- histogram ----

namespace {
constexpr int kHistShift = 18;  // keeps the exponent and 5 mantissa bits: 32 bins per octave
constexpr std::size_t kHistBins = std::size_t{1} << (31 - kHistShift);

std::size_t bin_of(float d) {
  std::uint32_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  return (bits & 0x7fffffffu) >> kHistShift;
}
double bin_low(std::size_t b) {
  const std::uint32_t bits = static_cast<std::uint32_t>(b << kHistShift);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}
}  // namespace

void DistanceHistogram::merge(const DistanceHistogram& o) {
  if (o.counts.empty()) return;
  if (counts.empty()) counts.assign(kHistBins, 0);
  for (std::size_t b = 0; b < kHistBins; ++b) counts[b] += o.counts[b];
  total += o.total;
}

void DistanceHistogram::add(float d, std::uint64_t n) {
  if (counts.empty()) counts.assign(kHistBins, 0);
  counts[bin_of(d)] += n;
  total += n;
}

double DistanceHistogram::quantile(double q) const {
  if (total == 0) return 0;
  const double target = std::clamp(q, 0.0, 1.0) * static_cast<double>(total);
  double seen = 0;
  for (std::size_t b = 0; b < counts.size(); ++b) {
    if (counts[b] == 0) continue;
    if (seen + static_cast<double>(counts[b]) >= target) {
      const double lo = bin_low(b), hi = bin_low(b + 1);
      return lo + (hi - lo) * std::clamp((target - seen) / static_cast<double>(counts[b]), 0.0, 1.0);
    }
    seen += static_cast<double>(counts[b]);
  }
  return bin_low(counts.size() - 1);
}

double DistanceHistogram::fraction_below(double d) const {
  if (total == 0 || !(d > 0)) return 0;
  const std::size_t at = bin_of(static_cast<float>(std::min(d, 3.0e38)));
  double below = 0;
  for (std::size_t b = 0; b < std::min(at, counts.size()); ++b) below += static_cast<double>(counts[b]);
  if (at < counts.size()) {  // the part of d's own bin below it
    const double lo = bin_low(at), hi = bin_low(at + 1);
    below += static_cast<double>(counts[at]) * std::clamp((d - lo) / (hi - lo), 0.0, 1.0);
  }
  return below / static_cast<double>(total);
}

// ---- the scan ----

DistanceScan scan_distances(const DistanceEngine& engine, const ScanParams& params,
                            const std::function<bool(std::size_t, std::size_t)>& progress) {
  const int N = engine.frames();
  const int T = std::max(16, params.tile);
  const int tiles = (N + T - 1) / T;
  const std::size_t total = static_cast<std::size_t>(tiles) * (tiles + 1) / 2;
  int threads =
      params.threads > 0 ? params.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(total)));
  // Our threads split the tiles; each GEMM runs on the thread that calls it.
  openblas_set_num_threads(1);

  DistanceScan scan;
  scan.frames = N;
  scan.window = engine.window();
  scan.image_size = std::max(1, std::min(params.image_size, N));
  const int S = scan.image_size;
  std::vector<int> pixel(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) pixel[ix(i)] = static_cast<int>(static_cast<std::int64_t>(i) * S / N);

  struct Local {
    std::vector<LocalMinimum> minima;
    DistanceHistogram histogram;
    std::uint64_t pairs = 0, refined = 0;
  };
  std::vector<Local> locals(static_cast<std::size_t>(threads));
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> cancelled{false};
  std::mutex progress_mutex, image_mutex;
  scan.image.assign(static_cast<std::size_t>(S) * S, kInf);

  auto tile_of = [tiles](std::size_t index) {
    int ti = 0;
    std::size_t row = static_cast<std::size_t>(tiles);
    while (index >= row) {
      index -= row;
      ++ti;
      --row;
    }
    return std::pair<int, int>{ti, ti + static_cast<int>(index)};
  };

  // The first frame of each image pixel.
  std::vector<int> pixel_start(static_cast<std::size_t>(S) + 1, N);
  for (int i = N - 1; i >= 0; --i) pixel_start[ix(pixel[ix(i)])] = i;
  // Pairs (i, j) with i <= j < trivial_end[i] are trivial.
  std::vector<int> trivial_end(static_cast<std::size_t>(N));
  for (int i = 0; i < N; ++i) trivial_end[ix(i)] = std::min(i + std::max(0, params.trivial_gap), engine.take_end(i));

  auto work = [&](Local& local) {
    // Scratch from the engine's pool: a rebuild in a running program (the editor) reuses the
    // buffers of the last scan instead of faulting fresh pages in.
    std::unique_ptr<ScanScratch> scratch = engine.take_scratch();
    struct Return {
      const DistanceEngine& e;
      std::unique_ptr<ScanScratch>& s;
      ~Return() { e.give_scratch(std::move(s)); }
    } give_back{engine, scratch};
    DistanceTileWorker<float>& fast = scratch->fast;
    DistanceTileWorker<double>& exact = scratch->exact;
    // The tile with a one-pair border on every side; the border outside the database is +inf.
    const int ld = T + 2;
    std::vector<float>& d = scratch->tile;
    d.resize(static_cast<std::size_t>(ld) * ld);
    std::vector<std::uint8_t>& flag = scratch->flag;
    flag.resize(static_cast<std::size_t>(ld) + 8);
    std::vector<float>& block = scratch->block;  // this tile's part of the image, merged under a lock
    std::vector<std::uint32_t>& rowmin = scratch->rowmin;
    rowmin.resize(static_cast<std::size_t>(T));
    std::vector<std::uint64_t>& copies = scratch->copies;
    copies.assign(4 * kHistBins, 0);
    std::uint64_t* counts = copies.data();
    struct Fold {  // the four copies into the thread's histogram, however the loop ends
      std::vector<std::uint64_t>& copies;
      DistanceHistogram& h;
      ~Fold() {
        h.counts.assign(kHistBins, 0);
        for (std::size_t c = 0; c < 4; ++c)
          for (std::size_t b = 0; b < kHistBins; ++b) h.counts[b] += copies[c * kHistBins + b];
      }
    } fold{copies, local.histogram};
    for (;;) {
      if (cancelled.load(std::memory_order_relaxed)) return;
      const std::size_t index = next.fetch_add(1);
      if (index >= total) return;
      const auto [ti, tj] = tile_of(index);
      const int r0 = ti * T, r1 = std::min(N, r0 + T), c0 = tj * T, c1 = std::min(N, c0 + T);
      const int ra = std::max(0, r0 - 1), rb = std::min(N, r1 + 1), ca = std::max(0, c0 - 1), cb = std::min(N, c1 + 1);
      // d[(i - r0 + 1) * ld + (j - c0 + 1)] = D(i, j) for i in [r0 - 1, r1], j in [c0 - 1, c1].
      float* origin = d.data() + ld + 1 - static_cast<std::ptrdiff_t>(r0) * ld - c0;
      auto at_row = [&](int i) { return origin + static_cast<std::ptrdiff_t>(i) * ld; };
      for (int i : {r0 - 1, r1})
        if (i < ra || i >= rb) std::fill_n(at_row(i) + c0 - 1, c1 - c0 + 2, kInf);
      for (int i = r0 - 1; i <= r1; ++i) {
        if (ca > c0 - 1) at_row(i)[c0 - 1] = kInf;
        if (cb < c1 + 1) at_row(i)[c1] = kInf;
      }
      local.refined += compute_tile(fast, exact, engine.limit_, ra, rb, ca, cb, at_row(ra) + ca, ld, [&](int i) {
        return std::pair{i, trivial_end[ix(i)]};
      });
      local.pairs += static_cast<std::uint64_t>(rb - ra) * static_cast<std::uint64_t>(cb - ca);
      const int pr0 = pixel[ix(r0)], pc0 = pixel[ix(c0)];
      const int bw = pixel[ix(c1 - 1)] - pc0 + 1, bh = pixel[ix(r1 - 1)] - pr0 + 1;
      block.assign(static_cast<std::size_t>(bw) * bh, kInf);
      // Image: the rows of one pixel row are first reduced column by column (vectorised), then
      // each pixel's run of columns once. Distances are >= 0 or +inf, whose bit patterns order
      // like the values, so the minima are integer ones (which the compiler vectorises).
      std::uint32_t* __restrict acc = rowmin.data() - c0;
      std::fill(rowmin.begin(), rowmin.begin() + (c1 - c0), 0x7f800000u);
      auto flush = [&](int pixel_row) {
        float* img = block.data() + static_cast<std::size_t>(pixel_row - pr0) * bw - pc0;
        for (int p = pc0, j = c0; j < c1; ++p) {
          const int je = std::min(c1, pixel_start[ix(p) + 1]);
          std::uint32_t m = 0x7f800000u;
          for (; j < je; ++j) m = std::min(m, acc[j]);
          img[p] = std::min(img[p], std::bit_cast<float>(m));
        }
        std::fill(rowmin.begin(), rowmin.begin() + (c1 - c0), 0x7f800000u);
      };
      for (int i = r0; i < r1; ++i) {
        if (i > r0 && pixel[ix(i)] != pixel[ix(i - 1)]) flush(pixel[ix(i - 1)]);
        if (!engine.valid(i)) continue;
        const float* __restrict row = at_row(i);
        const float* __restrict up = row - ld;
        const float* __restrict down = row + ld;
        const int jb = std::max(c0, i);
        if (jb >= c1) continue;
        for (int j = jb; j < c1; ++j) acc[j] = std::min(acc[j], std::bit_cast<std::uint32_t>(row[j]));
        const int jn = std::max(jb, trivial_end[ix(i)]);
        if (jn >= c1) continue;
        // Histogram of the non-trivial pairs (invalid ones land in the +inf bin, dropped later).
        // Four interleaved copies: neighbouring distances often share a bin, and one copy would
        // make every increment wait for the previous one.
        {
          int j = jn;
          for (; j + 4 <= c1; j += 4) {
            ++counts[bin_of(row[j])];
            ++counts[kHistBins + bin_of(row[j + 1])];
            ++counts[2 * kHistBins + bin_of(row[j + 2])];
            ++counts[3 * kHistBins + bin_of(row[j + 3])];
          }
          for (; j < c1; ++j) ++counts[bin_of(row[j])];
        }
        // Local minima: strictly below the neighbours before it in raster order, not above
        // those after; the border outside the database is +inf.
        const float keep = params.keep_below;
        std::uint8_t* __restrict fl = flag.data() - jn;
        for (int j = jn; j < c1; ++j) {
          const float v = row[j];
          const float before = std::min(std::min(row[j - 1], up[j - 1]), std::min(up[j], up[j + 1]));
          const float after = std::min(std::min(row[j + 1], down[j - 1]), std::min(down[j], down[j + 1]));
          fl[j] = static_cast<std::uint8_t>((v < before) & (v <= after) & (v < keep));
        }
        for (int j = jn; j < c1; j += 8) {  // minima are rare: skip eight flags at a time
          std::uint64_t word = 0;
          std::memcpy(&word, fl + j, std::min(8, c1 - j));
          if (word == 0) continue;
          for (int q = j; q < std::min(c1, j + 8); ++q)
            if (fl[q]) local.minima.push_back({i, q, row[q]});
        }
      }
      flush(pixel[ix(r1 - 1)]);
      {
        std::lock_guard lock(image_mutex);
        // The tile's pixels and their mirror (the image is symmetric; tiles cover i <= j).
        for (int a = 0; a < bh; ++a) {
          float* dst = scan.image.data() + static_cast<std::size_t>(pr0 + a) * S + pc0;
          const float* src = block.data() + static_cast<std::size_t>(a) * bw;
          for (int b = 0; b < bw; ++b) dst[b] = std::min(dst[b], src[b]);
        }
        for (int b = 0; b < bw; ++b) {
          float* dst = scan.image.data() + static_cast<std::size_t>(pc0 + b) * S + pr0;
          for (int a = 0; a < bh; ++a) dst[a] = std::min(dst[a], block[ix(a) * bw + b]);
        }
      }
      const std::size_t finished = done.fetch_add(1) + 1;
      if (progress) {
        std::lock_guard lock(progress_mutex);
        if (!progress(finished, total)) cancelled = true;
      }
    }
  };

  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, std::ref(locals[ix(t)]));
  work(locals[0]);
  for (auto& th : pool) th.join();
  if (cancelled) throw Cancelled();

  for (auto& local : locals) {
    // Pairs with an invalid window were counted in the +inf bin.
    auto& inf_bin = local.histogram.counts[bin_of(kInf)];
    inf_bin = 0;
    local.histogram.total = 0;
    for (auto c : local.histogram.counts) local.histogram.total += c;
    scan.minima.insert(scan.minima.end(), local.minima.begin(), local.minima.end());
    scan.histogram.merge(local.histogram);
    scan.pairs += local.pairs;
    scan.refined += local.refined;
  }
  std::sort(scan.minima.begin(), scan.minima.end(),
            [](const LocalMinimum& x, const LocalMinimum& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  return scan;
}

std::vector<float> DistanceScan::sorted_minimum_distances() const {
  std::vector<float> d;
  d.reserve(minima.size());
  for (const auto& m : minima) d.push_back(m.distance);
  std::sort(d.begin(), d.end());
  return d;
}

}  // namespace mg
