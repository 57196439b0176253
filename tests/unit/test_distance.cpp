#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/base/index.h"
#include "core/database/database.h"
#include "core/graph/distance.h"
#include "tests/unit/database_support.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

// The plain per-pair reference, written from the definition and independent of the library:
// gather both windows, take the weighted ground-plane centroids, solve the one-angle Procrustes
// problem on the centred points, then sum the weighted squared residuals after moving window j.
// Extended precision throughout.
long double reference_distance(const Database& db, int i, int j, int k) {
  const int J = db.point_count();
  long double sw = 0, ax = 0, az = 0, bx = 0, bz = 0;
  for (int m = 0; m < k; ++m)
    for (int p = 0; p < J; ++p) {
      const long double w = db.weights[ix(p)];
      sw += w;
      ax += w * db.point(i + m, p).x();
      az += w * db.point(i + m, p).z();
      bx += w * db.point(j + m, p).x();
      bz += w * db.point(j + m, p).z();
    }
  ax /= sw, az /= sw, bx /= sw, bz /= sw;
  long double num = 0, den = 0;
  for (int m = 0; m < k; ++m)
    for (int p = 0; p < J; ++p) {
      const long double w = db.weights[ix(p)];
      const long double x1 = db.point(i + m, p).x() - ax, z1 = db.point(i + m, p).z() - az;
      const long double x2 = db.point(j + m, p).x() - bx, z2 = db.point(j + m, p).z() - bz;
      num += w * (x1 * z2 - z1 * x2);
      den += w * (x1 * x2 + z1 * z2);
    }
  const long double th = std::atan2(num, den), c = std::cos(th), s = std::sin(th);
  long double d = 0;
  for (int m = 0; m < k; ++m)
    for (int p = 0; p < J; ++p) {
      const long double w = db.weights[ix(p)];
      const long double x2 = db.point(j + m, p).x() - bx, z2 = db.point(j + m, p).z() - bz;
      const long double ex = db.point(i + m, p).x() - ax - (c * x2 + s * z2);
      const long double ez = db.point(i + m, p).z() - az - (-s * x2 + c * z2);
      const long double ey = static_cast<long double>(db.point(i + m, p).y()) - db.point(j + m, p).y();
      d += w * (ex * ex + ey * ey + ez * ez);
    }
  return d;
}

using test::database_of;

struct Agreement {
  double worst = 0;  // largest |fast - ref| / ref
  int worst_i = -1, worst_j = -1;
  long pairs = 0;
};

// Compares a block of the fast path with the reference on every valid pair of it.
Agreement compare_block(const Database& db, const DistanceEngine& engine, int r0, int r1, int c0, int c1, int step) {
  const auto block = engine.block(r0, r1, c0, c1);
  Agreement a;
  for (int i = r0; i < r1; i += step)
    for (int j = c0; j < c1; j += step) {
      const float fast = block[ix(i - r0) * (c1 - c0) + (j - c0)];
      if (!engine.valid(i) || !engine.valid(j)) {
        EXPECT_EQ(fast, std::numeric_limits<float>::infinity()) << i << "," << j;
        continue;
      }
      if (i == j) continue;  // zero by definition; relative error has no meaning there
      const double ref = static_cast<double>(reference_distance(db, i, j, engine.window()));
      const double rel = std::abs(fast - ref) / ref;
      ++a.pairs;
      if (rel > a.worst) a.worst = rel, a.worst_i = i, a.worst_j = j;
    }
  return a;
}

TEST(Distance, FastPathMatchesTheReferenceOnCmuIncludingTakeBoundaries) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = database_of({{"131_01", "cmu-bvh/131_01.bvh"}, {"131_02", "cmu-bvh/131_02.bvh"}});
  ASSERT_EQ(db.takes.size(), 2u);
  const DistanceEngine engine(db, 10);
  const int boundary = db.takes[1].first;
  // Rows and columns straddle the boundary between the takes (windows crossing it are invalid).
  const Agreement a = compare_block(db, engine, boundary - 150, boundary + 150, 0, db.frames, 3);
  RecordProperty("worst_relative_error", std::to_string(a.worst));
  EXPECT_GT(a.pairs, 30000);
  EXPECT_LT(a.worst, 1e-4) << "at " << a.worst_i << "," << a.worst_j;
}

TEST(Distance, FastPathMatchesTheReferenceOnHdm05Markers) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = database_of({{"hdm05", "hdm05/HDM_dg_06-03_03_120.c3d"}});
  const DistanceEngine engine(db, 10);
  const Agreement a = compare_block(db, engine, 0, db.frames, 0, db.frames, 1);
  EXPECT_GT(a.pairs, 5000);
  EXPECT_LT(a.worst, 1e-4) << "at " << a.worst_i << "," << a.worst_j;
}

