// The approximate candidate search against the exact scan on real UTD-MHAD takes: what it finds
// are true local minima of D with their exact distances, it finds nearly all of the exact
// candidates at a threshold of a sparse graph, its sampled histogram has the scan's pair count
// and quantiles, and an approximate build's graph file says how it was made.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <set>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/database/project.h"
#include "core/graph/approximate_search.h"
#include "core/graph/graph_build.h"
#include "core/graph/graph_file.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

struct Fixture {
  Database db;
  std::unique_ptr<DistanceEngine> engine;
  ScanParams sp;
  DistanceScan exact;
};

// 60 takes of the manifest (about 7,000 frames), window 10, the build's trivial gap. Every
// performer of UTD-MHAD faces the camera: each take is turned about the vertical by its own
// angle and moved on the floor, which changes no distance but asks the search to find
// neighbours whatever way they face.
const Fixture& utd() {
  static const Fixture f = [] {
    Fixture x;
    const auto dir = test::scratch_dir("approximate_utd");
    x.db = build_database(project_from_manifest(test::small_utd_manifest(dir, 60)));
    const int n_points = static_cast<int>(x.db.points.size());
    for (std::size_t t = 0; t < x.db.takes.size(); ++t) {
      const float angle = 2.39996f * static_cast<float>(t);  // the golden angle: no two alike
      const Eigen::Matrix3f turn = Eigen::AngleAxisf(angle, Eigen::Vector3f::UnitY()).toRotationMatrix();
      const Eigen::Vector3f move(static_cast<float>(t % 5), 0, static_cast<float>(t % 3));
      const auto& take = x.db.takes[t];
      for (int fr = take.first; fr < take.first + take.frames; ++fr)
        for (int p = 0; p < n_points; ++p) {
          auto& q = x.db.clouds[ix(fr) * ix(n_points) + ix(p)];
          q = turn * q + move;
        }
    }
    x.engine = std::make_unique<DistanceEngine>(x.db, 10);
    x.sp.trivial_gap = static_cast<int>(std::lround(GraphParams{}.trivial_gap_s * x.db.rate_hz));
    x.exact = scan_distances(*x.engine, x.sp);
    return x;
  }();
  return f;
}

ApproximateParams small_sample() {
  ApproximateParams p;
  p.sample_pairs = 300000;  // the default's two million would only slow the sanitizer build down
  return p;
}

TEST(ApproximateSearch, FindsTheExactCandidatesOfASparseGraphAsTrueMinima) {
  MG_REQUIRE_SHARED_DATA();
  const Fixture& f = utd();
  ASSERT_GT(f.db.frames, 6000);
  const double threshold = f.exact.histogram.quantile(0.002);
  ApproximateStats st;
  const DistanceScan approx = approximate_scan(*f.engine, f.sp, threshold, 0, small_sample(), &st);
  EXPECT_EQ(approx.image_size, 0);
  EXPECT_DOUBLE_EQ(st.threshold, threshold);
  ASSERT_GT(approx.minima.size(), 50u);

  // Each minimum is one of the exact scan's, at its distance, and is a local minimum of the
  // full-resolution block around it (computed here, independently of both searches).
  std::set<std::pair<int, int>> exact_minima;
  for (const auto& m : f.exact.minima) exact_minima.insert({m.i, m.j});
  int in_exact = 0;
  for (const auto& m : approx.minima) {
    EXPECT_LE(m.distance, threshold * (1 + 1e-4));
    EXPECT_LT(m.i, m.j);
    in_exact += exact_minima.count({m.i, m.j}) != 0;
    const int n = f.engine->frames();
    const int r0 = std::max(0, m.i - 1), r1 = std::min(n, m.i + 2), c0 = std::max(0, m.j - 1),
              c1 = std::min(n, m.j + 2);
    const auto block = f.engine->block(r0, r1, c0, c1);
    const auto at = [&](int a, int b) { return block[ix(a - r0) * ix(c1 - c0) + ix(b - c0)]; };
    EXPECT_NEAR(at(m.i, m.j), m.distance, 1e-3 * std::max(1.0f, m.distance)) << m.i << "," << m.j;
    for (int a = r0; a < r1; ++a)
      for (int b = c0; b < c1; ++b) {
        EXPECT_GE(at(a, b), at(m.i, m.j)) << m.i << "," << m.j << " against " << a << "," << b;
      }
  }
  EXPECT_GE(in_exact, static_cast<int>(0.99 * static_cast<double>(approx.minima.size())));

  // The candidates: nearly all of the exact search's, at the same frames.
  const auto exact = select_candidates(*f.engine, f.exact, threshold, 10);
  const auto found = select_candidates(*f.engine, approx, threshold, 10);
  std::set<std::pair<int, int>> got;
  for (const auto& c : found) got.insert({c.i, c.j});
  int hit = 0;
  for (const auto& c : exact) hit += got.count({c.i, c.j}) != 0;
  ASSERT_GT(exact.size(), 50u);
  EXPECT_GE(hit, static_cast<int>(0.95 * static_cast<double>(exact.size())))
      << hit << " of " << exact.size() << " exact candidates found";
  // ... measuring far fewer pairs than the scan.
  EXPECT_LT(st.evaluated, f.exact.histogram.total / 4);
}

