#include "core/sensors/sync.h"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/sensors/filter.h"
#include "core/sensors/resample.h"

namespace mg {
namespace {

std::mutex& fftw_planner_mutex() {  // FFTW's planner is not thread-safe; execution is
  static std::mutex m;
  return m;
}

/// c[L] = sum_k v[k] m[k - L] for L in [-(nm - 1), nv - 1], index L + nm - 1.
std::vector<double> cross_correlation(const std::vector<double>& v, const std::vector<double>& m) {
  const std::size_t n = v.size() + m.size();
  std::size_t p = 1;
  while (p < n) p <<= 1;
  std::vector<double> a(p, 0.0), b(p, 0.0);
  std::copy(v.begin(), v.end(), a.begin());
  std::copy(m.begin(), m.end(), b.begin());
  const std::size_t nc = p / 2 + 1;
  std::vector<std::complex<double>> fa(nc), fb(nc);
  auto* ca = reinterpret_cast<fftw_complex*>(fa.data());
  auto* cb = reinterpret_cast<fftw_complex*>(fb.data());
  fftw_plan pa, pb, pi;
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    pa = fftw_plan_dft_r2c_1d(static_cast<int>(p), a.data(), ca, FFTW_ESTIMATE);
    pb = fftw_plan_dft_r2c_1d(static_cast<int>(p), b.data(), cb, FFTW_ESTIMATE);
    pi = fftw_plan_dft_c2r_1d(static_cast<int>(p), ca, a.data(), FFTW_ESTIMATE);
  }
  fftw_execute(pa);
  fftw_execute(pb);
  for (std::size_t i = 0; i < nc; ++i) fa[i] *= std::conj(fb[i]);
  fftw_execute(pi);  // a = circular correlation * p
  {
    const std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    fftw_destroy_plan(pa);
    fftw_destroy_plan(pb);
    fftw_destroy_plan(pi);
  }
  const auto nm = static_cast<std::ptrdiff_t>(m.size()), nv = static_cast<std::ptrdiff_t>(v.size());
  std::vector<double> c(static_cast<std::size_t>(nv + nm - 1));
  for (std::ptrdiff_t lag = -(nm - 1); lag <= nv - 1; ++lag) {
    const std::size_t idx = lag >= 0 ? static_cast<std::size_t>(lag) : p - static_cast<std::size_t>(-lag);
    c[ix(lag + nm - 1)] = a[idx] / static_cast<double>(p);
  }
  return c;
}

struct Signal {
  std::vector<double> t, y;
  double rate = 0;
};

Signal prepared(const SensorStream& s, double cutoff) {
  Signal out;
  out.t = s.times_s;
  out.y = orientation_free_signal(s);
  out.rate = s.rate_hz;
  if (out.y.size() > 3 && s.rate_hz > 0 && cutoff < 0.5 * s.rate_hz)
    out.y = filter_zero_phase(butterworth_lowpass(cutoff, s.rate_hz, 4), out.y);
  return out;
}

struct LagScore {
  double offset = 0, r = -2, second = -2;
  int overlap = 0;
};

// Best offset for one rate ratio.
LagScore score_ratio(const Signal& m, const Signal& v, double ratio, double cutoff, const SyncOptions& o) {
  const double h = o.grid_hz;
  const double tv0 = v.t.front(), tv1 = v.t.back();
  const double wm0 = ratio * m.t.front(), wm1 = ratio * m.t.back();
  const auto nv = static_cast<std::size_t>(std::floor((tv1 - tv0) * h)) + 1;
  const auto nm = static_cast<std::size_t>(std::floor((wm1 - wm0) * h)) + 1;
  std::vector<double> u(nv), w(nm);
  for (std::size_t k = 0; k < nv; ++k) u[k] = tv0 + static_cast<double>(k) / h;
  for (std::size_t j = 0; j < nm; ++j) w[j] = (wm0 + static_cast<double>(j) / h) / ratio;
  const std::vector<double> V = interpolate(v.t, v.y, u), M = interpolate(m.t, m.y, w);
  const std::vector<double> c = cross_correlation(V, M);
  auto prefix = [](const std::vector<double>& x, bool square) {
    std::vector<double> s(x.size() + 1, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) s[i + 1] = s[i] + (square ? x[i] * x[i] : x[i]);
    return s;
  };
  const auto sv = prefix(V, false), svv = prefix(V, true), sm = prefix(M, false), smm = prefix(M, true);
  const double base = tv0 - wm0;  // offset at lag 0
  const auto inm = static_cast<std::ptrdiff_t>(nm), inv = static_cast<std::ptrdiff_t>(nv);
  const auto min_n = static_cast<std::ptrdiff_t>(o.min_overlap * static_cast<double>(std::min(nv, nm)));
  std::vector<double> r(c.size(), -2.0);
  std::vector<int> over(c.size(), 0);
  for (std::ptrdiff_t lag = -(inm - 1); lag <= inv - 1; ++lag) {
    const double off = base + static_cast<double>(lag) / h;
    if (std::abs(off) > o.max_offset_s + 1.0 / h) continue;
    const std::ptrdiff_t k0 = std::max<std::ptrdiff_t>(0, lag), k1 = std::min(inv, inm + lag);
    const std::ptrdiff_t n = k1 - k0;
    if (n < std::max<std::ptrdiff_t>(min_n, 4)) continue;
    const auto K0 = static_cast<std::size_t>(k0), K1 = static_cast<std::size_t>(k1);
    const auto J0 = static_cast<std::size_t>(k0 - lag), J1 = static_cast<std::size_t>(k1 - lag);
    const double SV = sv[K1] - sv[K0], SVV = svv[K1] - svv[K0], SM = sm[J1] - sm[J0], SMM = smm[J1] - smm[J0];
    const double SVM = c[ix(lag + inm - 1)];
    const double dn = static_cast<double>(n);
    const double den = (dn * SVV - SV * SV) * (dn * SMM - SM * SM);
    if (!(den > 1e-18)) continue;
    r[ix(lag + inm - 1)] = (dn * SVM - SV * SM) / std::sqrt(den);
    over[ix(lag + inm - 1)] = static_cast<int>(n);
  }
  // Choose the lag by a lower confidence bound of r rather than r itself: Pearson r over a short
  // overlap is noisy, and on short takes spurious peaks at large offsets (half overlapping)
  // would otherwise win. Fisher's z = atanh(r) has standard error 1/sqrt(n_eff - 3), where
  // n_eff counts independent samples: the grid oversamples a signal band-limited to `cutoff`.
  const double independent_per_sample = std::min(1.0, 2.0 * cutoff / h);
  std::vector<double> score(r.size(), -1e300);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (r[i] < -1.5) continue;
    const double n_eff = std::max(4.0, over[i] * independent_per_sample);
    score[i] = std::atanh(std::clamp(r[i], -0.999999, 0.999999)) - 1.0 / std::sqrt(n_eff - 3.0);
  }
  const auto best = static_cast<std::size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  LagScore s;
  if (r[best] < -1.5) return s;
  double delta = 0;
  if (best > 0 && best + 1 < r.size() && r[best - 1] > -1.5 && r[best + 1] > -1.5) {
    const double a = r[best - 1], b = r[best], d = r[best + 1];
    const double den = a - 2 * b + d;
    if (den < 0) delta = std::clamp(0.5 * (a - d) / den, -0.5, 0.5);
  }
  const auto best_lag = static_cast<std::ptrdiff_t>(best) - (inm - 1);
  s.offset = base + (static_cast<double>(best_lag) + delta) / h;
  s.r = r[best];
  s.overlap = over[best];
  const auto exclusion = static_cast<std::ptrdiff_t>(std::ceil(0.25 * h));
  for (std::size_t i = 0; i < r.size(); ++i)
    if (std::abs(static_cast<std::ptrdiff_t>(i) - static_cast<std::ptrdiff_t>(best)) > exclusion)
      s.second = std::max(s.second, r[i]);
  return s;
}

}  // namespace

