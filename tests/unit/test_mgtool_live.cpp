// mgtool live end to end: a UTD-MHAD wrist take turned into Wii Remote reports through the
// inverse of a real calibration (WiiBrew's EEPROM block), replayed through the Wii Remote driver
// into the online search on that subject's graph. It shows the same walk as mgtool play on the
// CSV of what the remote's 10-bit counts decode to (frame for frame: one path), and against the
// original CSV every clip is entered in the same order within one frame (the 10-bit
// quantisation). Then replay on the wall clock through the device manager, and hostile input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <fmt/format.h>

#include "tests/unit/live_support.h"
#include "tests/unit/mgtool_support.h"
#include "tests/unit/support.h"

namespace mg::test {
namespace {

std::vector<std::pair<double, int>> clips(const nlohmann::json& walk) {
  std::vector<std::pair<double, int>> out;
  for (const auto& w : walk) out.emplace_back(w["time_s"].get<double>(), w["clip"].get<int>());
  return out;
}

TEST(MgtoolLive, AWiiRemoteReplayShowsTheWalkOfPlayOnTheSameSamples) {
  MG_REQUIRE_SHARED_DATA();
  const Subject1 s = make_subject1("live_e2e");
  const ToolRun live = run("live " + s.graph.string() + " --replay " + s.capture.string() + "=right_wrist --json");
  ASSERT_EQ(live.status, 0) << live.out;
  const auto l = nlohmann::json::parse(live.out);
  EXPECT_EQ(l["devices"][0]["kind"], "wii-remote");
  EXPECT_EQ(l["devices"][0]["samples"], 172);
  EXPECT_TRUE(l["devices"][0]["calibrated"].get<bool>()) << "the capture's EEPROM reply was used";
  EXPECT_NEAR(l["devices"][0]["rate_hz"].get<double>(), 50.0, 1e-6);

  // 1. Play on the decoded counts: the same samples through the same frame path and search.
  const auto walk = s.dir / "decoded_walk.json";
  ToolRun play = run("play " + s.graph.string() + " --sensor " + s.decoded_csv.string() + " --walk " + walk.string());
  ASSERT_EQ(play.status, 0) << play.out;
  const auto decoded_walk = nlohmann::json::parse(slurp(walk))["walk"];
  const auto live_clips = clips(l["walk"]), decoded_clips = clips(decoded_walk);
  ASSERT_EQ(live_clips.size(), decoded_clips.size());
  for (std::size_t i = 0; i < live_clips.size(); ++i) {
    EXPECT_EQ(live_clips[i].second, decoded_clips[i].second) << i;
    EXPECT_NEAR(live_clips[i].first, decoded_clips[i].first, 1e-9) << i;
  }
  // Live frames are those every sample has passed: play holds the last ones up to a sample period past.
  EXPECT_LE(l["frames"].get<int>(), nlohmann::json::parse(slurp(walk))["frames"].get<int>());

  // 2. Play on the original CSV: the 10-bit counts (0.0095 g on X, 0.019 g on Y and Z, and one
  // sample clipped at the remote's range) move no clip entry by more than one frame.
  const auto walk2 = s.dir / "original_walk.json";
  play = run("play " + s.graph.string() + " --sensor " + s.original_csv.string() + " --walk " + walk2.string());
  ASSERT_EQ(play.status, 0) << play.out;
  const auto original_clips = clips(nlohmann::json::parse(slurp(walk2))["walk"]);
  ASSERT_EQ(live_clips.size(), original_clips.size());
  int moved = 0;
  for (std::size_t i = 0; i < live_clips.size(); ++i) {
    EXPECT_EQ(live_clips[i].second, original_clips[i].second) << "entry " << i;
    EXPECT_LE(std::abs(live_clips[i].first - original_clips[i].first), 1.0 / 60 + 1e-9) << "entry " << i;
    moved += std::abs(live_clips[i].first - original_clips[i].first) > 1e-9;
  }
  EXPECT_LE(moved, 3) << "of " << live_clips.size() << " clip entries";
  // Marker takes have no skeleton: play writes the walk alone, and says so when given nothing to write.
  const ToolRun nothing = run("play " + s.graph.string() + " --sensor " + s.original_csv.string());
  EXPECT_EQ(nothing.status, 1);
  EXPECT_NE(nothing.out.find("nothing to write"), std::string::npos) << nothing.out;
}

TEST(MgtoolLive, AReplayOnTheWallClockGoesThroughTheDeviceManager) {
  MG_REQUIRE_SHARED_DATA();
  const Subject1 s = make_subject1("live_realtime");
  const ToolRun fast = run("live " + s.graph.string() + " --replay " + s.capture.string() + "=right_wrist --json");
  const ToolRun real =
      run("live " + s.graph.string() + " --replay " + s.capture.string() + "=right_wrist --realtime --json");
  ASSERT_EQ(real.status, 0) << real.out;
  const auto f = nlohmann::json::parse(fast.out), r = nlohmann::json::parse(real.out);
  EXPECT_EQ(r["devices"][0]["samples"], 172);
  EXPECT_EQ(r["dropped"], 0);
  // On the wall clock a sample's time is its arrival, a few hundred microseconds off the recorded
  // one, so frames may fall a sample earlier or later. At 50 Hz against 60 Hz frames every fifth
  // sample lies exactly on a frame time, where that jitter decides which frame holds it, and the
  // search's choice between boxing and the tennis swing from 0.75 to 1.1 s hinges on it (in
  // repeated runs 177 or 199 of 199 frames agreed): the labels shown agree on most frames.
  const auto label_at = [](const nlohmann::json& j, double t) {
    std::string label = "-";
    for (const auto& span : j["labels"])
      if (span["start_s"].get<double>() <= t) label = span["label"].get<std::string>();
    return label;
  };
  int same = 0, frames = 0;
  for (double t = 0; t < 3.3; t += 1.0 / 60, ++frames) same += label_at(r, t) == label_at(f, t);
  EXPECT_GE(same, frames * 85 / 100) << same << " of " << frames << " frames";
  EXPECT_NEAR(r["frames"].get<double>(), f["frames"].get<double>(), 3);
  EXPECT_LT(r["latency_ms"]["median"].get<double>(), 50.0) << "arrival to pose";
  // The frames of the first 0.5 s, while the remote's rate was measured, are made at once when
  // the search starts and kept out of the latency (at 60 Hz about 30 of them).
  EXPECT_GE(r["caught_up_frames"].get<int>(), 1);
  EXPECT_LE(r["caught_up_frames"].get<int>(), 40);
  EXPECT_EQ(f["caught_up_frames"].get<int>(), 0) << "a replay as fast as it can has no backlog";
}

TEST(MgtoolLive, HostileArgumentsAndCapturesGetAOneLineError) {
  const auto dir = scratch_dir("live_hostile");
  const std::string proj = demo_project(dir);
  const auto graph = demo_graph(dir, proj);
  std::ofstream(dir / "garbage.txt") << "# hid: 057e 0306 bluetooth\nzz\n";
  std::ofstream(dir / "unknown.txt") << "# hid: 1234 5678 usb\n31000080808a\n";
  std::ofstream(dir / "silent.txt") << "# hid: 057e 0306 bluetooth\n# section: stream\n0.1 300000\n";
  const std::string g = graph.string() + " ";
  const auto d = [&](const char* f) { return (dir / f).string(); };
  // The demo's sites: left and right forearm.
  const ToolRun sites = run("live " + g + "--replay " + d("silent.txt") + "=nosuchsite");
  EXPECT_EQ(sites.status, 1);
  const std::vector<std::pair<std::string, std::string>> cases{
      {"", "give the controllers with --device ID=SITE or the captures with --replay"},
      {"--replay " + d("garbage.txt"), "expected SOURCE=SITE"},
      {"--replay " + d("missing.txt") + "=x", "is not a sensor site of the graph's database"},
      {"--device a=x --replay b=y", "not both"},
      {"--seconds -1 --replay a=b", "--seconds"},
      {"--seconds 1e9 --replay a=b", "--seconds"}};
  for (const auto& [args, expected] : cases) {
    const ToolRun r = run("live " + g + args);
    EXPECT_NE(r.status, 0) << args << ": " << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << ": " << r.out;
  }
  EXPECT_NE(sites.out.find("'nosuchsite' is not a sensor site"), std::string::npos) << sites.out;
  // With the demo's real sites: one missing, one twice, then files that are not captures.
  const ToolRun missing_site = run("live " + g + "--replay " + d("silent.txt") + "=right_forearm");
  EXPECT_EQ(missing_site.status, 1) << missing_site.out;
  EXPECT_NE(missing_site.out.find("no source for the site 'left_forearm'"), std::string::npos) << missing_site.out;
  const ToolRun twice = run("live " + g + "--replay " + d("silent.txt") + "=right_forearm --replay " + d("silent.txt") +
                            "=right_forearm");
  EXPECT_NE(twice.out.find("two sources for the site 'right_forearm'"), std::string::npos) << twice.out;
  const std::string pair = "=right_forearm --replay " + d("silent.txt") + "=left_forearm";
  for (const auto& [file, expected] : std::vector<std::pair<std::string, std::string>>{
           {"garbage.txt", "garbage.txt:line 2"},
           {"unknown.txt", "vendor 1234 product 5678 is not a supported controller"},
           {"missing.txt", "missing.txt"},
           {"silent.txt", "the driver did not start: the remote is gone"}}) {
    const ToolRun r = run("live " + g + "--replay " + d(file.c_str()) + pair);
    EXPECT_EQ(r.status, 1) << file << ": " << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << file << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  }
}

}  // namespace
}  // namespace mg::test

