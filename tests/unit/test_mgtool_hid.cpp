// mgtool hid decode on the shared captures (one JSON entry per data line, in file order, with the
// values the captures' README lists) and on hostile input (missing, garbage, no device, unknown
// device, a directory): a one-line error naming the file, exit 1, nothing written.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/unit/mgtool_support.h"
#include "tests/unit/support.h"

namespace mg::test {
namespace {

std::filesystem::path captures() { return data_file("hid-captures"); }

// The 1-based numbers of a capture's data lines (not comments, not blank).
std::vector<std::int64_t> data_lines(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::int64_t> out;
  std::string line;
  for (std::int64_t n = 1; std::getline(in, line); ++n)
    if (!line.empty() && line[0] != '#' && line.find_first_not_of(" \t\r") != std::string::npos) out.push_back(n);
  return out;
}

nlohmann::json decode(const std::string& file) {
  const ToolRun r = run("hid decode --json " + (captures() / file).string());
  EXPECT_EQ(r.status, 0) << r.out;
  return nlohmann::json::parse(r.out);
}

TEST(MgtoolHid, DecodeGivesOneEntryPerDataLineWithTheReadmeValues) {
  if (!std::filesystem::exists(captures())) GTEST_SKIP() << "no " << captures();
  for (const char* file :
       {"switch-pro-bt-E8DA20-steam.txt", "ds4-bt-1C666D-steam.txt", "wii-remote-bt-0017AB-ubuntu-page.txt",
        "dualsense-usb-nondebug.txt", "joycon-r-bt-blueretro.txt"}) {
    SCOPED_TRACE(file);
    const auto j = decode(file);
    const auto lines = data_lines(captures() / file);
    ASSERT_EQ(j["reports"].size(), lines.size());
    for (std::size_t i = 0; i < lines.size(); ++i) ASSERT_EQ(j["reports"][i]["line"], lines[i]) << i;
  }
  const auto pro = decode("switch-pro-bt-E8DA20-steam.txt");
  EXPECT_EQ(pro["device"],
            (nlohmann::json{
                {"vendor_id", "057e"}, {"product_id", "2009"}, {"bus", "bluetooth"}, {"kind", "pro-controller"}}));
  EXPECT_EQ(pro["calibration"], "device");
  for (const auto& r : pro["reports"]) {
    if (r["samples"].empty()) continue;
    EXPECT_EQ(r["section"], "stream");
    EXPECT_EQ(r["id"], 0x30);
    EXPECT_NEAR(r["time_s"].get<double>(), 13.333270, 1e-9);
    ASSERT_EQ(r["samples"].size(), 3u);
    EXPECT_EQ(r["samples"][0]["acc_raw"], nlohmann::json::array({2405, -1349, 2947})) << "report order, no axis change";
    EXPECT_EQ(r["samples"][2]["gyro_raw"], nlohmann::json::array({5, -140, 124}));
    // README: gyro (0.8545, -8.6638, 9.8880) deg/s in sensor axes; device frame (-Y, Z, -X), in rad/s.
    EXPECT_NEAR(r["samples"][0]["gyro_rad_s"][0].get<double>(), 8.6638 * M_PI / 180, 1e-5);
    EXPECT_NEAR(r["samples"][0]["acc_g"][1].get<double>(), 0.7449, 6e-5);
    EXPECT_TRUE(r["samples"][0]["device_time_s"].is_null());
    break;
  }
  const auto ds4 = decode("ds4-bt-1C666D-steam.txt");
  EXPECT_EQ(ds4["crc_failures"], 0);
  for (const auto& r : ds4["reports"]) {
    if (r["samples"].empty()) continue;
    EXPECT_EQ(r["id"], 0x11);
    EXPECT_EQ(r["samples"][0]["acc_raw"], nlohmann::json::array({361, 7209, -4199}));
    EXPECT_NEAR(r["samples"][0]["acc_g"][2].get<double>(), -0.5003, 6e-5);
    EXPECT_EQ(r["samples"][0]["device_time_s"], 0.0);
    break;
  }
  const auto wii = decode("wii-remote-bt-0017AB-ubuntu-page.txt");
  EXPECT_EQ(wii["calibration"], "nominal") << "no EEPROM read in this capture";
  for (const auto& r : wii["reports"]) {
    if (r["samples"].empty()) continue;
    EXPECT_EQ(r["samples"][0]["acc_raw"], nlohmann::json::array({552, 550, 662})) << "the 10-bit counts";
    EXPECT_TRUE(r["samples"][0]["gyro_raw"].is_null());
    EXPECT_TRUE(r["samples"][0]["gyro_rad_s"].is_null());
    break;
  }
  // Without --json: a heading and one row per report.
  const ToolRun text = run("hid decode " + (captures() / "ds4-usb-clone1-run2.txt").string());
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("DualShock 4 (054c:05c4, usb), 18 reports"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(" 0.0286  0.9814  0.1580"), std::string::npos) << text.out;
}

TEST(MgtoolHid, AHidRecorderFileDecodesToo) {
  const auto dir = scratch_dir("hid_recorder");
  // One DualShock 4 USB report (the clone's first, from the shared capture's README values).
  std::vector<int> report(64, 0);
  report[0] = 0x01;
  const auto put = [&](std::size_t at, int v) {
    report[at] = v & 0xFF;
    report[at + 1] = (v >> 8) & 0xFF;
  };
  put(13, -16);
  put(19, 234);
  put(21, 8040);
  put(23, 1294);
  std::string line = "E: 0.004000 64";
  for (int b : report) line += fmt::format(" {:02x}", b);
  std::ofstream(dir / "pad.hid") << "N: Sony Wireless Controller\nI: 3 054c 05c4\n" << line << "\n";
  const ToolRun r = run("hid decode --json " + (dir / "pad.hid").string());
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["device"]["bus"], "usb");
  ASSERT_EQ(j["reports"].size(), 1u);
  EXPECT_EQ(j["reports"][0]["line"], 3);
  EXPECT_EQ(j["reports"][0]["samples"][0]["acc_raw"], nlohmann::json::array({234, 8040, 1294}));
  EXPECT_EQ(j["calibration"], "nominal");
}

TEST(MgtoolHid, HostileCapturesGetAOneLineErrorNamingTheFile) {
  const auto dir = scratch_dir("hid_hostile");
  std::ofstream(dir / "garbage.txt") << "# hid: 054c 05c4 usb\n01zz\n";
  std::ofstream(dir / "nodevice.txt") << "# section: stream\n3100008080\n";
  std::ofstream(dir / "unknown.txt") << "# hid: 1234 5678 usb\n3100008080\n";
  std::ofstream(dir / "badlength.hid") << "I: 3 054c 05c4\nE: 0.1 9 01 02\n";
  std::ofstream(dir / "back.txt") << "# hid: 054c 05c4 usb\n2.0 01\n1.0 01\n";
  std::filesystem::create_directories(dir / "folder");
  const std::vector<std::pair<std::string, std::string>> cases{
      {"missing.txt", "missing.txt"},
      {"garbage.txt", "garbage.txt:line 2: expected a report as contiguous hex"},
      {"nodevice.txt", "nodevice.txt: names no controller"},
      {"unknown.txt", "unknown.txt: vendor 1234 product 5678 is not a supported controller"},
      {"badlength.hid", "badlength.hid:line 2: the line says 9 bytes and holds 2"},
      {"back.txt", "back.txt:line 3: time 1 s goes back"},
      {"folder", "folder"}};
  for (const auto& [file, expected] : cases) {
    const ToolRun r = run("hid decode " + (dir / file).string());
    EXPECT_EQ(r.status, 1) << file << ": " << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << file << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 6) << "nothing written beside the inputs";
}

}  // namespace
}  // namespace mg::test