TEST(Distance, FastPathMatchesTheReferenceOnUtdMhadSkeletons) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = database_of({{"a01_s1_t1", "utd-mhad/a01_s1_t1.trajectories.csv"},
                                   {"a05_s1_t1", "utd-mhad/a05_s1_t1.trajectories.csv"},
                                   {"a10_s2_t2", "utd-mhad/a10_s2_t2.trajectories.csv"}});
  ASSERT_EQ(db.takes.size(), 3u);
  for (int k : {1, 5, 10}) {
    const DistanceEngine engine(db, k);
    const Agreement a = compare_block(db, engine, 0, db.frames, 0, db.frames, 1);
    EXPECT_GT(a.pairs, 10000);
    EXPECT_LT(a.worst, 1e-4) << "k " << k << " at " << a.worst_i << "," << a.worst_j;
  }
}

TEST(Distance, ExactPairAgreesWithTheReferenceAndAlignsWindowJOntoI) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = database_of({{"131_01", "cmu-bvh/131_01.bvh"}});
  const DistanceEngine engine(db, 10);
  for (const auto& [i, j] : {std::pair{20, 300}, std::pair{100, 410}, std::pair{5, 480}}) {
    const Alignment t = engine.pair(i, j);
    const double ref = static_cast<double>(reference_distance(db, i, j, 10));
    EXPECT_NEAR(t.distance, ref, 1e-9 * ref);
    // Moving window j by the alignment and summing directly gives the same value.
    double d = 0;
    for (int m = 0; m < 10; ++m)
      for (int p = 0; p < db.point_count(); ++p)
        d += (db.point(i + m, p).cast<double>() - apply_alignment(t, db.point(j + m, p).cast<double>())).squaredNorm();
    EXPECT_NEAR(d, ref, 1e-9 * ref);
  }
}

}  // namespace
}  // namespace mg

namespace mg {
namespace {

// Local minima by the documented rule, straight from a full matrix.
std::vector<LocalMinimum> minima_of(const DistanceEngine& e, const std::vector<float>& d, int gap) {
  const int n = e.frames();
  auto at = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= n || j >= n) return std::numeric_limits<float>::infinity();
    return d[ix(i) * n + j];
  };
  std::vector<LocalMinimum> out;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {
      const float v = at(i, j);
      if (!e.valid(i) || !e.valid(j) || (e.take_of(i) == e.take_of(j) && j - i < gap)) continue;
      if (v < at(i - 1, j - 1) && v < at(i - 1, j) && v < at(i - 1, j + 1) && v < at(i, j - 1) && v <= at(i, j + 1) &&
          v <= at(i + 1, j - 1) && v <= at(i + 1, j) && v <= at(i + 1, j + 1))
        out.push_back({i, j, v});
    }
  return out;
}

Database three_utd_takes() {
  return database_of({{"a01_s1_t1", "utd-mhad/a01_s1_t1.trajectories.csv"},
                      {"a01_s1_t2", "utd-mhad/a01_s1_t2.trajectories.csv"},
                      {"a05_s1_t1", "utd-mhad/a05_s1_t1.trajectories.csv"}});
}

TEST(DistanceScan, OneTileFindsExactlyTheMinimaOfTheFullMatrix) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = database_of(
      {{"a01_s1_t1", "utd-mhad/a01_s1_t1.trajectories.csv"}, {"a05_s1_t1", "utd-mhad/a05_s1_t1.trajectories.csv"}});
  ASSERT_LE(db.frames, 512);
  const DistanceEngine engine(db, 10);
  ScanParams params;
  params.trivial_gap = 0;
  params.tile = 512;
  const DistanceScan scan = scan_distances(engine, params);
  const auto full = engine.block(0, db.frames, 0, db.frames);
  const auto expected = minima_of(engine, full, 0);
  ASSERT_EQ(scan.minima.size(), expected.size());
  for (std::size_t m = 0; m < expected.size(); ++m) {
    EXPECT_EQ(scan.minima[m].i, expected[m].i);
    EXPECT_EQ(scan.minima[m].j, expected[m].j);
    EXPECT_EQ(scan.minima[m].distance, expected[m].distance);
  }
  // Every minimum agrees with the exact per-pair value.
  for (const auto& m : scan.minima)
    EXPECT_NEAR(m.distance, engine.pair(m.i, m.j).distance, 1e-4 * engine.pair(m.i, m.j).distance + 1e-9);
}

