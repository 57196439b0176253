// mgstudio run as a script runs it (issue 16): a screenshot of a project that does not load ends
// with status 1, the reason on stderr and no image, instead of waiting on a dialog; a screenshot
// never replaces one of its inputs; and no message prints a file's control characters raw.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/unit/live_support.h"
#include "tests/unit/mgtool_support.h"
#include "tests/unit/support.h"

namespace {

using mg::test::run;
using mg::test::slurp;
using mg::test::ToolRun;

// `timeout` bounds a run that would hang (status 124), so a regression fails instead of stalling CI.
ToolRun studio(const std::string& args) {
  return mg::test::run_command("timeout 120 " + std::string(MGSTUDIO_PATH) + " " + args);
}

TEST(MgstudioCli, AScreenshotOfAProjectThatDoesNotLoadExitsWithStatusOne) {
  const auto dir = mg::test::scratch_dir("mgstudio_bad_projects");
  const std::string proj = mg::test::demo_project(dir);
  const std::string good = slurp(proj);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  nlohmann::json future = nlohmann::json::parse(good), missing_take = future, bad_graph = future;
  future["format_version"] = 99;
  missing_take["takes"][0]["motion"] = "demo/deleted.bvh";
  std::ofstream(dir / "notes.txt") << "notes\n";
  bad_graph["graph"] = "notes.txt";
  const std::vector<std::pair<std::string, std::string>> cases{
      {write("zero.mgproj", ""), "zero.mgproj:byte"},
      {write("truncated.mgproj", good.substr(0, 300)), "truncated.mgproj:byte"},
      {(dir / "missing.mgproj").string(), "missing.mgproj: file not found"},
      {write("future.mgproj", future.dump()), "written by a newer Motion Graph Studio"},
      {write("missing_take.mgproj", missing_take.dump()), "deleted.bvh"},
      {write("bad_graph.mgproj", bad_graph.dump()), "notes.txt"},
  };
  for (const auto& [file, expected] : cases) {
    const auto png = dir / "shot.png";
    std::filesystem::remove(png);
    const ToolRun r = studio(file + " --screenshot " + png.string() + " --size 640x480");
    EXPECT_EQ(r.status, 1) << file << " (124: it hung)\n" << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << file << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(png)) << file;
  }
  // The project itself, or a file of another kind, is never the screenshot's target.
  for (const std::string& target : {proj, (dir / "notes.txt").string()}) {
    const std::string before = slurp(target);
    const ToolRun r = studio(proj + " --screenshot " + target);
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find("refusing"), std::string::npos) << r.out;
    EXPECT_EQ(slurp(target), before);
  }
  // And a project that loads still makes its picture.
  const ToolRun ok = studio(proj + " --screenshot " + (dir / "ok.png").string() + " --size 640x480");
  EXPECT_EQ(ok.status, 0) << ok.out;
  EXPECT_EQ(slurp(dir / "ok.png").substr(1, 3), "PNG");
}

