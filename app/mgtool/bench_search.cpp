// mgtool bench search: cost of one online search step per input frame, for databases of real
// UTD-MHAD wrist-sensor takes of growing size, in both modes (with the takes' gyroscopes), with
// the direct (non-incremental, accelerations only) matching of the input window against every
// database frame as the baseline of the same run.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/bench_common.h"
#include "core/base/index.h"
#include "core/database/database.h"
#include "core/database/manifest.h"
#include "core/demo/demo.h"
#include "core/graph/graph_build.h"
#include "core/runtime/local_search.h"
#include "core/runtime/match_search.h"
#include "core/runtime/synthesizer.h"

namespace mgtool {

using mg::ix;
namespace {

using Clock = std::chrono::steady_clock;

struct Cost {
  double median = 0, p99 = 0, max = 0;
  double steady_max = 0;  ///< the max after the first `settle` steps
};

// A session's first steps do what it does once: the first frame sums every window anew, and the
// tilt calibration (within its first 2 s) does again. `settle` steps are left out of steady_max.
Cost time_steps(const std::function<void(int)>& step, int steps, int settle = 0) {
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(steps));
  for (int t = 0; t < steps; ++t) {
    const auto t0 = Clock::now();
    step(t);
    us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
  }
  const std::vector<double> after(us.begin() + std::min<std::ptrdiff_t>(settle, steps - 1), us.end());
  return {quantile(us, 0.5), quantile(us, 0.99), quantile(us, 1.0), quantile(after, 1.0)};
}

}  // namespace