namespace mg::test {
namespace {

TEST(MgtoolRecord, ARecordingOfScriptedControllersReplaysAndImports) {
  const auto dir = scratch_dir("record");
  const auto out = dir / "session";
  const ToolRun r =
      run("record --fake wii-remote --fake dualshock4 --fake pro-controller --seconds 0.6 -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* base :
       {"wii-remote-fake-wii-remote-1", "dualshock4-fake-dualshock4-2", "pro-controller-fake-pro-controller-3"}) {
    SCOPED_TRACE(base);
    const auto hid = out / (std::string(base) + ".hid"), csv = out / (std::string(base) + ".accel.csv");
    ASSERT_TRUE(std::filesystem::exists(hid));
    ASSERT_TRUE(std::filesystem::exists(csv));
    // The capture decodes through its driver, calibrated from the replies it recorded...
    const ToolRun d = run("hid decode --json " + hid.string());
    ASSERT_EQ(d.status, 0) << d.out;
    const auto decoded = nlohmann::json::parse(d.out);
    EXPECT_EQ(decoded["calibration"], "device");
    std::size_t samples = 0;
    for (const auto& rep : decoded["reports"]) samples += rep["samples"].size();
    // ...to as many samples as the CSV has rows, and the CSV reads as a sensor (`mgtool info`).
    const std::string text = slurp(csv);
    EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), samples + 1);
    const ToolRun i = run("info --json " + csv.string());
    ASSERT_EQ(i.status, 0) << i.out;
    const auto info = nlohmann::json::parse(i.out);
    EXPECT_EQ(info["format"], "accel_csv") << info.dump();
    EXPECT_GT(samples, 30u);
  }
}

