// mgtool as users run it: real files in, JSON or a one-line error out.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <spawn.h>
#include <sys/wait.h>
#include <csignal>
#include <thread>
#include <tuple>

#include "tests/unit/graph_text.h"
#include "tests/unit/mgtool_support.h"
#include "tests/unit/support.h"

extern char** environ;

namespace {

using mg::test::demo_project;
using mg::test::run;
using mg::test::slurp;
using mg::test::ToolRun;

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

  j = info("hdm05/HDM_dg_06-03_03_120.amc",
           " --rate 60 --skeleton " + mg::test::data_file("hdm05/HDM_dg.asf").string());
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
    std::fputs(
        "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 3\n"
        "Frame Time: 0.01\n1 2 3\n4 5 6\n7 8\n",
        f);
    std::fclose(f);
  }
  ToolRun r = run("info " + (dir / "cut.bvh").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out,
            (dir / "cut.bvh").string() + ":line 12: the file ends in frame 3 of 3 (expected 3 values per frame)\n");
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
    while (std::getline(in, line))
      actions.insert(line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1));
  }
  EXPECT_EQ(j["labels"], actions.size());
  EXPECT_GT(j["frames"].get<int>(), 12 * 60);  // about 3 s per trial at 30 Hz
  r = run("sync --json " + proj);
  ASSERT_EQ(r.status, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["takes"].size(), 12u);
  std::map<std::string, double> offset;
  for (const auto& t : j["takes"]) {
    for (const char* key : {"take", "offset_s", "rate_ratio", "confidence"}) EXPECT_TRUE(t.contains(key)) << key;
    offset[t["take"].get<std::string>()] = t["offset_s"].get<double>();
  }
  // The offsets are stored: info now counts every sensor as synchronised.
  r = run("project info --json " + proj);
  EXPECT_EQ(nlohmann::json::parse(r.out)["synchronised_sensors"], 12);

  // The same takes with every sensor clock 0.4 s late: each offset comes back 0.4 s smaller,
  // within a frame of the database (30 Hz), wherever the shifted offset stays inside the +-2 s
  // the synchronisation searches.
  const double shift = 0.4;
  std::ifstream in(manifest);
  std::string line, shifted_manifest;
  std::getline(in, line);
  shifted_manifest = line + "\n";
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    std::ifstream sensor(c[3]);
    std::string row, text;
    std::getline(sensor, row);
    text = row + "\n";
    while (std::getline(sensor, row)) {
      const auto comma = row.find(',');
      text += std::to_string(std::stod(row.substr(0, comma)) + shift) + row.substr(comma) + "\n";
    }
    c[3] = (dir / (c[0] + ".late.csv")).string();
    std::ofstream(c[3]) << text;
    for (std::size_t k = 0; k < c.size(); ++k) shifted_manifest += (k ? "," : "") + c[k];
    shifted_manifest += "\n";
  }
  std::ofstream(dir / "late.csv") << shifted_manifest;
  const std::string late = (dir / "late.mgproj").string();
  ASSERT_EQ(run("project create " + late + " --manifest " + (dir / "late.csv").string() + " --rate 30").status, 0);
  r = run("sync --json " + late);
  ASSERT_EQ(r.status, 0) << r.out;
  int compared = 0;
  const auto shifted = nlohmann::json::parse(r.out);
  for (const auto& t : shifted["takes"]) {
    const double before = offset.at(t["take"].get<std::string>());
    if (std::abs(before - shift) > 1.9) continue;
    ++compared;
    EXPECT_NEAR(t["offset_s"].get<double>(), before - shift, 1.0 / 30) << t["take"];
  }
  EXPECT_GE(compared, 9);
}

TEST(Mgtool, CorruptProjectIsOneLineAndExitStatusOne) {
  const auto dir = mg::test::scratch_dir("mgtool_corrupt");
  { std::ofstream(dir / "bad.mgproj") << "{\"format_version\": 1, \"takes\": ["; }
  const ToolRun r = run("project info " + (dir / "bad.mgproj").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("bad.mgproj:byte"), std::string::npos) << r.out;
}

