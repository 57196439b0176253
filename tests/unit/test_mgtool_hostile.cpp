// mgtool under hostile input (issue 16): files and arguments meant to crash it, to make it
// write over something the user needs, to follow a planted link or to cost gigabytes. Each
// class of attack has a test here; each asserts the one-line error and that nothing changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

#include "tests/unit/graph_text.h"
#include "tests/unit/mgtool_support.h"
#include "tests/unit/support.h"

namespace {

using mg::test::demo_project;
using mg::test::run;
using mg::test::slurp;
using mg::test::ToolRun;

// Planted links (issue 16, class 3): a link where the old saver put its temporary file, and
// the output itself a link to someone else's file. The build writes its graph, and neither link
// target changes; no temporary file is left beside the output.
TEST(MgtoolHostile, APlantedLinkIsNeverWrittenThrough) {
  const auto dir = mg::test::scratch_dir("mgtool_links");
  const std::string proj = demo_project(dir);
  const auto victim = dir / "someone_elses.txt", other = dir / "another.mggraph";
  std::ofstream(victim) << "precious\n";
  // A file a build may replace (it says it is a graph), reached through a link.
  const std::string other_graph = R"({"format": "motion-graph-studio.graph", "owner": "someone else"})";
  std::ofstream(other) << other_graph;
  const auto graph = dir / "g.mggraph", linked = dir / "linked.mggraph";
  std::filesystem::create_symlink(victim, dir / "g.mggraph.tmp~");
  std::filesystem::create_symlink(other, linked);
  ToolRun r = run("build " + proj + " -o " + graph.string() + " --threshold 4%");
  ASSERT_EQ(r.status, 0) << r.out;
  r = run("build " + proj + " -o " + linked.string() + " --threshold 4% --keep-project");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_EQ(slurp(other), other_graph);
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "g.mggraph.tmp~")) << "the planted link is left alone";
  for (const auto& out : {graph, linked}) {
    EXPECT_FALSE(std::filesystem::is_symlink(out)) << out;
    EXPECT_EQ(mg::test::graph_file_header(out)["format_version"], 2) << out;
  }
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    EXPECT_NE(entry.path().filename().string().rfind(".g.mggraph.", 0), 0u) << "left over: " << entry.path();
  // Saving over the project keeps its permissions.
  std::filesystem::permissions(proj, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write |
                                         std::filesystem::perms::group_read);
  r = run("build " + proj + " -o " + graph.string() + " --threshold 4%");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(
      std::filesystem::status(proj).permissions() & std::filesystem::perms::all,
      std::filesystem::perms::owner_read | std::filesystem::perms::owner_write | std::filesystem::perms::group_read);
}

// A graph file that would crash the search (issue 16, class 1: a ring outside the takes, an
// empty ring) is refused by `play` in both modes with the file and the ring named.
TEST(MgtoolHostile, AGraphTheSearchCannotUseIsRefusedNotCrashedOn) {
  const auto dir = mg::test::scratch_dir("mgtool_bad_ring");
  const std::string proj = demo_project(dir);
  const auto graph = mg::test::demo_graph(dir, proj);
  const nlohmann::json good = mg::test::graph_file_text(graph);  // written back as version 1
  const std::string sensor = (dir / "demo" / "demo_curl_right.accel.csv").string();
  for (const auto& [key, value, expected] : std::vector<std::tuple<std::string, nlohmann::json, std::string>>{
           {"first", 100000000, "ring 0: its frames"}, {"nodes", nlohmann::json::array(), "ring 0: has no nodes"}}) {
    nlohmann::json bad = good;
    bad["rings"][0][key] = value;
    const auto file = dir / ("bad_" + key + ".mggraph");
    std::ofstream(file) << bad.dump();
    for (const char* mode : {"match", "paper"}) {
      const ToolRun r = run("play " + file.string() + " --project " + proj + " --sensor " + sensor + " -o " +
                            (dir / "out.bvh").string() + " --mode " + mode);
      EXPECT_EQ(r.status, 1) << mode << ": " << r.out;
      EXPECT_NE(r.out.find(file.string()), std::string::npos) << r.out;
      EXPECT_NE(r.out.find(expected), std::string::npos) << r.out;
      EXPECT_FALSE(std::filesystem::exists(dir / "out.bvh"));
    }
  }
}

}  // namespace