TEST(DistanceScan, SmallTilesAgreeWithTheFullMatrixAcrossTileEdges) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = three_utd_takes();
  const DistanceEngine engine(db, 10);
  ScanParams params;
  params.trivial_gap = 30;
  params.tile = 37;  // many tile edges, none aligned with a take boundary
  params.image_size = 50;
  const DistanceScan scan = scan_distances(engine, params);
  const auto full = engine.block(0, db.frames, 0, db.frames);
  const auto expected = minima_of(engine, full, 30);
  ASSERT_GT(expected.size(), 20u);
  std::size_t same = 0;
  for (const auto& m : expected)
    for (const auto& s : scan.minima)
      if (s.i == m.i && s.j == m.j && std::abs(s.distance - m.distance) <= 1e-4f * m.distance) ++same;
  // Values agree to 1e-4, so only near ties between neighbours may flip.
  EXPECT_GE(static_cast<double>(same), 0.98 * static_cast<double>(expected.size()));
  EXPECT_LE(scan.minima.size(), expected.size() + expected.size() / 50);
  // The minima's distances ascending: the scan's own, each once.
  const std::vector<float> sorted = scan.sorted_minimum_distances();
  ASSERT_EQ(sorted.size(), scan.minima.size());
  EXPECT_TRUE(std::is_sorted(sorted.begin(), sorted.end()));
  EXPECT_EQ(sorted.front(), std::min_element(scan.minima.begin(), scan.minima.end(), [](const auto& a, const auto& b) {
                              return a.distance < b.distance;
                            })->distance);

  // The histogram counts every non-trivial pair i < j of valid windows once.
  std::uint64_t pairs = 0;
  float lowest = std::numeric_limits<float>::infinity();
  for (int i = 0; i < db.frames; ++i)
    for (int j = i; j < db.frames; ++j)
      if (engine.valid(i) && engine.valid(j) && !(engine.take_of(i) == engine.take_of(j) && j - i < 30)) {
        ++pairs;
        lowest = std::min(lowest, full[ix(i) * db.frames + j]);
      }
  EXPECT_EQ(scan.histogram.total, pairs);
  EXPECT_LE(scan.histogram.quantile(0.0), lowest * 1.03);
  // The fraction of pairs below a distance, against the pairs counted here (the legend's histogram).
  for (const double q : {0.01, 0.05, 0.5}) {
    const double d = scan.histogram.quantile(q);
    std::uint64_t below = 0;
    for (int i = 0; i < db.frames; ++i)
      for (int j = i; j < db.frames; ++j)
        if (engine.valid(i) && engine.valid(j) && !(engine.take_of(i) == engine.take_of(j) && j - i < 30))
          below += full[ix(i) * db.frames + j] < d;
    EXPECT_NEAR(scan.histogram.fraction_below(d), static_cast<double>(below) / static_cast<double>(pairs),
                0.01 + q * 0.03)
        << q;
    EXPECT_NEAR(scan.histogram.fraction_below(d), q, 1e-4) << "the inverse of quantile";
  }
  EXPECT_EQ(scan.histogram.fraction_below(0), 0.0);
  EXPECT_DOUBLE_EQ(scan.histogram.fraction_below(1e30), 1.0);
  // The image is symmetric and its minimum is the matrix minimum over valid pairs (diagonal 0).
  ASSERT_EQ(scan.image.size(), 2500u);
  EXPECT_EQ(*std::min_element(scan.image.begin(), scan.image.end()), 0.f);
  for (int a = 0; a < 50; ++a)
    for (int b = 0; b < 50; ++b) EXPECT_EQ(scan.image[ix(a) * 50 + b], scan.image[ix(b) * 50 + a]);
  // Each pixel is the minimum over its block of the full matrix (valid pairs, both halves).
  std::vector<float> expected_image(2500, std::numeric_limits<float>::infinity());
  for (int i = 0; i < db.frames; ++i)
    for (int j = 0; j < db.frames; ++j) {
      auto& px = expected_image[ix(i * 50 / db.frames) * 50 + static_cast<std::size_t>(j * 50 / db.frames)];
      px = std::min(px, full[ix(i) * db.frames + j]);
    }
  for (std::size_t p = 0; p < expected_image.size(); ++p) {
    if (std::isinf(expected_image[p])) {
      EXPECT_TRUE(std::isinf(scan.image[p])) << p;
    } else {
      EXPECT_NEAR(scan.image[p], expected_image[p], 1e-4f * expected_image[p] + 1e-6f) << p;
    }
  }
}

TEST(DistanceScan, CancelStopsTheScan) {
  MG_REQUIRE_SHARED_DATA();
  const Database db = three_utd_takes();
  const DistanceEngine engine(db, 10);
  ScanParams params;
  params.tile = 32;
  std::atomic<int> calls{0};
  EXPECT_THROW(scan_distances(engine, params, [&](std::size_t, std::size_t) { return ++calls < 3; }), Cancelled);
  EXPECT_LT(calls.load(), 40);
}

}  // namespace
}  // namespace mg