std::vector<double> orientation_free_signal(const SensorStream& s) {
  std::vector<double> y;
  y.reserve(s.acc_g.size());
  for (const auto& a : s.acc_g) y.push_back(a.norm() - 1.0);
  return y;
}

SensorStream apply_sync(const SensorStream& s, double offset_s, double rate_ratio) {
  SensorStream out = s;
  for (double& t : out.times_s) t = rate_ratio * t + offset_s;
  classify_sample_times(out);
  return out;
}

SyncResult estimate_sync(const SensorStream& measured, const SensorStream& reference, const SyncOptions& o) {
  if (measured.samples() < 8 || reference.samples() < 8)
    throw InvalidArgument("synchronisation needs at least 8 samples in each stream");
  if (!(o.grid_hz > 0) || !(o.max_offset_s > 0) || !(o.max_drift >= 0 && o.max_drift < 0.5))
    throw InvalidArgument("synchronisation options out of range");
  const double slower = std::min(measured.rate_hz, reference.rate_hz);
  const double cutoff = o.cutoff_hz > 0 ? o.cutoff_hz : std::min(8.0, 0.35 * slower);
  const Signal m = prepared(measured, cutoff), v = prepared(reference, cutoff);

  LagScore best = score_ratio(m, v, 1.0, cutoff, o);
  double best_ratio = 1.0;
  const double span = std::min(v.t.back() - v.t.front(), m.t.back() - m.t.front());
  const bool drift = o.estimate_drift && o.max_drift > 0 && span >= o.min_drift_duration_s;
  if (drift) {
    auto search = [&](double centre, double half_width, double step) {
      const int n = static_cast<int>(std::ceil(half_width / step));
      for (int i = -n; i <= n; ++i) {
        const double r = centre + i * step;
        if (std::abs(r - 1.0) > o.max_drift + 1e-12) continue;
        const LagScore s = score_ratio(m, v, r, cutoff, o);
        if (s.r > best.r) {
          best = s;
          best_ratio = r;
        }
      }
    };
    const double coarse = std::min(0.002, 0.1 / span);
    search(1.0, o.max_drift, coarse);
    const double fine = coarse / 10.0;
    search(best_ratio, coarse, fine);
    const LagScore lo = score_ratio(m, v, best_ratio - fine, cutoff, o),
                   hi = score_ratio(m, v, best_ratio + fine, cutoff, o);
    const double den = lo.r - 2 * best.r + hi.r;
    if (lo.r > -1.5 && hi.r > -1.5 && den < 0) {
      const double delta = std::clamp(0.5 * (lo.r - hi.r) / den, -0.5, 0.5);
      const double refined = best_ratio + delta * fine;
      const LagScore s = score_ratio(m, v, refined, cutoff, o);
      if (s.r >= best.r - 1e-9) {
        best = s;
        best_ratio = refined;
      }
    }
  }
  SyncResult out;
  if (best.r < -1.5) return out;  // no admissible overlap
  out.offset_s = best.offset;
  out.rate_ratio = best_ratio;
  out.drift_estimated = drift;
  out.correlation = best.r;
  out.second_peak = best.second;
  out.confidence = std::clamp(best.r - std::max(0.0, best.second), 0.0, 1.0);
  out.overlap_samples = best.overlap;
  return out;
}

}  // namespace mg
