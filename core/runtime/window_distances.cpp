#include "core/runtime/window_distances.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/index.h"

namespace mg {

namespace {
// Sum of squared differences of C floats: an input frame `u` against copy frame `k` of the
// channel-major signal `sig` (channels `n` apart). Channel by channel, in order: the block
// update below adds in the same order, so both give the same float to the bit.
inline float term(const float* u, const float* sig, std::size_t n, int k, int C) {
  float d = 0;
  for (int c = 0; c < C; ++c) {
    const float x = u[c] - sig[static_cast<std::size_t>(c) * n + static_cast<std::size_t>(k)];
    d += x * x;
  }
  return d;
}
// Frames per block of the running update: its two partial sums stay in L1.
constexpr int kBlock = 256;

// The running update of m consecutive copy frames whose windows lie inside their take: diag[i]
// += term(now, frame j0 + i) - term(gone, frame j0 + i - W). One SIMD lane per frame, each
// summing its channels in term()'s order, hence the same floats to the bit. Where the compiler
// can, a second copy for AVX2 is chosen when the program starts (GCC's function clones; no FMA,
// which would round differently).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
__attribute__((target_clones("avx2", "default")))
#endif
void update_block(double* diag, const float* sig, std::size_t n, int C, int W, const float* now, const float* gone,
                  int j0, int m) {
  float now_t[kBlock], gone_t[kBlock];
  std::fill_n(now_t, m, 0.f);
  std::fill_n(gone_t, m, 0.f);
  for (int ch = 0; ch < C; ++ch) {
    const float* x = sig + static_cast<std::size_t>(ch) * n + static_cast<std::size_t>(j0);
    const float* y = x - W;
    const float u = now[ch], v = gone[ch];
    for (int i = 0; i < m; ++i) {
      const float p = u - x[i], q = v - y[i];
      now_t[i] += p * p;
      gone_t[i] += q * q;
    }
  }
  for (int i = 0; i < m; ++i) diag[i] += static_cast<double>(now_t[i]) - static_cast<double>(gone_t[i]);
}
}  // namespace

InputHistory::InputHistory(int window, int sites, double gyro_weight)
    : W_(window), S_(sites), wg_(static_cast<float>(std::sqrt(std::max(0.0, gyro_weight)))) {
  acc_.assign(static_cast<std::size_t>(W_ + 1) * static_cast<std::size_t>(S_), Eigen::Vector3f::Zero());
  gyro_ = acc_;
  rows_.assign(static_cast<std::size_t>(W_ + 1) * static_cast<std::size_t>(6 * S_), 0.f);
}

void InputHistory::store_row(int slot) {
  float* h = rows_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(6 * S_);
  for (int s = 0; s < S_; ++s)
    for (int a = 0; a < 3; ++a) {
      h[3 * s + a] = acc_[ix(slot * S_ + s)][a];
      h[3 * S_ + 3 * s + a] = wg_ * gyro_[ix(slot * S_ + s)][a];
    }
}

void InputHistory::put(int t, const Eigen::Vector3f* acc, const Eigen::Vector3f* gyro,
                       const std::vector<Eigen::Quaternionf>& tilt) {
  const int ring = W_ + 1;
  for (int s = 0; s < S_; ++s) {
    const auto k = static_cast<std::size_t>((t % ring) * S_ + s);
    acc_[k] = tilt[ix(s)] * acc[s];
    gyro_[k] = gyro ? Eigen::Vector3f(tilt[ix(s)] * gyro[s]) : Eigen::Vector3f::Zero();
  }
  store_row(t % ring);
  if (t == 0)  // the window before the first frame repeats it
    for (int u = 1; u < ring; ++u) {
      for (int s = 0; s < S_; ++s) {
        acc_[ix(u * S_ + s)] = acc_[ix(s)];
        gyro_[ix(u * S_ + s)] = gyro_[ix(s)];
      }
      store_row(u);
    }
}

void InputHistory::turn(const std::vector<Eigen::Quaternionf>& tilt) {
  for (std::size_t k = 0; k < acc_.size(); ++k) {
    acc_[k] = tilt[k % static_cast<std::size_t>(S_)] * acc_[k];
    gyro_[k] = tilt[k % static_cast<std::size_t>(S_)] * gyro_[k];
  }
  for (int u = 0; u <= W_; ++u) store_row(u);
}

double InputHistory::rms(int t) const {
  const int n = std::min(t, W_);
  if (n < 2) return 0;  // no window yet: still
  double worst = 0;
  for (int s = 0; s < S_; ++s) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) mean += acc_[ix(((t - 1 - i) % (W_ + 1)) * S_ + s)].cast<double>();
    mean /= n;
    double var = 0;
    for (int i = 0; i < n; ++i)
      var += (acc_[ix(((t - 1 - i) % (W_ + 1)) * S_ + s)].cast<double>() - mean).squaredNorm();
    worst = std::max(worst, var / n);
  }
  return std::sqrt(worst);
}

