#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/base/index.h"
#include "core/database/database.h"
#include "core/graph/alignment.h"
#include "tests/unit/database_support.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

// Independent reference: a dense scan over theta; for each theta the best translation is the
// difference of the weighted centroids (a least-squares fact), then a golden-section polish.
double brute_force(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b,
                   const std::vector<float>& w, double& best_theta) {
  auto cost = [&](double th) {
    const double c = std::cos(th), s = std::sin(th);
    Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
    double sw = 0;
    std::vector<Eigen::Vector3d> rb(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) {
      rb[i] = Eigen::Vector3d(c * b[i].x() + s * b[i].z(), b[i].y(), -s * b[i].x() + c * b[i].z());
      ca += w[i] * a[i].cast<double>();
      cb += w[i] * rb[i];
      sw += w[i];
    }
    Eigen::Vector3d t = (ca - cb) / sw;
    t.y() = 0;
    double d = 0;
    for (std::size_t i = 0; i < b.size(); ++i) d += w[i] * (a[i].cast<double>() - rb[i] - t).squaredNorm();
    return d;
  };
  double best = 1e300;
  for (int k = 0; k < 7200; ++k) {
    const double th = -M_PI + k * (2 * M_PI / 7200);
    const double d = cost(th);
    if (d < best) best = d, best_theta = th;
  }
  double lo = best_theta - 2 * M_PI / 7200, hi = best_theta + 2 * M_PI / 7200;
  for (int it = 0; it < 80; ++it) {
    const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
    if (cost(m1) < cost(m2))
      hi = m2;
    else
      lo = m1;
  }
  best_theta = 0.5 * (lo + hi);
  return cost(best_theta);
}

TEST(Alignment, RecoversAKnownTurnAndShift) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Eigen::Vector3f> b(40), a(40);
  std::vector<float> w(40);
  Alignment truth;
  truth.theta = 2.1;
  truth.dx = 0.7;
  truth.dz = -1.3;
  for (int i = 0; i < 40; ++i) {
    b[ix(i)] = Eigen::Vector3f(u(rng), 1 + u(rng), u(rng));
    a[ix(i)] = apply_alignment(truth, b[ix(i)].cast<double>()).cast<float>();
    w[ix(i)] = 0.5f + 0.5f * std::abs(u(rng));
  }
  const Alignment t = align_point_clouds(a.data(), b.data(), w.data(), 40);
  EXPECT_NEAR(t.theta, 2.1, 1e-5);
  EXPECT_NEAR(t.dx, 0.7, 1e-5);
  EXPECT_NEAR(t.dz, -1.3, 1e-5);
  EXPECT_LT(t.distance, 1e-9);
}

TEST(Alignment, MatchesABruteForceSearchOnRealWindows) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = test::database_of({{"131_01", "cmu-bvh/131_01.bvh"}});
  const int k = 10, n = db.point_count() * k;
  for (const auto& [i, j] : {std::pair{20, 300}, std::pair{100, 410}, std::pair{250, 251}, std::pair{5, 480}}) {
    std::vector<Eigen::Vector3f> a(db.clouds.begin() + i * db.point_count(),
                                   db.clouds.begin() + (i + k) * db.point_count());
    std::vector<Eigen::Vector3f> b(db.clouds.begin() + j * db.point_count(),
                                   db.clouds.begin() + (j + k) * db.point_count());
    std::vector<float> w(static_cast<std::size_t>(n), 1.0f);
    const Alignment t = align_point_clouds(a.data(), b.data(), w.data(), n);
    double theta = 0;
    const double ref = brute_force(a, b, w, theta);
    EXPECT_NEAR(t.distance, ref, 1e-6 * std::max(1.0, ref)) << i << "," << j;
    EXPECT_NEAR(std::remainder(t.theta - theta, 2 * M_PI), 0.0, 1e-4) << i << "," << j;
  }
}

}  // namespace
}  // namespace mg
