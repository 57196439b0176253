// The Wii Remote protocol (core/devices/wiimote.h) against golden vectors and real captures: the
// decoded values of each shared capture's first reports are the ones its README lists, computed
// there by an independent script from the protocol layouts.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>

#include "core/devices/hid_capture.h"
#include "core/devices/wiimote.h"
#include "tests/unit/support.h"

namespace mg::wiimote {
namespace {

using Bytes = std::vector<std::uint8_t>;

TEST(Wiimote, GoldenVectorsDecodeAndEncode) {
  // A published 0x31 report (controllers.md): X = 0x86 << 2 | 2, Y = 0x8a << 2 | 2, Z = 0xa5 << 2.
  const auto r = parse_core(Bytes{0x31, 0x40, 0x20, 0x86, 0x8a, 0xa5});
  ASSERT_TRUE(r && r->accel);
  EXPECT_EQ(*r->accel, (Accel10{538, 554, 660}));
  EXPECT_EQ(r->buttons, 0) << "the accelerometer's low bits are no buttons";
  // Buttons: A and Home on byte 2, Up and Plus on byte 1, with accelerometer bits set around them.
  const auto b = parse_core(Bytes{0x31, 0x18 | 0x60, 0x88 | 0x60, 0x80, 0x80, 0x80});
  ASSERT_TRUE(b);
  EXPECT_EQ(b->buttons, kUp | kPlus | kA | kHome);
  EXPECT_FALSE(parse_core(Bytes{0x31, 0, 0, 0x80, 0x80})) << "a truncated report";
  EXPECT_FALSE(parse_core(Bytes{0x99, 0, 0, 0, 0, 0})) << "an unknown id";
  EXPECT_FALSE(parse_core(Bytes{})) << "nothing";
  EXPECT_FALSE(parse_core(Bytes{0x30, 0, 0})->accel) << "buttons-only mode";
  // Padded reads (Windows pads to the longest report) decode the same.
  Bytes padded{0x31, 0x40, 0x20, 0x86, 0x8a, 0xa5};
  padded.resize(22, 0xEE);
  EXPECT_EQ(*parse_core(padded)->accel, (Accel10{538, 554, 660}));

  // Output reports (controllers.md; the kernel's wiiproto_req_* build the same bytes).
  EXPECT_EQ(read_eeprom(kCalibrationAddress, kCalibrationBytes, false), (Bytes{0x17, 0, 0, 0, 0x16, 0, 0x0a}));
  EXPECT_EQ(read_eeprom(kCalibrationBackupAddress, kCalibrationBytes, true), (Bytes{0x17, 1, 0, 0, 0x20, 0, 0x0a}));
  EXPECT_EQ(report_mode(kButtonsAccel, true, false), (Bytes{0x12, 0x04, 0x31}));
  EXPECT_EQ(report_mode(kButtonsAccel, true, true), (Bytes{0x12, 0x05, 0x31})) << "rumble kept";
  EXPECT_EQ(status_request(false), (Bytes{0x15, 0x00}));
  EXPECT_EQ(player_leds(1, false), (Bytes{0x11, 0x10}));
  EXPECT_EQ(player_leds(4, true), (Bytes{0x11, 0x81}));
  EXPECT_EQ(player_leds(0, false), (Bytes{0x11, 0x00}));
  EXPECT_EQ(rumble(true), (Bytes{0x10, 0x01}));
}

TEST(Wiimote, CalibrationChecksEveryBlockAndFallsBackToTheBackup) {
  const auto dir = test::data_file("hid-captures");
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "no " << dir;
  // The EEPROM bytes WiiBrew quotes; its README: zero=(521, 521, 521), one_g=(627, 626, 632).
  const HidCapture eeprom = read_hid_capture(dir / "wii-eeprom-calibration-wiibrew.txt");
  ASSERT_EQ(eeprom.memory.size(), 1u);
  const Bytes good = eeprom.memory[0].bytes;
  const auto c = parse_calibration(good);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->zero, (Accel10{521, 521, 521}));
  EXPECT_EQ(c->one_g, (Accel10{627, 626, 632}));
  const Eigen::Vector3d g = c->to_g(Accel10{627, 521, 410});  // +1 g, 0 g, -1 g
  EXPECT_NEAR(g.x(), 1.0, 1e-12);
  EXPECT_NEAR(g.y(), 0.0, 1e-12);
  EXPECT_NEAR(g.z(), -1.0, 1e-12);
  // One flipped bit breaks the checksum: the backup is used; both broken, none.
  Bytes bad = good;
  bad[4] ^= 0x01;
  EXPECT_FALSE(parse_calibration(bad));
  EXPECT_EQ(choose_calibration(bad, good)->one_g, c->one_g);
  EXPECT_FALSE(choose_calibration(bad, bad));
  EXPECT_FALSE(parse_calibration(Bytes(good.begin(), good.begin() + 9))) << "short block";
  // A block whose checksum holds but whose one-g point is not above zero is no calibration.
  Bytes flat{0x80, 0x80, 0x80, 0x00, 0x80, 0x80, 0x80, 0x00, 0x40, 0};
  flat[9] = static_cast<std::uint8_t>((0x55 + 0x80 * 6 + 0x40) & 0xFF);
  EXPECT_FALSE(parse_calibration(flat));
}

// "### `FILE`" then "- stream first ... report (...): report=0x31; buttons=0x0000; accel_raw=(a, b, c)"
// and "flags=0x02; battery=195" for a first status report.
struct Expected {
  std::optional<Accel10> accel;
  std::optional<std::pair<int, int>> status;  // flags, battery
};
std::map<std::string, Expected> readme_decodes(const std::filesystem::path& readme) {
  std::map<std::string, Expected> out;
  std::ifstream in(readme);
  std::string line, file;
  const std::regex heading("^### `(wii-remote[^`]+)`"),
      accel(R"(first motion report.*accel_raw=\((\d+), (\d+), (\d+)\))"),
      status(R"(first report .*id 0x20.*flags=0x([0-9a-f]+); battery=(\d+))");
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, heading)) {
      file = m[1];
    } else if (line.rfind("### ", 0) == 0) {
      file.clear();
    } else if (!file.empty() && std::regex_search(line, m, accel)) {
      out[file].accel =
          Accel10{static_cast<std::uint16_t>(std::stoi(m[1])), static_cast<std::uint16_t>(std::stoi(m[2])),
                  static_cast<std::uint16_t>(std::stoi(m[3]))};
    } else if (!file.empty() && std::regex_search(line, m, status)) {
      out[file].status = std::pair{std::stoi(m[1], nullptr, 16), std::stoi(m[2])};
    }
  }
  return out;
}

