// mgtool bench sync: virtual accelerometers and synchronisation over every take of a manifest,
// timed stage by stage, with the distribution of the estimated offsets and, per action, the
// correlation of measured and virtual acceleration magnitudes after synchronisation.
#include <fmt/format.h>
#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "app/mgtool/bench_common.h"
#include "app/mgtool/commands.h"
#include "core/database/manifest.h"
#include "core/database/take_sync.h"

namespace mgtool {
namespace {

struct BenchArgs {
  std::string manifest;
  bool json = false;
};

int bench_sync(const BenchArgs& a) {
  using clock = std::chrono::steady_clock;
  auto secs = [](clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const auto rows = mg::read_manifest(a.manifest);
  std::vector<mg::Take> takes;
  takes.reserve(rows.size());
  const auto t0 = clock::now();
  for (const auto& r : rows) takes.push_back(mg::import_manifest_row(r));
  const auto t1 = clock::now();
  std::vector<mg::SensorStream> virt;
  for (std::size_t i = 0; i < takes.size(); ++i) virt.push_back(mg::virtual_sensor(takes[i], rows[i].sensor_site));
  const auto t2 = clock::now();
  std::vector<mg::SyncResult> res;
  for (std::size_t i = 0; i < takes.size(); ++i) res.push_back(mg::estimate_sync(takes[i].sensors.at(0), virt[i]));
  const auto t3 = clock::now();

  std::vector<double> offsets, confidence, sure;
  std::map<std::string, std::vector<double>> r_by_action;
  int far = 0;
  for (std::size_t i = 0; i < res.size(); ++i) {
    offsets.push_back(res[i].offset_s);
    confidence.push_back(res[i].confidence);
    r_by_action[rows[i].action].push_back(res[i].correlation);
    far += std::abs(res[i].offset_s) > 0.5;
    if (res[i].confidence >= mg::kMinSyncConfidence) sure.push_back(res[i].offset_s);
  }
  const double n = static_cast<double>(takes.size());
  nlohmann::json j;
  j["machine"] = machine_json();
  j["trials"] = takes.size();
  j["seconds"] = {{"import", secs(t1 - t0)}, {"virtual", secs(t2 - t1)}, {"sync", secs(t3 - t2)}};
  j["ms_per_trial"] = {
      {"import", 1e3 * secs(t1 - t0) / n}, {"virtual", 1e3 * secs(t2 - t1) / n}, {"sync", 1e3 * secs(t3 - t2) / n}};
  j["offset_s"] = {{"p10", quantile(offsets, 0.1)}, {"median", quantile(offsets, 0.5)}, {"p90", quantile(offsets, 0.9)},
                   {"min", quantile(offsets, 0)},   {"max", quantile(offsets, 1)},      {"beyond_0_5_s", far}};
  j["confident_offset_s"] = {
      {"n", sure.size()}, {"p10", quantile(sure, 0.1)}, {"median", quantile(sure, 0.5)}, {"p90", quantile(sure, 0.9)}};
  j["confidence"] = {
      {"p10", quantile(confidence, 0.1)}, {"median", quantile(confidence, 0.5)}, {"p90", quantile(confidence, 0.9)}};
  nlohmann::json per_action;
  for (const auto& [action, rs] : r_by_action) per_action[action] = {{"n", rs.size()}, {"median_r", quantile(rs, 0.5)}};
  j["magnitude_correlation_by_action"] = per_action;
  nlohmann::json trials = nlohmann::json::array();
  for (std::size_t i = 0; i < res.size(); ++i)
    trials.push_back({{"take", rows[i].take},
                      {"action", rows[i].action},
                      {"offset_s", res[i].offset_s},
                      {"correlation", res[i].correlation},
                      {"confidence", res[i].confidence}});
  j["per_trial"] = trials;
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("machine: {}, {} hardware threads (single-threaded run)\n", cpu_model(),
             std::thread::hardware_concurrency());
  fmt::print("{} trials from {}\n", takes.size(), a.manifest);
  fmt::print("  import   {:7.3f} s  {:6.3f} ms/trial  (baseline: reading the files)\n", secs(t1 - t0),
             1e3 * secs(t1 - t0) / n);
  fmt::print("  virtual  {:7.3f} s  {:6.3f} ms/trial\n", secs(t2 - t1), 1e3 * secs(t2 - t1) / n);
  fmt::print("  sync     {:7.3f} s  {:6.3f} ms/trial\n", secs(t3 - t2), 1e3 * secs(t3 - t2) / n);
  fmt::print("offsets: p10 {:+.3f}  median {:+.3f}  p90 {:+.3f}  min {:+.3f}  max {:+.3f} s; {} beyond 0.5 s\n",
             quantile(offsets, 0.1), quantile(offsets, 0.5), quantile(offsets, 0.9), quantile(offsets, 0),
             quantile(offsets, 1), far);
  fmt::print("offsets with confidence >= {}: {} trials, p10 {:+.3f}  median {:+.3f}  p90 {:+.3f} s\n",
             mg::kMinSyncConfidence, sure.size(), quantile(sure, 0.1), quantile(sure, 0.5), quantile(sure, 0.9));
  fmt::print("confidence: p10 {:.2f}  median {:.2f}  p90 {:.2f}\n", quantile(confidence, 0.1),
             quantile(confidence, 0.5), quantile(confidence, 0.9));
  fmt::print("median correlation of |a| (measured vs virtual, after sync) by action:\n");
  for (const auto& [action, rs] : r_by_action)
    fmt::print("  {:<18} {:3} trials  r {:.2f}\n", action, rs.size(), quantile(rs, 0.5));
  return 0;
}

}  // namespace

Action add_bench_commands(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  auto d = std::make_shared<DistanceBenchArgs>();
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks on real data");
  bench->require_subcommand(1);
  CLI::App* s = bench->add_subcommand("sync", "Virtual accelerometers and synchronisation on every take of a manifest");
  s->add_option("--manifest", a->manifest, "manifest CSV")->required()->check(CLI::ExistingFile);
  s->add_flag("--json", a->json, "print JSON");
  CLI::App* dist =
      bench->add_subcommand("distance", "All-pairs frame distance: fast path, naive reference and GEMM throughput");
  dist->add_option("--takes", d->takes,
                   "motion files of the database (default: the CMU 131 BVH takes in ../shared/data)")
      ->check(CLI::ExistingFile);
  dist->add_option("--frames", d->frames, "database frames (beyond the takes: re-timed, turned copies of them)")
      ->check(CLI::Range(16, 200000));
  dist->add_option("--window", d->window, "window k in frames")->check(CLI::Range(1, 240));
  dist->add_option("--threads", d->threads, "threads (0: all)")->check(CLI::Range(0, 256));
  dist->add_option("--rate", d->rate, "database frame rate, Hz")->check(CLI::Range(10.0, 480.0));
  dist->add_option("--naive-rows", d->naive_rows, "rows of the matrix the naive reference computes")
      ->check(CLI::Range(1, 100000));
  dist->add_option("--table", d->table, "database sizes of the table (each in a fresh process)");
  dist->add_flag("--no-table", d->no_table, "skip the table");
  dist->add_flag("--single", d->single, "measure one size only and print it as one JSON line");
  dist->add_flag("--json", d->json, "print JSON");
  auto q = std::make_shared<SearchBenchArgs>();
  CLI::App* search =
      bench->add_subcommand("search", "Online search cost per input frame (both modes) against direct matching");
  search
      ->add_option("--manifest", q->manifest, "manifest whose right_wrist takes make the databases (default: UTD-MHAD)")
      ->check(CLI::ExistingFile);
  search->add_option("--frames", q->sizes, "database sizes (default 1000 10000 100000)")
      ->check(CLI::Range(100, 200000));
  search->add_option("--steps", q->steps, "input frames timed per mode (default 3000)")->check(CLI::Range(10, 1000000));
  search->add_flag("--json", q->json, "print JSON");
  auto b = std::make_shared<BuildBenchArgs>();
  CLI::App* build = bench->add_subcommand(
      "build", "The whole motion-graph build per stage, peak memory, and the graph file's size and load time");
  build
      ->add_option("--manifest", b->manifest,
                   "manifest whose right_wrist takes make the databases, repeated with variations past its end "
                   "(default: UTD-MHAD)")
      ->check(CLI::ExistingFile);
  build->add_option("--frames", b->sizes, "database sizes (default 10000 50000 200000), each in its own process")
      ->check(CLI::Range(100, 2000000));
  build
      ->add_option("--quantile", b->quantile,
                   "threshold: the fraction of pairs below it (default 0.05, the build's; a database 100 times "
                   "larger wants one about 100 times smaller for a graph of the same density)")
      ->check(CLI::Range(1e-7, 0.5));
  CLI::Option* approximate =
      build->add_flag("--approximate", b->approximate,
                      "find the candidates with the approximate search (nearest windows by pose features) instead of "
                      "the exact scan of every pair");
  build
      ->add_option("--neighbours", b->neighbours,
                   "with --approximate: at most this many neighbours per window (default 64)")
      ->check(CLI::Range(1, 1024))
      ->needs(approximate);
  build->add_flag("--single", b->single, "build the first size only and print it as one JSON line");
  build->add_flag("--json", b->json, "print JSON");
  auto c = std::make_shared<CandidatesBenchArgs>();
  CLI::App* cand = bench->add_subcommand(
      "candidates", "The approximate candidate search against the exact scan: recall, cost and sampled threshold");
  cand->add_option("--manifest", c->manifest,
                   "manifest whose right_wrist takes make the databases, repeated with variations past its end "
                   "(default: UTD-MHAD)")
      ->check(CLI::ExistingFile);
  cand->add_option("--frames", c->sizes,
                   "database sizes (default 20000); the exact scan runs at each (N^2: about 30 minutes at a million "
                   "frames on two cores)")
      ->check(CLI::Range(100, 2000000));
  cand->add_option("--neighbours", c->neighbours, "nearest windows per window to try (default 4 8 16 32)")
      ->check(CLI::Range(1, 1024));
  cand->add_option("--quantiles", c->quantiles,
                   "thresholds as fractions of the pairs below them (default 0.001 0.005 0.05; the build's default "
                   "is 0.05)")
      ->check(CLI::Range(1e-6, 0.5));
  cand->add_flag("--json", c->json, "print JSON");
  auto l = std::make_shared<LiveBenchArgs>();
  CLI::App* live = bench->add_subcommand(
      "live", "Scripted controllers at their real rates through drivers, manager, assembler, search and synthesis");
  live->add_option("--devices", l->devices, "controllers (default 4)")->check(CLI::Range(1, 16));
  live->add_option("--seconds", l->seconds, "wall-clock seconds to run (default 5)")->check(CLI::Range(0.5, 600.0));
  live->add_flag("--json", l->json, "print JSON");
  return [a, d, q, l, b, c, dist, search, live, build, cand]() {
    if (live->parsed()) return bench_live(*l);
    if (cand->parsed()) return bench_candidates(*c);
    if (build->parsed()) return bench_build(*b);
    return dist->parsed() ? bench_distance(*d) : search->parsed() ? bench_search(*q) : bench_sync(*a);
  };
}

}  // namespace mgtool
