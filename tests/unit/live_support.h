#pragma once
// Subject 1 of UTD-MHAD as a live session: its graph (trials 1-2 of eight actions, built with
// mgtool) and its trial-3 tennis swing as a Wii Remote capture, the wrist accelerometer's
// samples turned into 10-bit counts through the inverse of a real calibration (WiiBrew's
// EEPROM block). `mgtool live` tests and the editor's Live dock tests replay it.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "tests/unit/mgtool_support.h"
#include "tests/unit/support.h"

namespace mg::test {

inline const char* kActions[] = {"arm_curl",       "tennis_swing", "tennis_serve", "basketball_shoot",
                                 "baseball_swing", "bowling",      "boxing",       "throw"};

inline std::vector<std::vector<std::string>> csv_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    out.push_back(cells);
  }
  return out;
}

/// One accelerometer sample: time (s) and specific force (g) in the sensor's frame.
struct WiiSample {
  double t, x, y, z;
};

/// A Wii Remote capture of `samples` (device frame = the sensor's frame): a status report, the
/// reply to the calibration read (WiiBrew's EEPROM block), then one 0x31 report per sample at
/// its time plus 10 ms, its counts zero + g x (one - zero) on the remote's axes (x, -z, y).
inline std::string wii_capture(const std::vector<WiiSample>& samples) {
  const int zero[3] = {521, 521, 521}, one[3] = {627, 626, 632};
  std::string cap = "# hid: 057e 0306 bluetooth\n# section: stream\n0.000000 20000000000078\n";
  cap +=
      "0.004000 21000090001682828215"
      "9c9c9e38403e"
      "000000000000\n";
  for (const WiiSample& smp : samples) {
    const double g[3] = {smp.x, -smp.z, smp.y};
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::lround(zero[a] + g[a] * (one[a] - zero[a]))), 0, 1023);
    const int bytes[6] = {0x31,      (c[0] & 3) << 5, ((c[1] & 2) << 4) | ((c[2] & 2) << 5),
                          c[0] >> 2, c[1] >> 2,       c[2] >> 2};
    cap += fmt::format("{:.6f} ", smp.t + 0.01);
    for (int b : bytes) cap += fmt::format("{:02x}", b);
    cap += "\n";
  }
  return cap;
}

struct Subject1 {
  std::filesystem::path dir, graph, capture, original_csv, decoded_csv;
};

// Subject 1's graph (trials 1-2 of the eight actions) and its trial-3 tennis swing as a Wii Remote
// capture: status, the calibration read, then one 0x31 report per sample at the sample's time.
inline Subject1 make_subject1(const std::string& name) {
  Subject1 s;
  s.dir = scratch_dir(name);
  const auto data = data_file("utd-mhad");
  const auto rows = csv_rows(data / "manifest.csv");
  std::string manifest;
  for (const auto& c : rows[0]) manifest += (manifest.empty() ? "" : ",") + c;
  manifest += "\n";
  for (std::size_t i = 1; i < rows.size(); ++i) {
    auto c = rows[i];  // take,action,motion,sensor,sensor_site,subject,trial,...
    if (c[5] != "1" || (c[6] != "1" && c[6] != "2") ||
        std::find(std::begin(kActions), std::end(kActions), c[1]) == std::end(kActions))
      continue;
    c[2] = (data / c[2]).string();
    c[3] = (data / c[3]).string();
    for (std::size_t k = 0; k < c.size(); ++k) manifest += (k ? "," : "") + c[k];
    manifest += "\n";
  }
  std::ofstream(s.dir / "manifest.csv") << manifest;
  const std::string proj = (s.dir / "s1.mgproj").string();
  s.graph = s.dir / "s1.mggraph";
  EXPECT_EQ(run("project create " + proj + " --manifest " + (s.dir / "manifest.csv").string()).status, 0);
  EXPECT_EQ(run("build " + proj + " -o " + s.graph.string()).status, 0);

  const auto take = csv_rows(data / "a15_s1_t3.accel.csv");
  std::vector<WiiSample> samples;
  std::string original = "time_s,acc_x_g,acc_y_g,acc_z_g\n";
  for (std::size_t i = 1; i < take.size(); ++i) {
    samples.push_back({std::stod(take[i][0]), std::stod(take[i][1]), std::stod(take[i][2]), std::stod(take[i][3])});
    original += fmt::format("{},{},{},{}\n", take[i][0], take[i][1], take[i][2], take[i][3]);
  }
  const std::string cap = wii_capture(samples);
  s.capture = s.dir / "wii.txt";
  s.original_csv = s.dir / "original.csv";
  std::ofstream(s.capture) << cap;
  std::ofstream(s.original_csv) << original;
  // What the remote's counts decode to, through the same driver's decoder.
  const auto decoded = nlohmann::json::parse(run("hid decode --json " + s.capture.string()).out);
  std::string csv = "time_s,acc_x_g,acc_y_g,acc_z_g\n";
  for (const auto& r : decoded["reports"])
    for (const auto& smp : r["samples"])
      csv += fmt::format("{:.6f},{:.17g},{:.17g},{:.17g}\n", r["time_s"].get<double>(), smp["acc_g"][0].get<double>(),
                         smp["acc_g"][1].get<double>(), smp["acc_g"][2].get<double>());
  s.decoded_csv = s.dir / "decoded.csv";
  std::ofstream(s.decoded_csv) << csv;
  return s;
}

}  // namespace mg::test
