// mgtool under hostile input (issue 16): files and arguments meant to crash it, to make it
// write over something the user needs, to follow a planted link or to cost gigabytes. Each
// class of attack has a test here; each asserts the one-line error and that nothing changed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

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
    EXPECT_EQ(nlohmann::json::parse(slurp(out))["format_version"], 1) << out;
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
  const nlohmann::json good = nlohmann::json::parse(slurp(graph));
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
