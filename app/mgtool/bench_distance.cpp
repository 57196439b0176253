// mgtool bench distance: the all-pairs Kovar distance (the fast path of core/graph/distance.h)
// against, in the same run, the plain per-pair computation on a subset of rows and this
// machine's single-precision GEMM throughput (OpenBLAS and Eigen's own product), plus a table
// over database sizes, each size measured in a fresh process so its peak memory is its own.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include <cblas.h>
#include <fmt/format.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "app/mgtool/bench_common.h"
#include "core/base/index.h"
#include "core/database/database.h"
#include "core/graph/distance.h"

namespace mgtool {

using mg::ix;
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The real takes, then (to reach `frames`) copies of them played at another tempo, turned about
// the vertical axis and moved on the floor, so that no copy repeats another frame for frame.
mg::Database bench_database(const std::vector<std::string>& files, double rate, int frames) {
  mg::Project p;
  p.database.rate_hz = rate;
  for (const auto& f : files) {
    mg::TakeEntry e;
    e.name = std::filesystem::path(f).stem().string();
    e.motion = f;
    p.takes.push_back(e);
  }
  const mg::Database real = mg::build_database(p);
  mg::Database db;
  db.rate_hz = rate;
  db.points = real.points;
  db.weights = real.weights;
  for (int copy = 0; db.frames < frames; ++copy)
    for (const auto& t : real.takes) {
      if (db.frames >= frames) break;
      append_variation(db, real, t, copy, frames - db.frames);
    }
  return db;
}

double sgemm_gflops(int n, int threads) {
  std::vector<float> a(static_cast<std::size_t>(n) * n, 0.5f), b(a.size(), 0.25f), c(a.size());
  openblas_set_num_threads(threads);
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.f, a.data(), n, b.data(), n, 0.f, c.data(),
              n);  // warm up
  double best = 1e30;
  for (int r = 0; r < 3; ++r) {
    const auto t = Clock::now();
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.f, a.data(), n, b.data(), n, 0.f, c.data(), n);
    best = std::min(best, since(t));
  }
  return 2.0 * n * n * static_cast<double>(n) / best / 1e9;
}

double eigen_gflops(int n) {
  Eigen::MatrixXf a = Eigen::MatrixXf::Constant(n, n, 0.5f), b = Eigen::MatrixXf::Constant(n, n, 0.25f), c(n, n);
  c.noalias() = a * b;
  double best = 1e30;
  for (int r = 0; r < 3; ++r) {
    const auto t = Clock::now();
    c.noalias() = a * b;
    best = std::min(best, since(t));
  }
  return 2.0 * n * n * static_cast<double>(n) / best / 1e9;
}

// The plain computation: for each pair, align the two windows (straight from the database's
// point clouds) in closed form and sum the residuals; rows split over the threads.
double naive_seconds_per_pair(const mg::Database& db, const mg::DistanceEngine& e, int rows, int threads) {
  const int k = e.window(), J = db.point_count();
  std::vector<float> w(static_cast<std::size_t>(k) * J);
  for (int m = 0; m < k; ++m)
    for (int p = 0; p < J; ++p) w[ix(m) * J + p] = db.weights[ix(p)];
  std::vector<int> starts;
  for (int i = 0; i < db.frames; ++i)
    if (e.valid(i)) starts.push_back(i);
  const int stride = std::max<int>(1, static_cast<int>(starts.size()) / rows);
  std::vector<int> picked;
  for (std::size_t r = 0; r < starts.size() && static_cast<int>(picked.size()) < rows;
       r += static_cast<std::size_t>(stride))
    picked.push_back(starts[r]);
  std::atomic<std::size_t> next{0};
  std::vector<double> sink(static_cast<std::size_t>(threads));
  const auto t = Clock::now();
  auto work = [&](int id) {
    for (std::size_t r; (r = next.fetch_add(1)) < picked.size();)
      for (int j : starts)
        sink[ix(id)] += mg::align_point_clouds(&db.point(picked[r], 0), &db.point(j, 0), w.data(), k * J).distance;
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work, i);
  work(0);
  for (auto& th : pool) th.join();
  const double s = since(t);
  if (sink[0] < 0) std::puts("");  // keeps the work observable
  return s / (static_cast<double>(picked.size()) * static_cast<double>(starts.size()));
}

struct Run {
  int frames = 0, valid = 0;
  double seconds = 0, pairs_per_s = 0, gflops = 0, refined = 0, peak_rss_mb = 0;
  std::size_t minima = 0;
};

Run run_fast(const mg::Database& db, int window, int threads) {
  const mg::DistanceEngine engine(db, window);
  mg::ScanParams params;
  params.threads = threads;
  params.trivial_gap = static_cast<int>(std::lround(0.5 * db.rate_hz));
  mg::scan_distances(engine, params);  // warm up (page faults, thread start)
  Run r;
  r.frames = db.frames;
  for (int i = 0; i < db.frames; ++i) r.valid += engine.valid(i);
  r.seconds = 1e30;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t = Clock::now();
    const mg::DistanceScan scan = mg::scan_distances(engine, params);
    const double s = since(t);
    if (s < r.seconds) {
      r.seconds = s;
      r.minima = scan.minima.size();
      r.refined = static_cast<double>(scan.refined) / static_cast<double>(scan.pairs);
    }
  }
  const double v = r.valid;
  r.pairs_per_s = v * v / r.seconds;
  r.gflops = engine.flops_per_pair() * v * (v + 1) / 2 / r.seconds / 1e9;
  r.peak_rss_mb = peak_rss_mb();
  return r;
}