// Issue 16, class 7: files outside the project's folder are listed by `project info`, and names
// from a file (with an escape sequence and bytes that are not UTF-8) never reach the terminal raw.
TEST(MgstudioCli, FilesOutsideTheFolderAreListedAndMessagesAreNeverRaw) {
  const auto dir = mg::test::scratch_dir("mgstudio_outside");
  const std::string proj = mg::test::demo_project(dir);  // takes in dir/demo: inside
  ToolRun r = run("project info --json " + proj);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["files_outside_folder"].empty());
  // The same takes seen from a project one folder down: every take file is outside.
  std::filesystem::create_directories(dir / "sub");
  nlohmann::json j = nlohmann::json::parse(slurp(proj));
  for (auto& t : j["takes"]) {
    t["motion"] = "../" + t["motion"].get<std::string>();
    t["sensor"] = "../" + t["sensor"].get<std::string>();
  }
  j["takes"][0]["motion"] = (dir / "demo" / "demo_curl_right.bvh").string();  // absolute
  const auto sub = dir / "sub" / "shared.mgproj";
  std::ofstream(sub) << j.dump(2);
  r = run("project info --json " + sub.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto outside = nlohmann::json::parse(r.out)["files_outside_folder"];
  EXPECT_EQ(outside.size(), 2 * j["takes"].size());
  EXPECT_EQ(outside[0]["role"], "take demo_curl_right: motion");
  r = run("project info " + sub.string());
  EXPECT_NE(r.out.find("outside the project's folder (" + std::to_string(outside.size()) + " files"), std::string::npos)
      << r.out;
  // A link inside the folder to a file elsewhere counts as outside too.
  std::filesystem::create_symlink(dir / "demo" / "demo_curl_right.bvh", dir / "sub" / "inside.bvh");
  j["takes"][0]["motion"] = "inside.bvh";
  std::ofstream(sub) << j.dump(2);
  r = run("project info --json " + sub.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["files_outside_folder"][0]["path"], (dir / "sub" / "inside.bvh").string());

  // A take path with escape sequences (clear the screen, set the title), stored as JSON escapes
  // so the project parses and the path reaches the "not found" message; and a project with bytes
  // that are no UTF-8, which the JSON parser quotes in its message.
  j["takes"][0]["motion"] = "\x1b[2J\x1b]0;owned\x07x.bvh";
  std::ofstream(dir / "sub" / "escape.mgproj") << j.dump(2);
  std::string text = j.dump(2);
  text.insert(text.find("x.bvh"), "\xff\xfe");
  std::ofstream(dir / "sub" / "bytes.mgproj") << text;
  for (const char* name : {"escape.mgproj", "bytes.mgproj"}) {
    const std::string file = (dir / "sub" / name).string();
    for (const ToolRun& out :
         {run("project info " + file), studio(file + " --screenshot " + (dir / "raw.png").string())}) {
      EXPECT_EQ(out.status, 1) << out.out;
      EXPECT_EQ(out.out.find('\x1b'), std::string::npos) << name << ": an escape sequence reached the terminal";
      EXPECT_EQ(out.out.find('\x07'), std::string::npos) << name;
      EXPECT_EQ(out.out.find('\xff'), std::string::npos) << name << ": a byte that is no UTF-8 reached the terminal";
      // Named: the project whose bytes are bad, the take file whose name is.
      EXPECT_NE(out.out.find(std::string(name) == "bytes.mgproj" ? "bytes.mgproj" : "x.bvh"), std::string::npos)
          << out.out;
    }
  }
  EXPECT_NE(run("project info " + (dir / "sub" / "escape.mgproj").string()).out.find("?[2J?]0;owned?x.bvh"),
            std::string::npos);
}

