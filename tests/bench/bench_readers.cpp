// Reader throughput on the shared recordings: MB/s and frames/s per format and file. Each
// file also gets a "floor" entry, a plain pass over the same bytes in memory (counting line
// ends), measured in the same run, so the readers' cost shows against what reading the bytes
// costs on this machine. Files are read once from disk; the timed loop parses from memory.
//   ./build.sh bench                 (or build/dev/tests/bench/bench_readers)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "core/base/file.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/c3d.h"
#include "core/mocap/nexus_csv.h"
#include "core/sensors/accel_csv.h"
#include "tests/unit/support.h"

namespace {

using Parse = std::function<int(const std::string&)>;  // returns frames (or samples) read

void register_file(const std::string& format, const std::string& rel, const Parse& parse) {
  const auto path = mg::test::data_file(rel);
  if (!std::filesystem::exists(path)) return;
  auto bytes = std::make_shared<std::string>(mg::read_file(path));
  const std::string tag = format + "/" + std::filesystem::path(rel).stem().string();
  benchmark::RegisterBenchmark(("read/" + tag).c_str(), [bytes, parse](benchmark::State& st) {
    int frames = 0;
    for (auto _ : st) {
      frames = parse(*bytes);
      benchmark::DoNotOptimize(frames);
    }
    st.SetBytesProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(bytes->size()));
    st.counters["frames/s"] = benchmark::Counter(static_cast<double>(frames) * static_cast<double>(st.iterations()),
                                                 benchmark::Counter::kIsRate);
    st.counters["frames"] = frames;
  })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("floor/" + tag).c_str(), [bytes](benchmark::State& st) {
    for (auto _ : st) {
      auto n = std::count(bytes->begin(), bytes->end(), '\n');
      benchmark::DoNotOptimize(n);
    }
    st.SetBytesProcessed(static_cast<int64_t>(st.iterations()) * static_cast<int64_t>(bytes->size()));
  })->Unit(benchmark::kMillisecond);
}

void register_all() {
  for (const char* f : {"cmu-bvh/131_01.bvh", "cmu-bvh/131_02.bvh"})
    register_file("bvh", f, [](const std::string& b) { return mg::parse_bvh(b, "bench.bvh").motion.frames; });
  struct Amc {
    const char* asf;
    const char* amc;
  };
  for (const Amc a : {Amc{"hdm05/HDM_dg.asf", "hdm05/HDM_dg_06-03_03_120.amc"},
                      Amc{"cmu-asf-amc/135-martialArts.asf", "cmu-asf-amc/135_06-martialArts.amc"}}) {
    const auto asf_path = mg::test::data_file(a.asf);
    if (!std::filesystem::exists(asf_path)) continue;
    auto asf = std::make_shared<mg::AsfData>(mg::read_asf(asf_path));
    register_file("amc", a.amc,
                  [asf](const std::string& b) { return mg::parse_amc(b, "bench.amc", *asf).motion.frames; });
  }
  for (const char* f : {"hdm05/HDM_dg_06-03_03_120.c3d", "gears-golf-c3d/C3D_TA_Driver.c3d"})
    register_file("c3d", f, [](const std::string& b) { return mg::parse_c3d(b, "bench.c3d").markers.frames; });
  register_file("nexus_csv", "utd-mhad/a27_s6_t4.trajectories.csv",
                [](const std::string& b) { return mg::parse_nexus_csv(b, "bench.csv").markers.frames; });
  register_file("accel_csv", "utd-mhad/a27_s6_t4.accel.csv",
                [](const std::string& b) { return mg::parse_accel_csv(b, "bench.csv")[0].samples(); });
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  register_all();
  benchmark::AddCustomContext("data", mg::test::shared_data().string());
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (ran == 0) {  // a filter that matches nothing, or no recordings: nothing was measured
    std::fprintf(stderr, "bench_readers: no benchmark ran (filter, or recordings missing at %s)\n",
                 mg::test::shared_data().c_str());
    return 1;
  }
  return 0;
}
