// mgtool as users run it: real files in, JSON or a one-line error out.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <set>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "tests/unit/support.h"

namespace {

struct ToolRun {
  int status = -1;
  std::string out;
};

ToolRun run(const std::string& args) {
  const std::string cmd = std::string(MGTOOL_PATH) + " " + args + " 2>&1";
  ToolRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

nlohmann::json info(const std::string& rel, const std::string& extra = "") {
  const ToolRun r = run("info --json " + mg::test::data_file(rel).string() + extra);
  EXPECT_EQ(r.status, 0) << r.out;
  return nlohmann::json::parse(r.out);
}

TEST(Mgtool, InfoOnEveryStudioFormat) {
  MG_REQUIRE_SHARED_DATA();
  auto j = info("cmu-bvh/131_02.bvh");
  EXPECT_EQ(j["format"], "bvh");
  EXPECT_EQ(j["frames"], 1247);
  EXPECT_EQ(j["joints"], 31);
  EXPECT_NEAR(j["rate_hz"].get<double>(), 120.0, 0.01);
  EXPECT_FALSE(j.contains("first_frame"));

  j = info("cmu-asf-amc/135_06-martialArts.amc");
  EXPECT_EQ(j["format"], "asf_amc");
  EXPECT_EQ(j["frames"], 3261);
  EXPECT_EQ(j["joints"], 31);

  j = info("hdm05/HDM_dg_06-03_03_120.amc", " --rate 60 --skeleton " + mg::test::data_file("hdm05/HDM_dg.asf").string());
  EXPECT_EQ(j["frames"], 202);
  EXPECT_DOUBLE_EQ(j["rate_hz"].get<double>(), 60.0);

  j = info("hdm05/HDM_dg_06-03_03_120.c3d");
  EXPECT_EQ(j["format"], "c3d");
  EXPECT_EQ(j["markers"], 44);
  EXPECT_EQ(j["frames"], 202);
  EXPECT_EQ(j["first_frame"], 2925);
  EXPECT_DOUBLE_EQ(j["rate_hz"].get<double>(), 120.0);

  j = info("gears-golf-c3d/C3D_TA_Driver.c3d");
  EXPECT_EQ(j["markers"], 38);
  EXPECT_EQ(j["frames"], 654);
  EXPECT_DOUBLE_EQ(j["rate_hz"].get<double>(), 360.0);

  j = info("utd-mhad/a01_s1_t1.trajectories.csv");
  EXPECT_EQ(j["format"], "nexus_csv");
  EXPECT_EQ(j["markers"], 20);

  j = info("utd-mhad/a01_s1_t1.accel.csv");
  EXPECT_EQ(j["format"], "accel_csv");
  EXPECT_EQ(j["frames"], 160);
  EXPECT_EQ(j["sensors"], 1);
  EXPECT_NEAR(j["duration_s"].get<double>(), 3.2, 1e-9);

  j = info("utd-mhad/manifest.csv");
  EXPECT_EQ(j["format"], "manifest");
  EXPECT_EQ(j["takes"], 646);
  EXPECT_EQ(j["sensors"], 646);
  EXPECT_EQ(j["markers"], 20);
  EXPECT_EQ(j["actions"].size(), 27u);
}

TEST(Mgtool, BadInputIsOneLineAndExitStatusOne) {
  const auto dir = mg::test::scratch_dir("mgtool_bad");
  {
    FILE* f = std::fopen((dir / "cut.bvh").c_str(), "w");
    std::fputs("HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 3\n"
               "Frame Time: 0.01\n1 2 3\n4 5 6\n7 8\n", f);
    std::fclose(f);
  }
  ToolRun r = run("info " + (dir / "cut.bvh").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, (dir / "cut.bvh").string() + ":line 12: the file ends in frame 3 of 3 (expected 3 values per frame)\n");
  r = run("info " + (dir / "nothing.c3d").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, (dir / "nothing.c3d").string() + ": file not found or not a regular file\n");
  {
    FILE* f = std::fopen((dir / "junk.dat").c_str(), "w");
    std::fputs("\x01\x02garbage", f);
    std::fclose(f);
  }
  r = run("info " + (dir / "junk.dat").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("junk.dat:byte 0: unknown format"), std::string::npos) << r.out;
}

TEST(Mgtool, ProjectCreateInfoAndSync) {
  MG_REQUIRE_SHARED_DATA();
  const auto dir = mg::test::scratch_dir("mgtool_project");
  const auto manifest = mg::test::small_utd_manifest(dir, 12);
  const std::string proj = (dir / "p.mgproj").string();
  ToolRun r = run("project create " + proj + " --manifest " + manifest.string() + " --rate 30");
  ASSERT_EQ(r.status, 0) << r.out;
  r = run("project info --json " + proj);
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["takes"], 12);
  EXPECT_DOUBLE_EQ(j["rate_hz"].get<double>(), 30.0);
  EXPECT_EQ(j["sensors"], 12);
  std::set<std::string> actions;  // counted from the manifest itself
  {
    std::ifstream in(manifest);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) actions.insert(line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1));
  }
  EXPECT_EQ(j["labels"], actions.size());
  EXPECT_GT(j["frames"].get<int>(), 12 * 60);  // about 3 s per trial at 30 Hz
  r = run("sync --json " + proj);
  ASSERT_EQ(r.status, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["takes"].size(), 12u);
  for (const auto& t : j["takes"]) {
    for (const char* key : {"take", "offset_s", "rate_ratio", "confidence"}) EXPECT_TRUE(t.contains(key)) << key;
    EXPECT_LT(std::abs(t["offset_s"].get<double>()), 2.01);
  }
  // The offsets are stored: info now counts every sensor as synchronised.
  r = run("project info --json " + proj);
  EXPECT_EQ(nlohmann::json::parse(r.out)["synchronised_sensors"], 12);
}

TEST(Mgtool, CorruptProjectIsOneLineAndExitStatusOne) {
  const auto dir = mg::test::scratch_dir("mgtool_corrupt");
  { std::ofstream(dir / "bad.mgproj") << "{\"format_version\": 1, \"takes\": ["; }
  const ToolRun r = run("project info " + (dir / "bad.mgproj").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("bad.mgproj:byte"), std::string::npos) << r.out;
}

}  // namespace
