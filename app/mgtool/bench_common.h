#pragma once
// What every benchmark command prints about the machine it ran on, and the benchmarks' options.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/database/database.h"

namespace mgtool {

std::string cpu_model();
/// {"cpu", "hardware_threads", "memory_gb"}
nlohmann::json machine_json();
/// Peak resident memory of this process so far (VmHWM), MB.
double peak_rss_mb();
/// The running executable (for benchmarks that measure in child processes).
std::string self_executable();
std::string env_or_unset(const char* name);
/// The demo performer's database (mg::demo::generate, its sensors at their known offsets): the
/// benchmarks' skeletal database, with two forearm sensor sites.
mg::Database demo_database();
/// The takes of a manifest with a right-wrist sensor (UTD-MHAD's), in order, until the database
/// reaches `frames`; past the manifest's end, copies of them at other tempi, turned and moved on
/// the floor (so that no copy repeats another frame for frame), with their sensors and labels.
mg::Database utd_database(const std::string& manifest, int frames);
/// Copy `copy` of take t of `real`, appended to `db`, at most `room` frames: copy 0 at its own
/// tempo, the others at another tempo (0.85-1.15); each copy's point clouds turned about the
/// vertical axis and moved on the floor (the sensors, in their own frames, only re-timed), its
/// labels re-timed with it.
void append_variation(mg::Database& db, const mg::Database& real, const mg::DatabaseTake& t, int copy, int room);
/// Runs `command` (a shell command line) and parses what it prints as JSON; throws naming
/// `what` when it fails.
nlohmann::json child_json(const std::string& command, const std::string& what);
/// The q-quantile of v by nearest rank (0 for none).
double quantile(std::vector<double> v, double q);

struct DistanceBenchArgs {
  std::vector<std::string> takes{"../shared/data/cmu-bvh/131_01.bvh", "../shared/data/cmu-bvh/131_02.bvh",
                                 "../shared/data/cmu-bvh/131_03.bvh"};
  int frames = 3343;
  int window = 10;
  int threads = 0;
  double rate = 120;
  int naive_rows = 40;
  std::vector<int> table{2000, 5000, 10000, 20000, 40000};
  bool no_table = false;
  bool single = false;  ///< one size only, as JSON (used for the table rows)
  bool json = false;
};

int bench_distance(const DistanceBenchArgs& a);

struct SearchBenchArgs {
  std::string manifest = "../shared/data/utd-mhad/manifest.csv";
  std::vector<int> sizes{1000, 10000, 100000};
  int steps = 3000;
  bool json = false;
};

int bench_search(const SearchBenchArgs& a);

struct BuildBenchArgs {
  std::string manifest = "../shared/data/utd-mhad/manifest.csv";
  std::vector<int> sizes{10000, 50000, 200000};
  double quantile = 0.05;    ///< the threshold, as the fraction of pairs below it (the build's default)
  bool approximate = false;  ///< the approximate candidate search instead of the exact scan
  int neighbours = 64;       ///< ... with at most this many neighbours per window
  bool single = false;       ///< one size only, as one JSON line (each table row runs in its own process)
  bool json = false;
};

int bench_build(const BuildBenchArgs& a);

struct CandidatesBenchArgs {
  std::string manifest = "../shared/data/utd-mhad/manifest.csv";
  std::vector<int> sizes{20000};
  std::vector<int> neighbours{4, 8, 16, 32};
  std::vector<double> quantiles{0.001, 0.005, 0.05};  ///< thresholds, as fractions of the pairs
  bool json = false;
};

int bench_candidates(const CandidatesBenchArgs& a);

struct LiveBenchArgs {
  int devices = 4;
  double seconds = 5;
  bool json = false;
};

int bench_live(const LiveBenchArgs& a);

}  // namespace mgtool