TEST(Wiimote, RealCapturesDecodeAsTheirReadmeSays) {
  const auto dir = test::data_file("hid-captures");
  if (!std::filesystem::exists(dir / "README.md")) GTEST_SKIP() << "no " << dir;
  const auto expected = readme_decodes(dir / "README.md");
  ASSERT_EQ(expected.size(), 4u) << "the README's four Wii Remote captures";
  for (const auto& [file, want] : expected) {
    SCOPED_TRACE(file);
    const HidCapture c = read_hid_capture(dir / file);
    EXPECT_EQ(c.vendor_id, kVendor);
    EXPECT_EQ(c.product_id, kProduct);
    std::optional<Accel10> first_accel;
    int cores = 0, statuses = 0, replies = 0;
    for (const HidReport& r : c.input) {
      if (const auto core = parse_core(r.bytes)) {
        ++cores;
        if (core->accel && !first_accel) first_accel = core->accel;
        EXPECT_LE(core->accel.value_or(Accel10{}).x, 1023);
      } else if (const auto s = parse_status(r.bytes)) {
        ++statuses;
      } else if (const auto reply = parse_read_reply(r.bytes)) {
        ++replies;
        EXPECT_LE(reply->data.size(), 16u);
      } else {
        EXPECT_EQ(r.bytes.front(), kAck) << "line " << r.line << ": a report nothing decodes";
      }
    }
    EXPECT_GT(cores, 0);
    ASSERT_TRUE(want.accel);
    ASSERT_TRUE(first_accel);
    EXPECT_EQ(*first_accel, *want.accel);
    if (want.status) {
      const auto s = parse_status(c.input.front().bytes);
      ASSERT_TRUE(s);
      EXPECT_EQ(s->extension, (want.status->first & 0x02) != 0);
      EXPECT_EQ(s->battery, want.status->second);
    }
  }
  // A real read reply: the remote answered a read at 0x00fa with error 7 (nothing there) and no data.
  const HidCapture sync = read_hid_capture(dir / "wii-remote-bt-0017AB-ubuntu-sync.txt");
  const auto first_reply = std::find_if(sync.input.begin(), sync.input.end(),
                                        [](const HidReport& r) { return r.bytes.front() == kReadReply; });
  ASSERT_NE(first_reply, sync.input.end());
  const auto reply = parse_read_reply(first_reply->bytes);
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->address, 0x00fa);
  EXPECT_EQ(reply->error, 7);
  EXPECT_TRUE(reply->data.empty());
}

}  // namespace
}  // namespace mg::wiimote