TEST(MgtoolRecord, HostileOutputsAndNoControllersWriteNothing) {
  const auto dir = scratch_dir("record_hostile");
  std::ofstream(dir / "file") << "keep me\n";
  std::filesystem::create_directories(dir / "full");
  std::ofstream(dir / "full" / "take.hid") << "an earlier recording\n";
  std::filesystem::create_symlink(dir / "elsewhere", dir / "link");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--fake wii-remote --seconds 0.2 -o " + (dir / "file").string(), "exists and is not a folder"},
      {"--fake wii-remote --seconds 0.2 -o " + (dir / "full").string(), "is not empty"},
      {"--fake wii-remote --seconds 0.2 -o " + (dir / "link").string(), "is a link"},
      {"--fake toaster --seconds 0.2 -o " + (dir / "new1").string(), "--fake toaster: not a controller kind"},
      {"--fake wii-remote --seconds 0 -o " + (dir / "new2").string(), "--seconds"},
      {"--fake wii-remote --seconds 1e9 -o " + (dir / "new3").string(), "--seconds"},
      {"--fake wii-remote --device nosuch --seconds 0.3 -o " + (dir / "new4").string(),
       "no controller of those given came up"}};
  for (const auto& [args, expected] : cases) {
    const ToolRun r = run("record " + args);
    EXPECT_NE(r.status, 0) << args << ": " << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << ": " << r.out;
  }
  EXPECT_EQ(slurp(dir / "file"), "keep me\n");
  EXPECT_EQ(slurp(dir / "full" / "take.hid"), "an earlier recording\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "elsewhere"));
  for (const char* d : {"new1", "new2", "new3", "new4"}) EXPECT_FALSE(std::filesystem::exists(dir / d)) << d;
}

}  // namespace
}  // namespace mg::test