nlohmann::json run_json(const Run& r) {
  return {{"frames", r.frames},          {"seconds", r.seconds},          {"pairs_per_s", r.pairs_per_s},
          {"gflops", r.gflops},          {"refined_fraction", r.refined}, {"minima", r.minima},
          {"peak_rss_mb", r.peak_rss_mb}};
}

// Runs this command for one size in a child process and reads its JSON.
nlohmann::json child_run(const DistanceBenchArgs& a, int frames) {
  std::string cmd = fmt::format("'{}' bench distance --single --json --frames {} --window {} --threads {} --rate {}",
                                self_executable(), frames, a.window, a.threads, a.rate);
  for (const auto& f : a.takes) cmd += fmt::format(" --takes '{}'", f);
  return child_json(cmd, "table row for " + std::to_string(frames) + " frames");
}

}  // namespace

int bench_distance(const DistanceBenchArgs& a) {
  const int threads = a.threads > 0 ? a.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const mg::Database db = bench_database(a.takes, a.rate, a.frames);
  if (a.single) {
    fmt::print("{}\n", run_json(run_fast(db, a.window, threads)).dump());
    return 0;
  }
  nlohmann::json j;
  j["machine"] = machine_json();
  j["machine"]["openblas"] = {{"core", openblas_get_corename()},
                              {"config", openblas_get_config()},
                              {"OPENBLAS_CORETYPE", env_or_unset("OPENBLAS_CORETYPE")},
                              {"OPENBLAS_L2_SIZE", env_or_unset("OPENBLAS_L2_SIZE")}};
  j["data"] = a.takes;
  j["threads"] = threads;

  const double gemm_blas = sgemm_gflops(4096, threads);
  const double gemm_eigen = eigen_gflops(2048);
  const Run fast = run_fast(db, a.window, threads);
  const mg::DistanceEngine engine(db, a.window);
  const double naive_pair = naive_seconds_per_pair(db, engine, a.naive_rows, threads);
  const double naive_total =
      naive_pair * fast.valid * (fast.valid + 1.0) / 2.0;  // the naive code would use symmetry too
  const double gemm = std::max(gemm_blas, gemm_eigen);

  j["frames"] = db.frames;
  j["joints"] = db.point_count();
  j["window"] = a.window;
  j["seconds"] = fast.seconds;
  j["pairs"] = static_cast<double>(fast.valid) * fast.valid;
  j["pairs_per_s"] = fast.pairs_per_s;
  j["gflops"] = fast.gflops;
  j["refined_fraction"] = fast.refined;
  j["minima"] = fast.minima;
  j["naive_seconds_per_pair"] = naive_pair;
  j["naive_seconds_scaled"] = naive_total;
  j["naive_speedup"] = naive_total / fast.seconds;
  j["gemm_gflops"] = gemm;
  j["gemm_gflops_by_library"] = {{"openblas_sgemm_4096", gemm_blas}, {"eigen_2048", gemm_eigen}};
  j["gemm_fraction"] = fast.gflops / gemm;
  j["peak_rss_mb"] = fast.peak_rss_mb;
  nlohmann::json table = nlohmann::json::array();
  if (!a.no_table)
    for (int n : a.table) table.push_back(child_run(a, n));
  j["table"] = table;

  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("machine: {}; {} threads; OpenBLAS core {} (OPENBLAS_CORETYPE={})\n",
             j["machine"]["cpu"].get<std::string>(), threads, openblas_get_corename(),
             env_or_unset("OPENBLAS_CORETYPE"));
  fmt::print("database: {} frames, {} points, window {}, {} valid windows\n", db.frames, db.point_count(), a.window,
             fast.valid);
  fmt::print("fast path     {:8.3f} s  {:7.1f} M pairs/s  {:6.1f} GFLOP/s  ({:.1f} % of pairs recomputed in double)\n",
             fast.seconds, fast.pairs_per_s / 1e6, fast.gflops, 100 * fast.refined);
  fmt::print("naive (scaled from {} rows) {:8.3f} s  -> fast path is {:.0f}x faster\n", a.naive_rows, naive_total,
             naive_total / fast.seconds);
  fmt::print("SGEMM         OpenBLAS {:6.1f} GFLOP/s, Eigen {:6.1f} GFLOP/s -> fast path at {:.0f} % of the better\n",
             gemm_blas, gemm_eigen, 100 * fast.gflops / gemm);
  fmt::print("peak memory   {:.0f} MB\n", fast.peak_rss_mb);
  if (!table.empty()) {
    fmt::print("\n{:>8} {:>9} {:>12} {:>9} {:>9} {:>10}\n", "frames", "seconds", "M pairs/s", "GFLOP/s", "refined",
               "peak MB");
    for (const auto& r : table)
      fmt::print("{:>8} {:>9.3f} {:>12.1f} {:>9.1f} {:>8.1f}% {:>10.0f}\n", r["frames"].get<int>(),
                 r["seconds"].get<double>(), r["pairs_per_s"].get<double>() / 1e6, r["gflops"].get<double>(),
                 100 * r["refined_fraction"].get<double>(), r["peak_rss_mb"].get<double>());
  }
  return 0;
}

}  // namespace mgtool