WindowDistances::WindowDistances(const Database& db, int window, const std::vector<double>& tempi, double gyro_weight)
    : W_(window), S_(db.sensor_count()) {
  const auto N = static_cast<std::size_t>(db.frames);
  const bool gyro = db.gyro_everywhere();
  const float wg = static_cast<float>(std::sqrt(std::max(0.0, gyro_weight)));
  for (double r : tempi) {
    Tempo c;
    c.rate = r;
    c.of_frame.assign(N, 0);
    std::vector<Eigen::Vector3f> acc_v, gyro_v;
    for (const auto& take : db.takes) {
      const int first = c.frames;
      const int n = std::max(1, static_cast<int>(std::lround((take.frames - 1) / r)) + 1);
      for (int k = 0; k < n; ++k) {
        const double src = std::min<double>(k * r, take.frames - 1);
        const int f0 = static_cast<int>(src), f1 = std::min(f0 + 1, take.frames - 1);
        const float u = static_cast<float>(src - f0);
        for (int s = 0; s < S_; ++s) {
          const auto& a0 = db.sensor(take.first + f0, s);
          acc_v.push_back(a0 + u * (db.sensor(take.first + f1, s) - a0));
          gyro_v.push_back(gyro ? Eigen::Vector3f(db.gyro(take.first + f0, s) +
                                                  u * (db.gyro(take.first + f1, s) - db.gyro(take.first + f0, s)))
                                : Eigen::Vector3f::Zero());
        }
        c.first.push_back(first);
      }
      for (int f = 0; f < take.frames; ++f)
        c.of_frame[ix(take.first + f)] = first + std::clamp(static_cast<int>(std::lround(f / r)), 0, n - 1);
      c.starts.push_back(first);
      c.frames += n;
    }
    c.starts.push_back(c.frames);
    c.diag.assign(static_cast<std::size_t>(c.frames), 0.0);
    for (int s = 0; s < S_; ++s)
      for (int x = 0; x < 3; ++x)
        for (int k = 0; k < c.frames; ++k) c.acc.push_back(acc_v[ix(k * S_ + s)][x]);
    if (gyro) {
      c.full = c.acc;
      for (int s = 0; s < S_; ++s)
        for (int x = 0; x < 3; ++x)
          for (int k = 0; k < c.frames; ++k) c.full.push_back(wg * gyro_v[ix(k * S_ + s)][x]);
    }
    tempi_.push_back(std::move(c));
  }
}

void WindowDistances::update_take(Tempo& c, const float* sig, int C, const float* now, const float* gone, int b,
                                  int e) const {
  // diag slot of copy frame j: (j + base) mod frames, contiguous but for one wrap.
  const int N = c.frames;
  const auto n = static_cast<std::size_t>(N);
  double* diag = c.diag.data();
  const float first_gone = term(gone, sig, n, b, C);
  // Copy frames [lo, hi), all past the take's first, whose slots are j + shift.
  const auto run = [&](int lo, int hi, int shift) {
    // The window before a take's first W frames reaches back to its first frame.
    const int edge = std::clamp(b + W_, lo, hi);
    for (int j = lo; j < edge; ++j)
      diag[j + shift] += static_cast<double>(term(now, sig, n, j, C)) - static_cast<double>(first_gone);
    for (int j0 = edge; j0 < hi; j0 += kBlock)
      update_block(diag + j0 + shift, sig, n, C, W_, now, gone, j0, std::min(kBlock, hi - j0));
  };
  const int split = std::clamp(N - c.base, b + 1, e);  // slots wrap at frame `split`
  run(b + 1, split, c.base);
  run(split, e, c.base - N);
}

void WindowDistances::exact_at(Tempo& c, const InputHistory& history, const float* sig, int C, int t, int j) const {
  const int first = c.first[ix(j)];
  int slot = j + c.base;
  if (slot >= c.frames) slot -= c.frames;
  double& d = c.diag[ix(slot)];
  d = 0;
  for (int i = 0; i < W_; ++i)
    d += term(history.row(t - i), sig, static_cast<std::size_t>(c.frames), std::max(j - i, first), C);
}

void WindowDistances::update(const InputHistory& history, int t, bool use_gyro, bool exact) {
  const int C = use_gyro ? 6 * S_ : 3 * S_;
  const float* now = history.row(t);
  const float* gone = history.row(t - W_);
  for (Tempo& c : tempi_) {
    const int N = c.frames;
    c.base = ((0 - t) % N + N) % N;
    const float* sig = use_gyro ? c.full.data() : c.acc.data();
    if (exact) {
      for (int j = 0; j < N; ++j) exact_at(c, history, sig, C, t, j);
      c.refresh = 0;
      continue;
    }
    for (std::size_t k = 0; k + 1 < c.starts.size(); ++k) {
      const int b = c.starts[k], e = c.starts[k + 1];
      exact_at(c, history, sig, C, t, b);  // a take's first frame: its window is that frame repeated
      update_take(c, sig, C, now, gone, b, e);
    }
    // The rolling slice: every diagonal summed anew once every kExactEvery steps.
    const int slice = (N + kExactEvery - 1) / kExactEvery;
    for (int i = 0; i < slice; ++i) {
      exact_at(c, history, sig, C, t, c.refresh);
      if (++c.refresh == N) c.refresh = 0;
    }
  }
}

}  // namespace mg