// The approximate candidate search from the command line, on the demo performer at a sparse
// graph's threshold: nearly the exact build's candidates, far fewer pairs measured, and a graph
// file that says how it was made.
TEST(Mgtool, AnApproximateBuildFindsTheExactBuildsCandidatesMeasuringFewerPairs) {
  const auto dir = mg::test::scratch_dir("mgtool_build_approximate");
  const std::string proj = demo_project(dir);
  ToolRun r =
      run("build " + proj + " -o " + (dir / "exact.mggraph").string() + " --json --keep-project --threshold 0.5%");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto exact = nlohmann::json::parse(r.out);
  EXPECT_FALSE(exact.contains("approximate"));
  const auto graph = dir / "approx.mggraph";
  r = run("build " + proj + " -o " + graph.string() + " --json --keep-project --threshold 0.5% --approximate");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto approx = nlohmann::json::parse(r.out);
  ASSERT_TRUE(approx.contains("approximate"));
  EXPECT_EQ(approx["approximate"]["neighbours"], 64);
  EXPECT_LT(approx["approximate"]["pairs_measured"].get<double>(), 0.1 * exact["pairs"].get<double>());
  // The threshold comes from a sample: near the exact one, and so are the candidates.
  EXPECT_NEAR(approx["threshold"].get<double>() / exact["threshold"].get<double>(), 1.0, 0.1);
  EXPECT_NEAR(approx["candidates"].get<double>() / exact["candidates"].get<double>(), 1.0, 0.1);
  EXPECT_EQ(mg::test::graph_file_header(graph)["params"]["candidate_search"], "approximate");
  EXPECT_FALSE(mg::test::graph_file_header(dir / "exact.mggraph")["params"].contains("candidate_search"));
}

TEST(Mgtool, BuildWritesTheGraphRecordsItInTheProjectAndReportsEveryStage) {
  const auto dir = mg::test::scratch_dir("mgtool_build");
  const std::string proj = demo_project(dir);
  const auto graph = dir / "demo.mggraph";
  ToolRun r = run("build " + proj + " -o " + graph.string() + " --json --threshold 4%");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"frames", "joints", "window", "pairs", "candidates", "transitions", "nodes", "edges",
                          "dead_ends_removed", "scc_nodes", "merged_nodes", "default_nodes", "seconds", "peak_rss_mb"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"distance", "candidates", "graph", "prune", "merge", "default", "total"})
    EXPECT_TRUE(j["seconds"].contains(key)) << key;
  EXPECT_EQ(j["joints"], 21);
  EXPECT_EQ(j["window"], 10);
  EXPECT_EQ(j["default_nodes"], 90);  // three held poses, 30-frame rings
  EXPECT_GT(j["candidates"].get<int>(), 100);
  EXPECT_EQ(j["nodes"].get<int>(),
            j["scc_nodes"].get<int>() - j["merged_nodes"].get<int>() + j["default_nodes"].get<int>());
  EXPECT_EQ(mg::test::graph_file_header(graph)["format_version"], 2);
  const auto file = mg::test::graph_file_text(graph);
  int alive = 0;
  for (const auto& n : file["nodes"]) alive += !n.contains("removed");
  EXPECT_EQ(alive, j["nodes"].get<int>());
  // The project now refers to the graph.
  EXPECT_EQ(nlohmann::json::parse(slurp(proj))["graph"], "demo.mggraph");
  // Building again gives the same file byte for byte (threads do not change the result).
  const std::string first = slurp(graph);
  r = run("build " + proj + " -o " + graph.string() + " --threshold 4%");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(slurp(graph) == first);
  // A default pose by name and time; a bad one is a one-line error.
  r = run("build " + proj + " -o " + (dir / "b.mggraph").string() +
          " --json --default-pose demo_default_arms_forward:2.5s");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["default_nodes"], 30);
  r = run("build " + proj + " -o " + (dir / "c.mggraph").string() + " --default-pose nosuchtake:3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("no take named nosuchtake"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "c.mggraph"));
}