namespace {

// Lost files (issue 16, class 2): no output is one of the command's inputs (compared as files:
// the same name, a hard link, a symlink), no output replaces a file of another kind, and a
// project's edits are replaced only with --force. Every refusal leaves the files as they were.
TEST(MgtoolHostile, NoOutputReplacesAnInputAFileOfAnotherKindOrAProjectsEdits) {
  const auto dir = mg::test::scratch_dir("mgtool_lost_files");
  const std::string proj = demo_project(dir);
  ASSERT_EQ(run("sync " + proj).status, 0);
  const auto graph = mg::test::demo_graph(dir, proj, "g.mggraph");
  const auto take = dir / "demo" / "demo_curl_left.bvh", sensor = dir / "demo" / "demo_curl_right.accel.csv";
  const auto manifest = dir / "demo" / "manifest.csv", notes = dir / "notes.txt";
  std::ofstream(notes) << "someone's notes\n";
  std::filesystem::create_hard_link(proj, dir / "hard.mggraph");
  std::filesystem::create_symlink(take, dir / "soft.mggraph");
  const std::vector<std::filesystem::path> watched{proj, graph, take, sensor, manifest, notes};
  std::vector<std::string> before;
  for (const auto& f : watched) before.push_back(slurp(f));

  const std::string play = "play " + graph.string() + " --sensor " + sensor.string();
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"build " + proj + " -o " + proj + " --keep-project", "input"},
           {"build " + proj + " -o " + take.string(), "input"},
           {"build " + proj + " -o " + (dir / "hard.mggraph").string(), "input"},
           {"build " + proj + " -o " + (dir / "soft.mggraph").string(), "input"},
           {"build " + proj + " -o " + notes.string(), "is a text file, not a motion graph"},
           {"build " + proj + " -o " + (dir / "demo").string(), "is a folder"},
           {play + " -o " + sensor.string(), "input"},
           {play + " -o " + proj, "input"},
           {play + " -o " + graph.string(), "input"},
           {play + " -o " + (dir / "o.bvh").string() + " --walk " + (dir / "o.bvh").string(), "name the same file"},
           {play + " -o " + notes.string(), "is a text file, not a BVH motion"},
           {play + " -o " + (dir / "o.bvh").string() + " --walk " + manifest.string(), "is a manifest CSV, not a walk"},
           {play + " --trace " + graph.string(), "input"},
           {play + " --trace " + (dir / "soft.mggraph").string(), "input"},
           {play + " --walk " + (dir / "o.json").string() + " --trace " + (dir / "o.json").string(),
            "name the same file"},
           {play + " --trace " + manifest.string(), "is a manifest CSV, not a search trace"},
           {"project create " + proj + " --manifest " + manifest.string(), "would lose 24 sensor synchronisations"},
           {"project create " + manifest.string() + " --manifest " + manifest.string(), "input"},
           {"project create " + notes.string() + " --manifest " + manifest.string(), "is a text file, not a project"},
       }) {
    const ToolRun r = run(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
  }
  for (std::size_t i = 0; i < watched.size(); ++i) EXPECT_EQ(slurp(watched[i]), before[i]) << watched[i];
  EXPECT_FALSE(std::filesystem::exists(dir / "o.bvh"));

  // --force replaces the project (and then there is nothing left to lose, so no --force is
  // needed to create it again).
  ToolRun r = run("project create " + proj + " --manifest " + manifest.string() + " --force");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(proj))["takes"][0]["sensors"][0]["sync"]["source"], "none");
  r = run("project create " + proj + " --manifest " + manifest.string());
  EXPECT_EQ(r.status, 0) << r.out;
  // A project with a label edited by hand is refused too, and says so.
  nlohmann::json edited = nlohmann::json::parse(slurp(proj));
  edited["takes"][1]["labels"][0]["end"] = 100;
  std::ofstream(proj) << edited.dump(2);
  r = run("project create " + proj + " --manifest " + manifest.string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("1 take's labels"), std::string::npos) << r.out;

  // The demo refuses a folder whose manifest was edited, writes nothing, and --force restores it.
  const std::string original = slurp(manifest);
  std::ofstream(manifest, std::ios::app) << "my_take,wave,my_take.bvh,,,,,,\n";
  const std::string mine = slurp(manifest);
  r = run("demo " + (dir / "demo").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("manifest.csv"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
  EXPECT_EQ(slurp(manifest), mine);
  EXPECT_EQ(run("demo " + (dir / "demo").string() + " --force").status, 0);
  EXPECT_EQ(slurp(manifest), original);
  EXPECT_EQ(run("demo " + (dir / "demo").string()).status, 0) << "the same demo again changes nothing";
}

}  // namespace

