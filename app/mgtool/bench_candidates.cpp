// mgtool bench candidates: the approximate candidate search (approximate_search.h) against the
// exact scan on the same database, at the exact threshold: its recall of the exact candidates,
// what it costs, and how far its sampled threshold is from the exact one. The exact scan is the
// baseline, measured in the same run.
#include <algorithm>
#include <chrono>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/bench_common.h"
#include "core/graph/approximate_search.h"
#include "core/graph/graph_build.h"

namespace mgtool {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The fraction of `exact` with a candidate of `found` within `slack` frames in both i and j.
double recall(const std::vector<mg::Candidate>& exact, const std::vector<mg::Candidate>& found, int slack) {
  if (exact.empty()) return 1;
  std::multiset<std::pair<int, int>> by_i;
  for (const auto& c : found) by_i.insert({c.i, c.j});
  std::size_t hit = 0;
  for (const auto& c : exact) {
    bool near = false;
    for (auto it = by_i.lower_bound({c.i - slack, c.j - slack}); it != by_i.end() && it->first <= c.i + slack; ++it)
      if (std::abs(it->second - c.j) <= slack) {
        near = true;
        break;
      }
    hit += near;
  }
  return static_cast<double>(hit) / static_cast<double>(exact.size());
}

nlohmann::ordered_json run_size(const CandidatesBenchArgs& a, int frames) {
  const mg::Database db = utd_database(a.manifest, frames);
  const mg::GraphParams gp;
  const mg::DistanceEngine engine(db, gp.window);
  mg::ScanParams sp;
  sp.trivial_gap = std::max(0, static_cast<int>(std::lround(gp.trivial_gap_s * db.rate_hz)));
  const int spacing = gp.candidate_spacing > 0 ? gp.candidate_spacing : gp.window;

  auto t = Clock::now();
  const mg::DistanceScan exact_scan = mg::scan_distances(engine, sp);
  const double scan_s = since(t);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (double q : a.quantiles) {
    t = Clock::now();
    const double threshold = exact_scan.histogram.quantile(q);
    const auto exact = mg::select_candidates(engine, exact_scan, threshold, spacing);
    const double exact_s = scan_s + since(t);

    nlohmann::ordered_json runs = nlohmann::ordered_json::array();
    for (int k : a.neighbours) {
      mg::ApproximateParams ap;
      ap.neighbours = k;
      mg::ApproximateStats st;
      t = Clock::now();
      const mg::DistanceScan scan = mg::approximate_scan(engine, sp, threshold, q, ap, &st);
      const auto found = mg::select_candidates(engine, scan, threshold, spacing);
      const double approx_s = since(t);
      // Its own threshold, from the sampled histogram, against the exact one.
      const double sampled = scan.histogram.quantile(q);
      runs.push_back(
          {{"neighbours", k},
           {"dimensions", st.dimensions},
           {"seconds", approx_s},
           {"stage_s",
            {{"sample", st.sample_s}, {"features", st.features_s}, {"index", st.index_s}, {"search", st.search_s}}},
           {"seeds", st.seeds},
           {"evaluated", st.evaluated},
           {"minima", scan.minima.size()},
           {"candidates", found.size()},
           {"recall", recall(exact, found, 0)},
           {"recall_2_frames", recall(exact, found, 2)},
           {"sampled_threshold", sampled},
           {"threshold_error", sampled / threshold - 1}});
    }
    out.push_back(
        {{"frames", db.frames},
         {"points", db.point_count()},
         {"pairs", exact_scan.histogram.total},
         {"quantile", q},
         {"threshold", threshold},
         {"exact", {{"seconds", exact_s}, {"minima", exact_scan.minima.size()}, {"candidates", exact.size()}}},
         {"approximate", runs}});
  }
  return out;
}

}  // namespace

int bench_candidates(const CandidatesBenchArgs& a) {
  nlohmann::ordered_json j;
  j["machine"] = machine_json();
  j["manifest"] = a.manifest;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int n : a.sizes) {
    if (!a.json) fmt::print(stderr, "{} frames ...\n", n);
    for (auto& r : run_size(a, n)) rows.push_back(r);
  }
  j["runs"] = rows;
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("machine: {}, {} hardware threads\n", cpu_model(), std::thread::hardware_concurrency());
  fmt::print("{:>8} {:>7} {:>10} {:>9} {:>9} | {:>4} {:>3} {:>8} {:>8} {:>10} {:>9} {:>7} {:>9} {:>9}\n", "frames", "q",
             "exact s", "exact c.", "threshold", "k", "dim", "approx s", "speed-up", "evaluated", "found c.", "recall",
             "recall+-2", "thr. err");
  for (const auto& r : rows)
    for (const auto& x : r["approximate"])
      fmt::print(
          "{:>8} {:>6.3g}% {:>10.2f} {:>9} {:>9.4g} | {:>4} {:>3} {:>8.2f} {:>8.1f} {:>10} {:>9} {:>7.3f} {:>9.3f} "
          "{:>+8.2f}%\n",
          r["frames"].get<int>(), 100 * r["quantile"].get<double>(), r["exact"]["seconds"].get<double>(),
          r["exact"]["candidates"].get<int>(), r["threshold"].get<double>(), x["neighbours"].get<int>(),
          x["dimensions"].get<int>(), x["seconds"].get<double>(),
          r["exact"]["seconds"].get<double>() / x["seconds"].get<double>(), x["evaluated"].get<std::uint64_t>(),
          x["candidates"].get<int>(), x["recall"].get<double>(), x["recall_2_frames"].get<double>(),
          100 * x["threshold_error"].get<double>());
  fmt::print(
      "exact s: the full scan and candidate selection (the baseline); approx s: sampling, features, index, search and\n"
      "selection at the exact threshold; recall: exact candidates found at the same frames (+-2: within 2 frames);\n"
      "thr. err: the threshold the approximate build would take from its sampled histogram, against the exact one\n");
  return 0;
}

}  // namespace mgtool