TEST(Mgtool, DistancePrintsEverythingNeededToCheckIt) {
  const auto dir = mg::test::scratch_dir("mgtool_distance");
  const std::string proj = demo_project(dir);
  const ToolRun r = run("distance " + proj + " 100 2500 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["k"], 10);
  const auto& a = j["points_i"];
  const auto& b = j["points_j"];
  const auto& w = j["weights"];
  ASSERT_EQ(a.size(), 210u);
  ASSERT_EQ(w.size(), 210u);
  // Our own evaluation: move window j by the printed alignment and sum the weighted squares.
  const double th = j["theta"], dx = j["dx"], dz = j["dz"], c = std::cos(th), s = std::sin(th);
  double d = 0;
  for (std::size_t p = 0; p < a.size(); ++p) {
    const double x = c * b[p][0].get<double>() + s * b[p][2].get<double>() + dx;
    const double z = -s * b[p][0].get<double>() + c * b[p][2].get<double>() + dz;
    const double ex = a[p][0].get<double>() - x, ey = a[p][1].get<double>() - b[p][1].get<double>(),
                 ez = a[p][2].get<double>() - z;
    d += w[p].get<double>() * (ex * ex + ey * ey + ez * ez);
  }
  EXPECT_NEAR(d, j["distance"].get<double>(), 1e-6 * d);
  // ... and no other turn does better (the printed one is the optimum).
  for (double dt : {-0.01, 0.01}) {
    const double c2 = std::cos(th + dt), s2 = std::sin(th + dt);
    double mx = 0, mz = 0, bx = 0, bz = 0, ws = 0;
    for (std::size_t p = 0; p < a.size(); ++p) {
      const double x = c2 * b[p][0].get<double>() + s2 * b[p][2].get<double>(),
                   z = -s2 * b[p][0].get<double>() + c2 * b[p][2].get<double>();
      mx += w[p].get<double>() * a[p][0].get<double>(), mz += w[p].get<double>() * a[p][2].get<double>();
      bx += w[p].get<double>() * x, bz += w[p].get<double>() * z, ws += w[p].get<double>();
    }
    double d2 = 0;
    for (std::size_t p = 0; p < a.size(); ++p) {
      const double x = c2 * b[p][0].get<double>() + s2 * b[p][2].get<double>() + (mx - bx) / ws;
      const double z = -s2 * b[p][0].get<double>() + c2 * b[p][2].get<double>() + (mz - bz) / ws;
      const double ex = a[p][0].get<double>() - x, ey = a[p][1].get<double>() - b[p][1].get<double>(),
                   ez = a[p][2].get<double>() - z;
      d2 += w[p].get<double>() * (ex * ex + ey * ey + ez * ez);
    }
    EXPECT_GT(d2, d);
  }
  const ToolRun bad = run("distance " + proj + " 100 99999999");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("does not start a window"), std::string::npos) << bad.out;
}

