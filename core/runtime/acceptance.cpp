#include "core/runtime/acceptance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/index.h"

namespace mg {

namespace {

// The search's d of the windows ending at database frames a and b (their takes' first frames
// repeat before them), accelerations and, weighted, rates; per frame and site.
void window_d(const Database& db, const FrameTable& t, int W, double wg, int a, int b, double* acc, double* full) {
  const int S = db.sensor_count();
  double da = 0, dg = 0;
  for (int i = 0; i < W; ++i) {
    const int fa = std::max(a - i, t.take_first[ix(a)]), fb = std::max(b - i, t.take_first[ix(b)]);
    for (int s = 0; s < S; ++s) {
      da += (db.sensor(fa, s) - db.sensor(fb, s)).squaredNorm();
      dg += (db.gyro(fa, s) - db.gyro(fb, s)).squaredNorm();
    }
  }
  *acc = da / (W * S);
  *full = (da + wg * dg) / (W * S);
}

double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::sort(v.begin(), v.end());
  return v[ix(std::lround(q * static_cast<double>(v.size() - 1)))];
}

}  // namespace

AcceptanceLimits acceptance_limits(const Database& db, const FrameTable& table, int window, double gyro_weight,
                                   double quantile, double scale, int samples) {
  const int C = table.classes;
  AcceptanceLimits out;
  out.acc.assign(ix(C), std::numeric_limits<double>::infinity());
  out.full = out.acc;
  std::vector<std::vector<int>> frames(ix(C));
  for (int f = 0; f < db.frames; ++f)
    if (table.motion[ix(f)] >= 0 && table.moving[ix(f)]) frames[ix(table.motion[ix(f)])].push_back(f);
  for (int c = 0; c < C; ++c) {
    const auto& all = frames[ix(c)];
    if (all.empty()) continue;
    const std::size_t step = std::max<std::size_t>(1, all.size() / static_cast<std::size_t>(std::max(1, samples)));
    std::vector<double> best_acc, best_full;
    for (std::size_t k = 0; k < all.size(); k += step) {
      const int a = all[k];
      double ba = std::numeric_limits<double>::infinity(), bf = ba;
      for (int b : all) {
        if (table.take[ix(b)] == table.take[ix(a)]) continue;  // another repetition only
        double da = 0, df = 0;
        window_d(db, table, window, gyro_weight, a, b, &da, &df);
        ba = std::min(ba, da);
        bf = std::min(bf, df);
      }
      if (std::isfinite(ba)) best_acc.push_back(ba), best_full.push_back(bf);
    }
    if (best_acc.empty()) continue;  // one take: no spread to learn
    out.acc[ix(c)] = scale * quantile_of(best_acc, quantile);
    out.full[ix(c)] = scale * quantile_of(best_full, quantile);
  }
  return out;
}

}  // namespace mg
