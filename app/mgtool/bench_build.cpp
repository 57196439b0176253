// mgtool bench build: the whole motion-graph build, stage by stage, on databases of real
// UTD-MHAD takes (repeated with variations past the recordings' end) of growing size, each size
// in a fresh process so that its peak memory is its own, with the graph file's size and the time
// to save and load it. The baseline of each row is the database's own import (reading the files),
// measured in the same process.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/bench_common.h"
#include "core/graph/graph_build.h"
#include "core/graph/graph_file.h"

namespace mgtool {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

nlohmann::ordered_json run_one(const BuildBenchArgs& a, int frames) {
  const auto t0 = Clock::now();
  const mg::Database db = utd_database(a.manifest, frames);
  const double import_s = since(t0);
  const double rss_database = peak_rss_mb();
  mg::GraphParams params;
  params.threshold_quantile = a.quantile;
  params.approximate = a.approximate;
  params.approximate_neighbours = a.neighbours;
  const auto built = mg::build_motion_graph(db, params);
  const auto& st = built.stats;
  const double rss_build = peak_rss_mb();
  const auto file = std::filesystem::temp_directory_path() / fmt::format("mgtool-bench-build-{}.mggraph", getpid());
  auto t = Clock::now();
  mg::save_graph(built.graph, file);
  const double save_s = since(t);
  const auto bytes = std::filesystem::file_size(file);
  t = Clock::now();
  const mg::MotionGraph back = mg::load_graph(file);
  const double load_s = since(t);
  std::filesystem::remove(file);
  const auto& s = st.seconds;
  nlohmann::ordered_json stages{{"distance", s.distance}, {"candidates", s.candidates}, {"graph", s.graph},
                                {"prune", s.prune},       {"merge", s.merge},           {"default", s.default_}};
  nlohmann::ordered_json share;
  for (const auto& [k, v] : stages.items()) share[k] = v.get<double>() / std::max(1e-9, s.total);
  return {{"frames", db.frames},
          {"takes", db.takes.size()},
          {"points", db.point_count()},
          {"pairs", st.pairs},
          {"candidates", st.candidates},
          {"nodes", st.nodes},
          {"edges", st.edges},
          {"edges_stored", back.edges.size()},
          {"import_s", import_s},
          {"seconds", stages},
          {"total_s", s.total},
          {"share", share},
          {"peak_rss_mb", {{"database", rss_database}, {"build", rss_build}, {"end", peak_rss_mb()}}},
          {"file", {{"bytes", bytes}, {"save_s", save_s}, {"load_s", load_s}}},
          {"approximate", a.approximate ? nlohmann::ordered_json{{"neighbours", a.neighbours},
                                                                 {"dimensions", st.approximate.dimensions},
                                                                 {"seeds", st.approximate.seeds},
                                                                 {"evaluated", st.approximate.evaluated},
                                                                 {"sample_s", st.approximate.sample_s},
                                                                 {"features_s", st.approximate.features_s},
                                                                 {"index_s", st.approximate.index_s},
                                                                 {"search_s", st.approximate.search_s}}
                                        : nlohmann::ordered_json()}};
}

}  // namespace

int bench_build(const BuildBenchArgs& a) {
  if (a.single) {
    fmt::print("{}\n", run_one(a, a.sizes.at(0)).dump());
    return 0;
  }
  nlohmann::ordered_json j;
  j["machine"] = machine_json();
  j["manifest"] = a.manifest;
  j["quantile"] = a.quantile;
  nlohmann::json rows = nlohmann::json::array();
  for (int n : a.sizes) {
    if (!a.json) fmt::print(stderr, "building {} frames ...\n", n);
    rows.push_back(child_json(
        fmt::format("'{}' bench build --single --frames {} --manifest '{}' --quantile {}{}", self_executable(), n,
                    a.manifest, a.quantile,
                    a.approximate ? fmt::format(" --approximate --neighbours {}", a.neighbours) : std::string()),
        fmt::format("the {}-frame build", n)));
  }
  j["runs"] = rows;
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("machine: {}, {} hardware threads\n", cpu_model(), std::thread::hardware_concurrency());
  fmt::print("{:>8} {:>7} {:>8} {:>9} | {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} | {:>8} {:>8} | {:>8} {:>7} {:>7}\n",
             "frames", "nodes", "edges", "import s", "distance", "cand.", "graph", "prune", "merge", "default",
             "total s", "peak MB", "file MB", "save s", "load s");
  for (const auto& r : rows) {
    const auto& s = r["seconds"];
    fmt::print(
        "{:>8} {:>7} {:>8} {:>9.2f} | {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} {:>8.2f} | {:>8.1f} {:>8.0f} | "
        "{:>8.1f} {:>7.2f} {:>7.2f}\n",
        r["frames"].get<int>(), r["nodes"].get<int>(), r["edges"].get<int>(), r["import_s"].get<double>(),
        s["distance"].get<double>(), s["candidates"].get<double>(), s["graph"].get<double>(), s["prune"].get<double>(),
        s["merge"].get<double>(), s["default"].get<double>(), r["total_s"].get<double>(),
        r["peak_rss_mb"]["build"].get<double>(), r["file"]["bytes"].get<double>() / 1e6,
        r["file"]["save_s"].get<double>(), r["file"]["load_s"].get<double>());
  }
  fmt::print("import s: reading the takes (the baseline, not part of the build); each size ran in its own process\n");
  if (a.approximate)
    fmt::print("distance: the approximate candidate search ({} neighbours per window), not the exact scan\n",
               a.neighbours);
  return 0;
}

}  // namespace mgtool