int bench_search(const SearchBenchArgs& a) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int frames : a.sizes) {
    const mg::Database db = utd_database(a.manifest, frames);
    const auto built = mg::build_motion_graph(db, mg::GraphParams{});
    // The input: the database's own sensor frames from a take in the middle, looped.
    const int S = db.sensor_count();
    auto input = [&](int t) { return &db.sensor((db.frames / 2 + t) % db.frames, 0); };
    auto rates = [&](int t) { return db.gyro_everywhere() ? &db.gyro((db.frames / 2 + t) % db.frames, 0) : nullptr; };
    nlohmann::ordered_json row{
        {"frames", db.frames}, {"takes", db.takes.size()}, {"nodes", built.stats.nodes}, {"edges", built.stats.edges}};
    const int settle = static_cast<int>(std::lround(2.0 * db.rate_hz)) + 1;
    for (const auto& mode : mg::search_modes()) {
      mg::SearchSettings settings;
      settings.mode = mg::search_mode_from_name(mode);
      auto search = mg::make_search(built.graph, db, settings);
      const Cost c = time_steps([&](int t) { search->step(input(t), rates(t)); }, a.steps, settle);
      row[mode] = {{"median_us", c.median}, {"p99_us", c.p99}, {"max_us", c.max}, {"max_after_2s_us", c.steady_max}};
    }
    // Like for like with the baseline below: one tempo, accelerations only, incremental sums.
    {
      mg::SearchSettings plain_settings;
      plain_settings.match.tempi = {1.0};
      plain_settings.match.gyro_weight = 0;
      auto plain = mg::make_search(built.graph, db, plain_settings);
      const Cost c = time_steps([&](int t) { plain->step(input(t), rates(t)); }, a.steps);
      row["match_one_tempo_no_gyro"] = {{"median_us", c.median}, {"p99_us", c.p99}, {"max_us", c.max}};
    }
    // Baseline: the windows of that mode, summed directly at every frame for each input frame.
    const int W = static_cast<int>(std::lround(mg::MatchParams{}.window_s * db.rate_hz));
    std::vector<double> d(static_cast<std::size_t>(db.frames));
    volatile double sink = 0;  // keeps the baseline's sums from being optimised away
    const int baseline_steps =
        std::max(20, std::min(a.steps, static_cast<int>(2e8 / (static_cast<double>(db.frames) * W))));
    const Cost base = time_steps(
        [&](int t) {
          for (int j = 0; j < db.frames; ++j) {
            const int first = db.takes[ix(db.take_of(j))].first;
            double s = 0;
            for (int i = 0; i < W; ++i)
              for (int k = 0; k < S; ++k)
                s += (input(std::max(0, t - i))[k].cast<double>() - db.sensor(std::max(first, j - i), k).cast<double>())
                         .squaredNorm();
            d[ix(j)] = s;
          }
          sink = sink + d[ix(t % db.frames)];
        },
        baseline_steps);
    row["gyro"] = db.gyro_everywhere();
    row["direct_matching"] = {{"median_us", base.median}, {"p99_us", base.p99}, {"steps", baseline_steps}};
    row["incremental_speedup"] =
        base.median / std::max(1e-9, row["match_one_tempo_no_gyro"]["median_us"].get<double>());
    rows.push_back(row);
  }
  // Synthesis: its cost per frame depends on the skeleton and the blends, not on the graph's size;
  // measured on the demo performer (the real recordings here have no skeleton), driven by the
  // match search with the performer's own sensor frames.
  nlohmann::ordered_json synth_row;
  {
    const mg::Database db = demo_database();
    const auto built = mg::build_motion_graph(db, mg::GraphParams{});
    auto search = mg::make_search(built.graph, db);
    std::vector<int> shown;
    shown.reserve(static_cast<std::size_t>(db.frames));
    for (int f = 0; f < db.frames; ++f) shown.push_back(search->step(&db.sensor(f, 0)).frame);
    mg::Synthesizer synth(db);
    int jumps = 0;
    for (std::size_t i = 1; i < shown.size(); ++i) jumps += shown[i] != shown[i - 1] + 1;
    const Cost c = time_steps([&](int t) { synth.push(shown[ix(t)]); }, static_cast<int>(shown.size()));
    synth_row = {{"frames", db.frames},    {"joints", synth.skeleton().size()},
                 {"pushed", shown.size()}, {"discontinuities", jumps},
                 {"median_us", c.median},  {"p99_us", c.p99},
                 {"max_us", c.max}};
  }
  nlohmann::ordered_json j;
  j["machine"] = machine_json();
  j["synthesis"] = synth_row;
  j["manifest"] = a.manifest;
  j["steps"] = a.steps;
  j["frame_budget_us_60fps"] = 1e6 / 60;
  j["sizes"] = rows;
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("{}\n", j["machine"].dump());
  fmt::print("{:>8} {:>6} {:>13} {:>13} {:>13} {:>13} {:>13} {:>15} {:>15}\n", "frames", "nodes", "paper med us",
             "paper p99 us", "match med us", "match p99 us", "match max us", "1-tempo med us", "direct med us");
  for (const auto& r : rows)
    fmt::print("{:>8} {:>6} {:>13.2f} {:>13.2f} {:>13.1f} {:>13.1f} {:>13.0f} {:>15.1f} {:>15.0f}\n",
               r["frames"].get<int>(), r["nodes"].get<int>(), r["paper"]["median_us"].get<double>(),
               r["paper"]["p99_us"].get<double>(), r["match"]["median_us"].get<double>(),
               r["match"]["p99_us"].get<double>(), r["match"]["max_after_2s_us"].get<double>(),
               r["match_one_tempo_no_gyro"]["median_us"].get<double>(),
               r["direct_matching"]["median_us"].get<double>());
  fmt::print(
      "match max us: the slowest step after the first 2 s (the first frame and the tilt calibration sum\n"
      "every window anew, once per session; max_us in --json has them)\n");
  fmt::print(
      "synthesis (demo performer, {} frames, {} joints, {} discontinuities): median {:.1f} us, p99 {:.1f} us, max "
      "{:.0f} us\n",
      synth_row["frames"].get<int>(), synth_row["joints"].get<int>(), synth_row["discontinuities"].get<int>(),
      synth_row["median_us"].get<double>(), synth_row["p99_us"].get<double>(), synth_row["max_us"].get<double>());
  fmt::print("one frame at 60 fps: {:.0f} us\n", 1e6 / 60);
  return 0;
}

}  // namespace mgtool