TEST(ApproximateSearch, TheSampledHistogramHasTheScansPairsAndQuantiles) {
  MG_REQUIRE_SHARED_DATA();
  const Fixture& f = utd();
  constexpr double kSamples = 300000;
  const DistanceHistogram h = sample_histogram(*f.engine, f.sp.trivial_gap, static_cast<std::size_t>(kSamples), 7);
  // The pair count is exact (the counts are scaled to it; rounding moves each bin by under 1).
  EXPECT_NEAR(static_cast<double>(h.total), static_cast<double>(f.exact.histogram.total),
              static_cast<double>(h.counts.size()));
  // The sampled quantile cuts off the fraction q of the scan's pairs, within four binomial
  // standard errors of the sample (and 2 % of q for the bins' interpolation).
  for (double q : {0.001, 0.01, 0.05, 0.5})
    EXPECT_NEAR(f.exact.histogram.fraction_below(h.quantile(q)), q, 4 * std::sqrt(q * (1 - q) / kSamples) + 0.02 * q)
        << "quantile " << q;
  // The same pairs for a seed, however many threads draw them.
  const DistanceHistogram one = sample_histogram(*f.engine, f.sp.trivial_gap, 20000, 7, 1);
  const DistanceHistogram two = sample_histogram(*f.engine, f.sp.trivial_gap, 20000, 7, 2);
  EXPECT_EQ(one.counts, two.counts);
}

TEST(ApproximateSearch, GivesTheSameMinimaOnAnyThreadCountAndCancels) {
  MG_REQUIRE_SHARED_DATA();
  const Fixture& f = utd();
  const double threshold = f.exact.histogram.quantile(0.001);
  ApproximateParams p = small_sample();
  p.threads = 1;
  const DistanceScan one = approximate_scan(*f.engine, f.sp, threshold, 0, p);
  p.threads = 2;
  const DistanceScan two = approximate_scan(*f.engine, f.sp, threshold, 0, p);
  ASSERT_EQ(one.minima.size(), two.minima.size());
  for (std::size_t k = 0; k < one.minima.size(); ++k) {
    EXPECT_EQ(one.minima[k].i, two.minima[k].i);
    EXPECT_EQ(one.minima[k].j, two.minima[k].j);
  }
  std::atomic<int> calls{0};
  EXPECT_THROW(approximate_scan(*f.engine, f.sp, threshold, 0, p, nullptr,
                                [&](std::size_t, std::size_t) { return ++calls < 3; }),
               Cancelled);
  EXPECT_THROW(
      [&] {
        ApproximateParams bad = p;
        bad.neighbours = 0;
        approximate_scan(*f.engine, f.sp, threshold, 0, bad);
      }(),
      InvalidArgument);
}

TEST(ApproximateSearch, AnApproximateBuildSaysSoInItsGraphFile) {
  MG_REQUIRE_SHARED_DATA();
  const Fixture& f = utd();
  GraphParams params;
  params.threshold_quantile = 0.002;
  params.approximate = true;
  params.approximate_neighbours = 32;
  const BuildResult built = build_motion_graph(f.db, params);
  EXPECT_GT(built.stats.candidates, 50);
  EXPECT_GT(built.stats.approximate.seeds, 0u);
  EXPECT_GT(built.graph.alive_edges(EdgeKind::transition), 0);
  const auto dir = test::scratch_dir("approximate_graph");
  save_graph(built.graph, dir / "a.mggraph");
  const MotionGraph back = load_graph(dir / "a.mggraph");
  EXPECT_TRUE(back.params.approximate);
  EXPECT_EQ(back.params.approximate_neighbours, 32);
  // An exact build's file has no such entry (its bytes are what they always were), and a file
  // that names another search is refused.
  nlohmann::json exact = nlohmann::json::parse(graph_to_json(MotionGraph{}));
  EXPECT_FALSE(exact["params"].contains("candidate_search"));
  nlohmann::json text = nlohmann::json::parse(graph_to_json(back));
  EXPECT_EQ(text["params"]["candidate_search"], "approximate");
  text["params"]["candidate_search"] = "guess";
  EXPECT_THROW(graph_from_json(text.dump(), "t.mggraph"), std::exception);
  text["params"]["candidate_search"] = "exact";
  EXPECT_FALSE(graph_from_json(text.dump(), "t.mggraph").params.approximate);
  text["params"]["candidate_search"] = "approximate";
  text["params"]["approximate_neighbours"] = 0;
  EXPECT_THROW(graph_from_json(text.dump(), "t.mggraph"), std::exception);
}

}  // namespace
}  // namespace mg
