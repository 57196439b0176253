#pragma once
// A session folder made of real recordings, for the import tests of core and editor: two
// UTD-MHAD Nexus exports with their accelerometer CSVs, a CMU BVH with a CSV named after it (in
// a subfolder), HDM05's AMC with its ASF and the same take's C3D, a sensor that fits no motion
// file, a C3D cut short, a note, a hidden file and a link planted to a file outside.
#include <filesystem>
#include <fstream>
#include <string>

#include "tests/unit/support.h"

namespace mg::test {

struct Session {
  std::filesystem::path dir;
};

inline Session make_session(const std::string& name) {
  namespace fs = std::filesystem;
  Session s{scratch_dir(name) / "session"};
  fs::create_directories(s.dir / "day2");
  const auto utd = data_file("utd-mhad");
  for (const char* take : {"a01_s1_t1", "a01_s1_t2"}) {
    fs::copy_file(utd / (std::string(take) + ".trajectories.csv"), s.dir / (std::string(take) + ".trajectories.csv"));
    fs::copy_file(utd / (std::string(take) + ".accel.csv"), s.dir / (std::string(take) + ".accel.csv"));
  }
  fs::copy_file(data_file("cmu-bvh/131_01.bvh"), s.dir / "day2" / "131_01.bvh");
  fs::copy_file(utd / "a02_s1_t1.accel.csv", s.dir / "day2" / "131_01_wrist.csv");
  fs::copy_file(utd / "a03_s1_t1.accel.csv", s.dir / "a99_s9_t9.accel.csv");  // no motion of that name
  const auto hdm = data_file("hdm05");
  fs::copy_file(hdm / "HDM_dg.asf", s.dir / "day2" / "HDM_dg.asf");
  fs::copy_file(hdm / "HDM_dg_06-03_03_120.amc", s.dir / "day2" / "HDM_dg_06-03_03_120.amc");
  fs::copy_file(hdm / "HDM_dg_06-03_03_120.c3d", s.dir / "day2" / "HDM_dg_06-03_03_120.c3d");
  {  // the golf C3D cut short: it sniffs as a C3D, and fails when read
    std::ifstream in(data_file("gears-golf-c3d/C3D_TA_Iron.c3d"), std::ios::binary);
    std::string bytes(4096, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::ofstream(s.dir / "iron_cut.c3d", std::ios::binary) << bytes;
  }
  std::ofstream(s.dir / "notes.txt") << "performer: S1, 2026-12-18\n";
  std::ofstream(s.dir / ".DS_Store") << "x";
  fs::create_symlink("/etc/passwd", s.dir / "planted.bvh");
  return s;
}

}  // namespace mg::test
