#include "core/runtime/window_distances.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/index.h"

namespace mg {

namespace {
// Sum of squared differences of C floats (an input frame against a database frame).
inline float term(const float* u, const float* s, int C) {
  float d = 0;
  for (int c = 0; c < C; ++c) {
    const float x = u[c] - s[c];
    d += x * x;
  }
  return d;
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
      c.frames += n;
    }
    c.diag.assign(static_cast<std::size_t>(c.frames), 0.0);
    for (int k = 0; k < c.frames; ++k)
      for (int s = 0; s < S_; ++s)
        for (int x = 0; x < 3; ++x) c.acc.push_back(acc_v[ix(k * S_ + s)][x]);
    if (gyro)
      for (int k = 0; k < c.frames; ++k) {
        for (int s = 0; s < S_; ++s)
          for (int x = 0; x < 3; ++x) c.full.push_back(acc_v[ix(k * S_ + s)][x]);
        for (int s = 0; s < S_; ++s)
          for (int x = 0; x < 3; ++x) c.full.push_back(wg * gyro_v[ix(k * S_ + s)][x]);
      }
    tempi_.push_back(std::move(c));
  }
}

void WindowDistances::update(const InputHistory& history, int t, bool use_gyro, bool exact) {
  const int C = use_gyro ? 6 * S_ : 3 * S_;
  const float* now = history.row(t);
  const float* gone = history.row(t - W_);
  for (Tempo& c : tempi_) {
    const int N = c.frames;
    c.base = ((0 - t) % N + N) % N;
    const float* sig = use_gyro ? c.full.data() : c.acc.data();
    auto at = [&](int j) { return sig + static_cast<std::size_t>(j) * static_cast<std::size_t>(C); };
    int slot = c.base;
    for (int j = 0; j < N; ++j, slot = slot + 1 == N ? 0 : slot + 1) {
      const int first = c.first[ix(j)];
      double& d = c.diag[ix(slot)];
      if (exact || j == first) {
        d = 0;
        for (int i = 0; i < W_; ++i) d += term(history.row(t - i), at(std::max(j - i, first)), C);
      } else {
        d += static_cast<double>(term(now, at(j), C)) - static_cast<double>(term(gone, at(std::max(j - W_, first)), C));
      }
    }
  }
}

}  // namespace mg