TEST(Mgtool, CtrlCStopsABuildWithoutTouchingTheOutput) {
  MG_REQUIRE_SHARED_DATA();
  const auto dir = mg::test::scratch_dir("mgtool_sigint");
  // Every UTD-MHAD trial: long enough a build to interrupt.
  const std::string proj = (dir / "utd.mgproj").string();
  ASSERT_EQ(
      run("project create " + proj + " --manifest " + mg::test::data_file("utd-mhad/manifest.csv").string()).status, 0);
  const auto graph = dir / "utd.mggraph";
  // Something a build may replace: a file that says it is a graph.
  const std::string previous = R"({"format": "motion-graph-studio.graph", "note": "the previous graph"})";
  { std::ofstream(graph) << previous; }
  const std::string tool = MGTOOL_PATH, out = graph.string();
  std::vector<std::string> args{tool, "build", proj, "-o", out, "--progress"};
  std::vector<char*> argv;
  for (auto& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  // Its progress lines come through a pipe: interrupt once the distance stage is under way.
  int pipe_fd[2];
  ASSERT_EQ(pipe(pipe_fd), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, tool.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fd[1]);
  FILE* progress = fdopen(pipe_fd[0], "r");
  ASSERT_NE(progress, nullptr);
  std::string seen;
  char line[256];
  while (seen.find("distance") == std::string::npos && std::fgets(line, sizeof line, progress)) seen += line;
  ASSERT_NE(seen.find("distance"), std::string::npos) << "no distance progress before the end: " << seen;
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, WNOHANG), 0) << "the build ended before it could be interrupted";
  kill(pid, SIGINT);
  while (std::fgets(line, sizeof line, progress)) seen += line;  // drain, so it never blocks on the pipe
  std::fclose(progress);
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130) << seen;
  EXPECT_EQ(slurp(graph), previous);
  EXPECT_EQ(nlohmann::json::parse(slurp(proj)).value("graph", std::string()), "");
  for (const auto& e : std::filesystem::directory_iterator(dir))  // no temporary left behind
    EXPECT_TRUE(e.path().extension() == ".mgproj" || e.path().extension() == ".mggraph") << e.path();
}

}  // namespace