namespace {

// Small files, huge cost (issue 16, class 4): each of these files is a few hundred bytes (the
// manifest a few hundred kilobytes) and used to ask for gigabytes. Each is now refused where the
// absurd value is read, with the file and the line or the take named, before anything large is
// allocated.
TEST(MgtoolHostile, ASmallFileCannotAskForGigabytes) {
  const auto dir = mg::test::scratch_dir("mgtool_small_huge");
  const std::string proj = demo_project(dir);
  const auto graph = mg::test::demo_graph(dir, proj);
  const auto expect_refused = [&](const std::string& args, const std::vector<std::string>& expected) {
    const ToolRun r = run(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    for (const auto& e : expected) EXPECT_NE(r.out.find(e), std::string::npos) << args << "\n" << r.out;
  };
  // Two samples a million seconds apart: 166 bytes that resampled at 60 Hz were 7.5 GB.
  const auto gap = dir / "gap.accel.csv";
  std::ofstream(gap) << "time_s,right_forearm_acc_x_g,right_forearm_acc_y_g,right_forearm_acc_z_g\n"
                        "0.0,0.1,0.2,0.9\n0.01,0.1,0.2,0.9\n1000000.0,0.1,0.2,0.9\n";
  expect_refused("play " + graph.string() + " --sensor " + gap.string() + " -o " + (dir / "o.bvh").string(),
                 {gap.string() + ":line 4:", "without a sample", "split it"});
  // A sensor recording longer than six hours, sample by sample one second apart.
  const auto days = dir / "days.accel.csv";
  {
    std::ofstream out(days);
    out << "time_s,right_forearm_acc_x_g,right_forearm_acc_y_g,right_forearm_acc_z_g\n";
    for (int i = 0; i <= 6 * 3600 + 1; ++i) out << i << ",0,0,1\n";
  }
  expect_refused("play " + graph.string() + " --sensor " + days.string() + " -o " + (dir / "o.bvh").string(),
                 {days.string() + ":line 21603:", "runs past 21600 s"});
  EXPECT_FALSE(std::filesystem::exists(dir / "o.bvh"));

  // An AMC take at 1e-3 Hz (the project's amc_rate_hz): refused as the project is read.
  const auto amc = mg::test::data_file("cmu-asf-amc/07_05-walk.amc");
  std::ofstream(dir / "amc.csv") << "take,action,motion\nwalk," + std::string("walk,") + amc.string() + "\n";
  const std::string amc_proj = (dir / "amc.mgproj").string();
  ASSERT_EQ(run("project create " + amc_proj + " --manifest " + (dir / "amc.csv").string()).status, 0);
  nlohmann::json j = nlohmann::json::parse(slurp(amc_proj));
  j["takes"][0]["amc_rate_hz"] = 1e-3;
  std::ofstream(amc_proj) << j.dump(2);
  expect_refused("project info " + amc_proj, {amc_proj + ":", "take 'walk': amc_rate_hz is 0.001, expected 1 to"});
  // A BVH whose 1000 frames last 10 s each, and one of 30,000 frames at 1 Hz (8 hours).
  const std::string head =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
      "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\n";
  std::string slow = head + "Frames: 1000\nFrame Time: 10\n", long_take = head + "Frames: 30000\nFrame Time: 1\n";
  for (int f = 0; f < 1000; ++f) slow += "0 0 0\n";
  for (int f = 0; f < 30000; ++f) long_take += "0 0 0\n";
  std::ofstream(dir / "slow.bvh") << slow;
  std::ofstream(dir / "long.bvh") << long_take;
  expect_refused("info " + (dir / "slow.bvh").string(), {"slow.bvh:line 13:", "frame time 10 s is not plausible"});
  expect_refused("info " + (dir / "long.bvh").string(), {"long.bvh:line 12:", "longer than a take can be"});
  // A manifest of far more takes than a studio has (each row a few bytes): refused at the row
  // past the limit, before any take is imported.
  {
    std::ofstream out(dir / "many.csv");
    out << "take,motion\n";
    for (int i = 0; i < 20001; ++i) out << 't' << i << ",x.bvh\n";
  }
  expect_refused("project create " + (dir / "many.mgproj").string() + " --manifest " + (dir / "many.csv").string(),
                 {"many.csv:line 20002:", "more than 20000 takes"});
  EXPECT_FALSE(std::filesystem::exists(dir / "many.mgproj"));
  // Absurd settings are refused by their ranges before any work.
  expect_refused("play " + graph.string() + " --sensor " + (dir / "demo" / "demo_curl_right.accel.csv").string() +
                     " -o " + (dir / "o.bvh").string() + " --set window_s=100000",
                 {"window_s"});
}

// Exit 0 with wrong output (issue 16, class 5): every number read from a file or an argument
// is checked for type, finiteness and range where it enters; a key given twice is refused.
// The approximate search's options: out of range or without --approximate, refused before
// anything is read or written.
TEST(MgtoolHostile, TheApproximateSearchsOptionsAreCheckedBeforeAnythingRuns) {
  const auto dir = mg::test::scratch_dir("mgtool_approximate_options");
  const std::string proj = demo_project(dir);
  const std::string out = (dir / "a.mggraph").string();
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"build " + proj + " -o " + out + " --neighbours 8", "--neighbours requires --approximate"},
           {"build " + proj + " -o " + out + " --approximate --neighbours 0", "--neighbours: Value 0 not in range"},
           {"build " + proj + " -o " + out + " --approximate --neighbours 1e9", "--neighbours"},
           {"bench build --neighbours 8", "--neighbours requires --approximate"},
           {"bench candidates --frames 50", "--frames: Value 50 not in range"},
           {"bench candidates --quantiles 0.9", "--quantiles: Value 0.9 not in range"},
           {"bench candidates --manifest " + (dir / "none.csv").string(), "File does not exist"}}) {
    const ToolRun r = run(args);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(MgtoolHostile, AbsurdNumbersAndRepeatedKeysAreRefusedWhereTheyEnter) {
  const auto dir = mg::test::scratch_dir("mgtool_absurd_numbers");
  const std::string proj = demo_project(dir);
  const auto graph = mg::test::demo_graph(dir, proj);
  const nlohmann::json good = nlohmann::json::parse(slurp(proj));
  const auto refused = [&](const std::string& args, const std::string& expected) {
    const ToolRun r = run(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
  };
  const auto edited = [&](const std::string& name, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    const auto file = dir / name;
    std::ofstream(file) << j.dump(2);
    return file.string();
  };
  const std::string weights = edited("weights.mgproj", [](nlohmann::json& j) {
    j["database"]["points"] = {"Hips", "Head"};
    j["database"]["point_weights"] = {1e308, 1};
  });
  refused("build " + weights + " -o " + (dir / "w.mggraph").string(), "point weight is 1e+308, expected 0 to 1000");
  EXPECT_FALSE(std::filesystem::exists(dir / "w.mggraph"));
  for (const auto& [name, begin, end, expected] :
       std::vector<std::tuple<std::string, nlohmann::json, nlohmann::json, std::string>>{
           {"negative", -5, 10, "begin is -5, expected 0 to"},
           {"reversed", 50, 10, "end is 10, expected 50 to"},
           {"huge", 0, nlohmann::json(std::uint64_t{1} << 63), "end is 9223372036854775808, expected 0 to"},
           {"fraction", 0.5, 10, "begin must be a whole number"}}) {
    // Copies: clang 14 cannot capture structured bindings in a lambda.
    const nlohmann::json first = begin, last = end;
    const std::string file = edited(name + ".mgproj", [&](nlohmann::json& j) {
      j["takes"][0]["labels"][0]["begin"] = first;
      j["takes"][0]["labels"][0]["end"] = last;
    });
    refused("project info " + file, file + ": take 'demo_curl_right': label 'curl_right'");
    refused("project info " + file, expected);
  }
  const std::string past = edited("past.mgproj", [](nlohmann::json& j) { j["takes"][0]["labels"][0]["end"] = 100000; });
  refused("build " + past + " -o " + (dir / "p.mggraph").string(),
          "label 'curl_right' ends at frame 100000, the take has");
  const std::string offset =
      edited("offset.mgproj", [](nlohmann::json& j) { j["takes"][0]["sensors"][0]["sync"]["offset_s"] = 1e300; });
  refused("project info " + offset, "offset_s is 1e+300");
  // A key given twice: in a project and in a graph.
  std::string twice = slurp(proj);
  twice.replace(twice.find("\"rate_hz\""), 9, "\"rate_hz\": 30, \"rate_hz\"");
  std::ofstream(dir / "twice.mgproj") << twice;
  refused("project info " + (dir / "twice.mgproj").string(),
          "key \"rate_hz\" appears twice in one object (in database)");
  std::string graph_twice = slurp(graph);
  graph_twice.replace(graph_twice.find("\"rate_hz\""), 9, "\"rate_hz\": 30, \"rate_hz\"");
  std::ofstream(dir / "twice.mggraph") << graph_twice;
  refused("play " + (dir / "twice.mggraph").string() + " --project " + proj + " --sensor " +
              (dir / "demo" / "demo_curl_right.accel.csv").string() + " -o " + (dir / "o.bvh").string(),
          "key \"rate_hz\" appears twice");
  // Arguments: a time past the take is refused however large, like one just past the end.
  for (const char* at : {"100s", "1e308s", "-1s", "nans"})
    refused("build " + proj + " -o " + (dir / "d.mggraph").string() + " --default-pose demo_default_arms_forward:" + at,
            "--default-pose");
  EXPECT_FALSE(std::filesystem::exists(dir / "d.mggraph"));
  // An argument out of its range is refused by the command line parser (CLI11's own status).
  const ToolRun threads = run("sync " + proj + " --threads 100000");
  EXPECT_NE(threads.status, 0);
  EXPECT_NE(threads.out.find("--threads"), std::string::npos) << threads.out;
}

}  // namespace