// --replay CAPTURE=SITE plays captures through the Live dock (a screenshot after --live-seconds):
// every bad argument or capture ends with status 1 naming it and no image; a capture is never the
// screenshot's target; a good replay makes the picture.
TEST(MgstudioCli, AReplayScreenshotRefusesBadCapturesAndSitesAndShowsAGoodOne) {
  const auto dir = mg::test::scratch_dir("mgstudio_replay");
  const std::string proj = mg::test::demo_project(dir);
  mg::test::demo_graph(dir, proj);
  std::vector<mg::test::WiiSample> still;
  for (int i = 0; i < 150; ++i) still.push_back({i / 100.0, 0.0, 1.0, 0.0});
  const std::string left = (dir / "left.txt").string(), right = (dir / "right.txt").string();
  std::ofstream(left) << mg::test::wii_capture(still);
  std::ofstream(right) << mg::test::wii_capture(still);
  std::ofstream(dir / "garbage.txt") << "# hid: 057e 0306 bluetooth\n# section: stream\n0.0 zz31\n";
  const std::string garbage = (dir / "garbage.txt").string();
  const auto png = dir / "live.png";
  const std::string both = " --replay " + left + "=left_forearm --replay " + right + "=right_forearm";
  const std::vector<std::pair<std::string, std::string>> cases{
      {proj + " --replay " + (dir / "gone.txt").string() + "=left_forearm", "gone.txt: no such file"},
      {proj + " --replay " + left, "expected CAPTURE=SITE"},
      {proj + " --replay " + left + "=left_forearm --replay " + garbage + "=right_forearm", "garbage.txt"},
      {proj + " --replay " + left + "=left_hand --replay " + right + "=right_forearm", "left_hand"},
      {proj + " --replay " + left + "=left_forearm", "right_forearm"},
      {proj + both + " --live-seconds abc", "--live-seconds abc"},
      {(dir / "demo" / "demo_curl_right.bvh").string() + both, "needs a project"},
  };
  for (const auto& [args, expected] : cases) {
    std::filesystem::remove(png);
    const ToolRun r = studio(args + " --screenshot " + png.string() + " --size 800x600");
    EXPECT_EQ(r.status, 1) << args << " (124: it hung)\n" << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(png)) << args;
  }
  const std::string before = slurp(left);
  const ToolRun onto = studio(proj + both + " --screenshot " + left);
  EXPECT_EQ(onto.status, 1) << onto.out;
  EXPECT_NE(onto.out.find("refusing"), std::string::npos) << onto.out;
  EXPECT_EQ(slurp(left), before);

  const ToolRun good = studio(proj + both + " --live-seconds 1 --screenshot " + png.string() + " --size 800x600");
  ASSERT_EQ(good.status, 0) << good.out;
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
}

// --export-review and --play as scripts run them: refused before anything opens when the
// target is an input, a file of another kind or there is no project; a take that is not the
// project's ends with status 1; good runs write the report with its table and the trace's
// picture.
TEST(MgstudioCli, ExportReviewAndPlayRefuseBadTargetsAndWriteGoodOnes) {
  const auto dir = mg::test::scratch_dir("mgstudio_review");
  const std::string proj = mg::test::demo_project(dir);
  const auto graph = mg::test::demo_graph(dir, proj);
  std::ofstream(dir / "notes.txt") << "notes\n";
  std::ofstream(dir / "table.csv") << "take,action,motion\nx,y,z.bvh\n";
  const std::vector<std::filesystem::path> watched{proj, graph, dir / "notes.txt", dir / "table.csv"};
  std::vector<std::string> before;
  for (const auto& f : watched) before.push_back(slurp(f));
  const std::vector<std::pair<std::string, std::string>> cases{
      {proj + " --export-review " + proj, "refusing"},
      {proj + " --export-review " + graph.string(), "refusing"},
      {proj + " --export-review " + (dir / "table.html").string(),
       "is a manifest CSV"},  // its table would be table.csv
      {(dir / "demo" / "demo_curl_right.bvh").string() + " --export-review " + (dir / "r.html").string(),
       "needs a project"},
      {(dir / "demo" / "demo_curl_right.bvh").string() + " --play demo_curl_right", "needs a project"},
      {proj + " --play no_such_take --screenshot " + (dir / "p.png").string(), "no take of that name"},
  };
  for (const auto& [args, expected] : cases) {
    const ToolRun r = studio(args + " --size 800x600");
    EXPECT_EQ(r.status, 1) << args << " (124: it hung)\n" << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
  }
  for (std::size_t i = 0; i < watched.size(); ++i) EXPECT_EQ(slurp(watched[i]), before[i]) << watched[i];
  EXPECT_FALSE(std::filesystem::exists(dir / "r.html"));
  EXPECT_FALSE(std::filesystem::exists(dir / "p.png"));

  const auto html = dir / "review.html";
  ToolRun r = studio(proj + " --export-review " + html.string() + " --size 800x600");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(slurp(html).find("<img class=\"strip\""), std::string::npos);
  EXPECT_NE(slurp(dir / "review.csv").find("edge,from_node,to_node"), std::string::npos);
  r = studio(proj + " --play demo_curl_right --screenshot " + (dir / "trace.png").string() + " --size 800x600");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(slurp(dir / "trace.png").substr(1, 3), "PNG");
}

}  // namespace