namespace {

// --preset names a point of the match mode (quick, balanced, sure); --set keys apply over it, and
// it is refused for the paper mode and for names it does not know, on eval, play and live.
TEST(Mgtool, PresetsAreTheMatchModesPointsAndSetKeysApplyOverThem) {
  MG_REQUIRE_SHARED_DATA();
  const std::string m = mg::test::data_file("utd-mhad/manifest.csv").string();
  const std::string base = "eval --manifest " + m +
                           " --actions boxing,bowling --train 'subject=2;trial=1' --test 'subject=2;trial=2' --json";
  const auto settings_of = [&](const std::string& args) {
    const ToolRun r = run(base + " " + args);
    EXPECT_EQ(r.status, 0) << args << ": " << r.out;
    return r.status == 0 ? nlohmann::json::parse(r.out)["settings"] : nlohmann::json();
  };
  EXPECT_EQ(settings_of("--preset sure")["start_after_s"], "0.6");
  EXPECT_EQ(settings_of("--preset quick")["evidence"], "3");
  EXPECT_EQ(settings_of("--preset balanced"), settings_of(""));
  EXPECT_EQ(settings_of("--preset sure --set start_after_s=0.3")["start_after_s"], "0.3");
  EXPECT_EQ(settings_of("--preset sure")["verify"], "1");
  const nlohmann::json unverified = settings_of("--preset sure --set verify=0");
  EXPECT_FALSE(unverified.contains("verify")) << unverified.dump();  // back at its default, not printed
  EXPECT_EQ(unverified["start_after_s"], "0.6");
  ToolRun r = run(base + " --preset sure --mode paper");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--preset applies to the match mode only"), std::string::npos) << r.out;
  for (const char* command : {"eval", "play", "live"}) {
    r = run(std::string(command) + " --preset toaster");
    EXPECT_NE(r.status, 0) << command;
    EXPECT_NE(r.out.find("--preset"), std::string::npos) << command << ": " << r.out;
  }
}

TEST(Mgtool, EvalPrintsTheProtocolsKeysAndRejectsBadFilters) {
  MG_REQUIRE_SHARED_DATA();
  const std::string m = mg::test::data_file("utd-mhad/manifest.csv").string();
  const std::string base = "eval --manifest " + m + " --actions boxing,bowling,throw --unknown jog";
  ToolRun r = run(base + " --train 'subject=2;trial=1,2' --test 'subject=2;trial=3,4' --mode match --seed 3 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"actions", "accuracy", "type1_error", "type2_error", "lag_s", "search_us_per_frame", "frames", "mode"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["mode"], "match");
  EXPECT_EQ(j["actions"].size(), 3u);
  for (const auto& [name, a] : j["actions"].items()) {
    EXPECT_EQ(a["n"], 2) << name;
    EXPECT_NEAR(a["cr"].get<double>() + a["ir"].get<double>() + a["nr"].get<double>(), 1.0, 1e-12) << name;
  }
  EXPECT_TRUE(j["type2_error"].contains("jog"));
  // wrong_s: per unknown take, the seconds of action shown; median and p90 over them.
  std::vector<double> wrong;
  for (const auto& t : j["takes"])
    if (t["unknown"].get<bool>()) {
      wrong.push_back(t["wrong_s"].get<double>());
      EXPECT_EQ(t["wrong_s"].get<double>() > 0, t["outcome"] == "ir") << t.dump();
    }
  ASSERT_EQ(wrong.size(), 2u);  // jog, trials 3 and 4
  std::sort(wrong.begin(), wrong.end());
  // Quantiles interpolated between the two (as the lag's).
  EXPECT_NEAR(j["wrong_s"]["median"].get<double>(), (wrong[0] + wrong[1]) / 2, 1e-12);
  EXPECT_NEAR(j["wrong_s"]["p90"].get<double>(), wrong[0] + 0.9 * (wrong[1] - wrong[0]), 1e-12);
  EXPECT_EQ(j["test_takes"], 8);
  EXPECT_EQ(j["takes"].size(), 8u);
  EXPECT_GT(j["frames"].get<int>(), 8 * 180);
  // The same seed gives the same stream and result.
  const ToolRun again =
      run(base + " --train 'subject=2;trial=1,2' --test 'subject=2;trial=3,4' --mode match --seed 3 --json");
  auto a = nlohmann::json::parse(again.out), b = j;
  a.erase("search_us_per_frame"), b.erase("search_us_per_frame");
  EXPECT_EQ(a, b);

  const auto refused = [&](const std::string& args, const std::string& message) {
    const ToolRun bad = run(base + " " + args);
    EXPECT_EQ(bad.status, 1) << args;
    EXPECT_NE(bad.out.find(message), std::string::npos) << args << ": " << bad.out;
  };
  refused("--train 'subject' --test 'subject=2'", "subject");
  refused("--train 'subject=2' --test 'subject=2;trial=4'", "both the train and the test");
  // Fillers: their train takes join the database, the test takes stay the same; bad ones are named.
  const std::string split = " --train 'subject=2;trial=1,2' --test 'subject=2;trial=3,4'";
  r = run(base + split + " --mode match --seed 3 --filler wave,clap --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto f = nlohmann::json::parse(r.out);
  EXPECT_EQ(f["train_takes"].get<int>(), j["train_takes"].get<int>() + 4);
  EXPECT_EQ(f["test_takes"], 8);
  EXPECT_GT(f["database_frames"].get<int>(), j["database_frames"].get<int>());
  refused(split + " --mode paper --filler wave", "fillers");
  refused(split + " --mode match --filler wavve", "filler 'wavve'");
  refused(split + " --mode match --filler bowling", "filler 'bowling' is also an action");
  // ... and may come from trials of their own, which are never played.
  r = run(base + split + " --mode match --seed 3 --filler wave,clap --filler-train 'subject=2' --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto all = nlohmann::json::parse(r.out);
  EXPECT_EQ(all["train_takes"].get<int>(), f["train_takes"].get<int>() + 4);
  EXPECT_EQ(all["test_takes"], 8);
  refused(split + " --mode match --filler-train 'subject=2'", "no filler");
  refused(split + " --mode match --filler wave --filler-train 'trial'", "filler train filter");
}

}  // namespace

namespace {

// The search trace of a playback, in both modes: one record per input frame, in order, whose
// clip and frame are the walk's; candidates best first, at most five; and where the search
// started a motion, the top candidate is what it went on to play.
TEST(Mgtool, PlayTraceHasARecordPerFrameAndTheTopCandidateIsTheClipPlayed) {
  const auto dir = mg::test::scratch_dir("mgtool_trace");
  const std::string proj = demo_project(dir);
  const auto graph = mg::test::demo_graph(dir, proj);
  const auto sensor = dir / "demo" / "demo_curl_right.accel.csv";
  for (const std::string mode : {"match", "paper"}) {
    SCOPED_TRACE(mode);
    const auto trace = dir / (mode + ".trace.json"), walk = dir / (mode + ".walk.json");
    const ToolRun r = run("play " + graph.string() + " --sensor " + sensor.string() + " --mode " + mode + " --trace " +
                          trace.string() + " --walk " + walk.string() + " --json");
    ASSERT_EQ(r.status, 0) << r.out;
    const auto summary = nlohmann::json::parse(r.out);
    EXPECT_EQ(summary["trace"], trace.string());
    const auto t = nlohmann::json::parse(slurp(trace));
    EXPECT_EQ(t["format"], "motion-graph-studio.search-trace");
    EXPECT_EQ(t["mode"], mode);
    const auto& records = t["records"];
    ASSERT_EQ(records.size(), summary["frames"].get<std::size_t>());
    EXPECT_EQ(t["frames"], summary["frames"]);
    // The walk's clips, each where the records enter it.
    const auto w = nlohmann::json::parse(slurp(walk));
    const double rate = t["rate_hz"].get<double>();
    for (const auto& step : w["walk"]) {
      const auto at = static_cast<std::size_t>(std::lround(step["time_s"].get<double>() * rate));
      ASSERT_LT(at, records.size());
      EXPECT_EQ(records[at]["clip"], step["clip"]);
      EXPECT_EQ(records[at]["frame"], step["frame"]);
    }
    int started = 0;
    nlohmann::json chosen;  // paper: the candidate the middle of the clip chose
    for (std::size_t i = 0; i < records.size(); ++i) {
      const auto& rec = records[i];
      EXPECT_EQ(rec["t"].get<std::size_t>(), i);
      const auto& cands = rec["candidates"];
      EXPECT_LE(cands.size(), 5u);
      for (std::size_t k = 1; k < cands.size(); ++k)
        EXPECT_LE(cands[k - 1]["d"].get<double>(), cands[k]["d"].get<double>());
      const std::string rule = rec["rule"];
      // (A clip short enough has its middle at its last frame: decided and taken in one record.)
      if (rule == "chose" || (mode == "paper" && rule == "started" && !cands.empty())) chosen = cands.at(0);
      if (rule != "started" || i + 1 == records.size()) continue;
      ++started;
      const auto& next = records[i + 1];
      if (mode == "match") {
        // Started at the matched frame: the next frame shown is the candidate's (or the one after).
        ASSERT_FALSE(cands.empty());
        EXPECT_EQ(rec["left_by"], cands[0]["way"]);
        const int f = next["frame"].get<int>(), matched = cands[0]["frame"].get<int>();
        EXPECT_TRUE(f == matched || f == matched + 1) << f << " vs " << matched;
        EXPECT_EQ(next["take"], cands[0]["take"]);
      } else {
        // Decided at the middle, taken at the clip's end: into the chosen candidate's clip.
        ASSERT_FALSE(chosen.is_null());
        EXPECT_EQ(rec["left_by"], chosen["way"]);
        EXPECT_EQ(next["clip"], chosen["clip"]);
        EXPECT_EQ(next["frame"], chosen["frame"]);
      }
    }
    EXPECT_GT(started, 0) << "the performer's curls start something";
  }
}

TEST(Mgtool, PlayWritesTheSynthesizedMotionAndTheWalk) {
  const auto dir = mg::test::scratch_dir("mgtool_play");
  const std::string proj = demo_project(dir);
  const auto graph = dir / "demo.mggraph";
  ASSERT_EQ(run("build " + proj + " -o " + graph.string()).status, 0);
  const auto sensor = dir / "demo" / "demo_curl_right.accel.csv";
  const auto bvh = dir / "out.bvh", walk = dir / "walk.json";
  ToolRun r = run("play " + graph.string() + " --sensor " + sensor.string() + " -o " + bvh.string() + " --walk " +
                  walk.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto summary = nlohmann::json::parse(r.out);
  // One output frame per input frame at the database rate.
  const auto out = nlohmann::json::parse(run("info --json " + bvh.string()).out);
  EXPECT_EQ(out["format"], "bvh");
  EXPECT_EQ(out["frames"], summary["frames"]);
  EXPECT_EQ(out["joints"], 21);
  EXPECT_NEAR(out["rate_hz"].get<double>(), 60.0, 1e-6);
  const auto w = nlohmann::json::parse(slurp(walk));
  ASSERT_GT(w["walk"].size(), 3u);
  double last = -1;
  bool curl = false;
  for (const auto& step : w["walk"]) {
    for (const char* k : {"time_s", "clip", "from_node", "to_node", "frame", "take", "d_min", "threshold", "labels"})
      EXPECT_TRUE(step.contains(k)) << k;
    EXPECT_GT(step["time_s"].get<double>(), last);
    last = step["time_s"].get<double>();
    for (const auto& l : step["labels"]) curl = curl || l.get<std::string>().find("curl_right") != std::string::npos;
  }
  EXPECT_TRUE(curl) << "the performer's own right curls never played";
  EXPECT_EQ(w["walk"].size(), summary["clips_entered"]);
  // Found without --project (the project beside the graph records it); the paper mode too.
  r = run("play " + graph.string() + " --sensor " + sensor.string() + " -o " + (dir / "p.bvh").string() +
          " --mode paper");
  EXPECT_EQ(r.status, 0) << r.out;
  // Errors are one line and write nothing.
  r = run("play " + graph.string() + " --sensor " + sensor.string() + " -o " + (dir / "x.bvh").string() +
          " --set hold=x");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("hold"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.bvh"));
  std::filesystem::copy_file(graph, dir / "alone.mggraph");
  std::filesystem::create_directories(dir / "elsewhere");
  std::filesystem::rename(dir / "alone.mggraph", dir / "elsewhere" / "alone.mggraph");
  r = run("play " + (dir / "elsewhere" / "alone.mggraph").string() + " --sensor " + sensor.string() + " -o " +
          (dir / "y.bvh").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--project"), std::string::npos) << r.out;
}

// mgtool review plays and measures every kept transition of the demo graph: one JSON entry per
// transition the graph file keeps, the summary's counts those of the file, the worst lists in
// order; bad graphs are one line and exit 1.
TEST(Mgtool, ReviewMeasuresEveryKeptTransitionAndSummarises) {
  const auto dir = mg::test::scratch_dir("mgtool_review");
  const std::string proj = demo_project(dir);
  const auto graph = mg::test::demo_graph(dir, proj);
  // The graph file, read on its own: its kept transitions and removal reasons.
  const auto file = mg::test::graph_file_text(graph);
  std::set<int> kept;
  std::map<std::string, int> transition_reasons;
  for (const auto& e : file["edges"]) {
    if (e["kind"] != "transition") continue;
    const std::string reason = e.contains("removed") ? e["removed"].get<std::string>() : "kept";
    ++transition_reasons[reason];
    if (reason == "kept") kept.insert(e["id"].get<int>());
  }
  ASSERT_GT(kept.size(), 50u);
  ToolRun r = run("review " + graph.string() + " --json --worst 4");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["transitions"].size(), kept.size());
  std::set<int> seen;
  for (const auto& t : j["transitions"]) {
    seen.insert(t["edge"].get<int>());
    for (const char* k : {"from_node", "to_node", "source_take", "source_frame", "destination_take",
                          "destination_frame", "labels", "distance", "turn_deg", "review"})
      EXPECT_TRUE(t.contains(k)) << k;
    EXPECT_GE(t["foot_skate_cm"].get<double>(), 0);
    EXPECT_GE(t["max_angular_velocity_jump_dps"].get<double>(), 0);
    EXPECT_GE(t["root_speed_change_mps"].get<double>(), 0);
    EXPECT_EQ(t["review"], "unreviewed");
  }
  EXPECT_EQ(seen, kept) << "the kept transitions of the file, each once";
  const auto& summary = j["summary"];
  EXPECT_EQ(summary["transitions"].get<std::size_t>(), kept.size());
  for (const auto& [reason, n] : transition_reasons)
    EXPECT_EQ(summary["edges"]["transition"][reason].get<int>(), n) << reason;
  EXPECT_EQ(summary["feet"], nlohmann::json::array({"left_foot", "right_foot"}));
  // The labels that lost clips, counted from the file's clips (those folded by a merge lost no
  // frames).
  std::map<std::string, std::pair<int, int>> label_clips;  // label: {clips, removed}
  for (const auto& e : file["edges"])
    if (e["kind"] == "clip" && e.contains("labels") && e.value("removed", "") != "merged" &&
        e.value("removed", "") != "replaced")
      for (const auto& l : e["labels"]) {
        auto& [clips, removed] = label_clips[l.get<std::string>()];
        ++clips;
        removed += e.contains("removed");
      }
  std::map<std::string, std::pair<int, int>> reported;
  for (const auto& l : summary["labels_that_lost_clips"])
    reported[l["label"].get<std::string>()] = {l["clips"].get<int>(), l["removed_clips"].get<int>()};
  for (const auto& [label, counts] : label_clips)
    if (counts.second > 0) {
      EXPECT_EQ(reported[label], counts) << label;
    } else {
      EXPECT_EQ(reported.count(label), 0u) << label << " lost nothing";
    }
  EXPECT_EQ(summary["marks"]["unreviewed"].get<std::size_t>(), kept.size());
  for (const char* key : {"foot_skate_cm", "max_angular_velocity_jump_dps", "root_speed_change_mps"}) {
    const auto& worst = summary["worst"][key];
    ASSERT_EQ(worst.size(), 4u) << key;
    double top = 0;
    for (const auto& t : j["transitions"]) top = std::max(top, t[key].get<double>());
    EXPECT_DOUBLE_EQ(worst[0][key].get<double>(), top) << key;
    for (std::size_t i = 1; i < worst.size(); ++i)
      EXPECT_LE(worst[i][key].get<double>(), worst[i - 1][key].get<double>());
  }
  // The text form: the table, then the summary.
  r = run("review " + graph.string() + " --worst 2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("skate cm"), std::string::npos);
  EXPECT_NE(r.out.find(fmt::format("{} transitions kept", kept.size())), std::string::npos) << r.out.substr(0, 400);
  EXPECT_NE(r.out.find("worst by foot_skate_cm"), std::string::npos);

  // Bad graphs: one line naming the file, exit 1; a graph with no project beside it asks for one.
  const auto cut = dir / "cut.mggraph";
  std::ofstream(cut) << slurp(graph).substr(0, 300);
  r = run("review " + cut.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("cut.mggraph"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  std::filesystem::create_directories(dir / "elsewhere");
  std::filesystem::copy_file(graph, dir / "elsewhere" / "alone.mggraph");
  r = run("review " + (dir / "elsewhere" / "alone.mggraph").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--project"), std::string::npos) << r.out;
  r = run("review " + graph.string() + " --worst -3");
  EXPECT_NE(r.status, 0);
  r = run("review " + (dir / "missing.mggraph").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("missing.mggraph"), std::string::npos) << r.out;
}

// No controller is attached on the test machines: the command says so and succeeds.
TEST(Mgtool, DevicesListsTheAttachedControllersOrSaysThereAreNone) {
  ToolRun r = run("devices --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["controllers"].is_array());
  r = run("devices");
  EXPECT_EQ(r.status, 0) << r.out;
  if (j["controllers"].empty()) {
    EXPECT_NE(r.out.find("no controllers attached"), std::string::npos) << r.out;
  } else {
    for (const auto& c : j["controllers"]) EXPECT_NE(r.out.find(c["path"].get<std::string>()), std::string::npos);
  }
}

}  // namespace
