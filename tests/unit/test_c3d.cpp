#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/mocap/c3d.h"
#include "tests/unit/alloc_probe.h"
#include "tests/unit/c3d_writer.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

TEST(C3d, Hdm05HeaderAndLabels) {
  MG_REQUIRE_SHARED_DATA();
  const C3dData d = read_c3d(test::data_file("hdm05/HDM_dg_06-03_03_120.c3d"));
  EXPECT_EQ(d.markers.markers(), 44);
  EXPECT_EQ(d.markers.frames, 202);
  EXPECT_EQ(d.markers.first_frame, 2925);
  EXPECT_DOUBLE_EQ(d.markers.rate_hz, 120.0);
  EXPECT_EQ(d.processor, C3dProcessor::intel);
  EXPECT_TRUE(d.float_storage);
  EXPECT_NEAR(d.point_scale, 0.1, 1e-6);
  EXPECT_EQ(d.point_units, "mm");
  EXPECT_EQ(d.analog_channels, 0);
  EXPECT_EQ(d.markers.names[3], "Daniel:LFHD");
  EXPECT_GE(d.markers.find("LWRA"), 0);
  EXPECT_GE(d.markers.find("RWRB"), 0);
  // Head markers are above the ankle markers once turned to Y up (metres).
  const int head = d.markers.find("LFHD"), ankle = d.markers.find("LANK");
  for (int f = 0; f < d.markers.frames; f += 20) {
    if (!d.markers.valid(f, head) || !d.markers.valid(f, ankle)) continue;
    const double dy = d.markers.at(f, head).y() - d.markers.at(f, ankle).y();
    EXPECT_GT(dy, 1.2);
    EXPECT_LT(dy, 2.0);
  }
}

TEST(C3d, GolfFilesRatesAndCounts) {
  MG_REQUIRE_SHARED_DATA();
  const C3dData driver = read_c3d(test::data_file("gears-golf-c3d/C3D_TA_Driver.c3d"));
  EXPECT_EQ(driver.markers.markers(), 38);
  EXPECT_EQ(driver.markers.frames, 654);
  EXPECT_DOUBLE_EQ(driver.markers.rate_hz, 360.0);
  const C3dData iron = read_c3d(test::data_file("gears-golf-c3d/C3D_TA_Iron.c3d"));
  EXPECT_EQ(iron.markers.markers(), 38);
  EXPECT_EQ(iron.markers.frames, 657);
  EXPECT_DOUBLE_EQ(iron.markers.rate_hz, 359.0);
  EXPECT_GE(iron.markers.find("HeadTop"), 0);
  // The golf files mark missing samples with negative residuals: a few percent are gaps.
  EXPECT_GT(iron.markers.gap_fraction(), 0.0);
  EXPECT_LT(iron.markers.gap_fraction(), 0.2);
}

test::C3dSpec two_marker_spec() {
  test::C3dSpec s;
  s.labels = {"A", "B"};
  s.rate = 250;
  s.first_frame = 10;
  for (int f = 0; f < 5; ++f)
    s.frames.push_back({std::array<float, 4>{100.f + f, 200.f, 300.f, 1.f},
                        std::array<float, 4>{-50.f, 20.f * f, 1000.f, f == 2 ? -1.f : 0.5f}});
  return s;
}

void expect_two_markers(const C3dData& d) {
  ASSERT_EQ(d.markers.markers(), 2);
  ASSERT_EQ(d.markers.frames, 5);
  EXPECT_EQ(d.markers.first_frame, 10);
  EXPECT_DOUBLE_EQ(d.markers.rate_hz, 250.0);
  EXPECT_EQ(d.markers.names[1], "B");
  for (int f = 0; f < 5; ++f) {
    // Z-up millimetres -> Y-up metres: (x, y, z) -> (x, z, -y) / 1000.
    EXPECT_NEAR(d.markers.at(f, 0).x(), (100.0 + f) / 1000, 1e-4);
    EXPECT_NEAR(d.markers.at(f, 0).y(), 0.3, 1e-4);
    EXPECT_NEAR(d.markers.at(f, 0).z(), -0.2, 1e-4);
    EXPECT_EQ(d.markers.valid(f, 1), f != 2);
  }
  EXPECT_NEAR(d.markers.at(4, 1).z(), -0.08, 1e-4);
}

TEST(C3d, IntelFloat) { expect_two_markers(parse_c3d(test::make_c3d(two_marker_spec()), "intel.c3d")); }

TEST(C3d, IntegerStorage) {
  auto s = two_marker_spec();
  s.float_storage = false;
  const C3dData d = parse_c3d(test::make_c3d(s), "int.c3d");
  EXPECT_FALSE(d.float_storage);
  expect_two_markers(d);
}

TEST(C3d, MipsBigEndian) {
  auto s = two_marker_spec();
  s.processor = 86;
  const C3dData d = parse_c3d(test::make_c3d(s), "mips.c3d");
  EXPECT_EQ(d.processor, C3dProcessor::mips);
  expect_two_markers(d);
}

TEST(C3d, DecVaxFloats) {
  auto s = two_marker_spec();
  s.processor = 85;
  const C3dData d = parse_c3d(test::make_c3d(s), "dec.c3d");
  EXPECT_EQ(d.processor, C3dProcessor::dec);
  expect_two_markers(d);
}

TEST(C3d, MetreUnits) {
  auto s = two_marker_spec();
  s.units = "m";
  const C3dData d = parse_c3d(test::make_c3d(s), "m.c3d");
  EXPECT_NEAR(d.markers.at(0, 0).x(), 100.0, 1e-4);
}

std::string error_of(const std::string& bytes) {
  return test::parse_error_of([&] { parse_c3d(bytes, "bad.c3d"); });
}

TEST(C3d, BadInputNamesTheByte) {
  const std::string good = test::make_c3d(two_marker_spec());
  EXPECT_EQ(error_of(good.substr(0, 100)),
            "bad.c3d:byte 100: file ends inside the 512-byte header (needs 512 bytes at offset 0, file has 100)");
  std::string wrong = good;
  wrong[1] = 0x51;
  EXPECT_EQ(error_of(wrong), "bad.c3d:byte 1: not a C3D file (byte 1 is 0x51, expected 0x50)");
  std::string proc = good;
  proc[512 + 3] = 99;
  EXPECT_EQ(error_of(proc), "bad.c3d:byte 515: unknown processor type 99 (expected 84 Intel, 85 DEC or 86 MIPS)");
  // Cut inside the data: the reader refuses rather than inventing frames.
  const std::string cut = good.substr(0, good.size() - 512);
  EXPECT_NE(error_of(cut).find("the file holds 0 of the 5 frames its header announces"), std::string::npos)
      << error_of(cut);
}

TEST(C3d, AbsurdFrameCountIsRefusedWithoutAllocating) {
  auto s = two_marker_spec();
  std::string bytes = test::make_c3d(s);
  // TRIAL-style huge frame claims cannot be expressed here; the header's last frame can: 65535.
  bytes[8] = static_cast<char>(0xFF);
  bytes[9] = static_cast<char>(0xFF);
  // POINT:FRAMES overrides the header; zero it so the header's claim is used.
  const auto at = bytes.find("FRAMES");
  bytes[at + 6 + 2 + 2] = 0;
  bytes[at + 6 + 2 + 3] = 0;
  test::AllocationProbe probe;
  const std::string error = error_of(bytes);
  EXPECT_NE(error.find("frames its header announces"), std::string::npos) << error;
  // 65535 frames of three markers would be 3 MiB; the file holds 5 frames and the reader asks for
  // no more than they need before it refuses.
  EXPECT_LT(probe.largest(), std::size_t{1} << 16) << probe.largest() << " bytes asked for";
}

TEST(C3d, CountsAbove32767AreReadAsUnsigned) {
  // Found by fuzz_c3d: POINT:FRAMES = -19456 as an int16 word is 46080 frames, not UB.
  std::string bytes = test::make_c3d(two_marker_spec());
  const auto at = bytes.find("FRAMES") + 6 + 2 + 2;
  bytes[at] = static_cast<char>(0x00);
  bytes[at + 1] = static_cast<char>(0xB4);  // 0xB400 = -19456
  EXPECT_NE(error_of(bytes).find("of the 46080 frames its header announces"), std::string::npos) << error_of(bytes);
}

TEST(C3d, OverlappingParameterRecordsAreRefused) {
  // Records whose next offsets point into their own data made every record decode the same
  // bytes again: a crafted 64 KiB file of 3,594 such records took 10.3 s under ASan, past the
  // fuzzer's 10 s limit (the likely cause of a fuzz_c3d failure in CI).
  std::string bytes = test::make_c3d(two_marker_spec());
  const std::size_t off_at = bytes.find("FRAMES") + 6;
  bytes[off_at] = 3;  // the record's data (type, ndims, one int16) ends 6 bytes after off_at
  EXPECT_EQ(error_of(bytes), fmt::format("bad.c3d:byte {}: parameter FRAMES's next-record offset 3 points into its own "
                                         "data (which ends at byte {})",
                                         off_at, off_at + 6));
}

TEST(C3d, DimensionsBeyondTheFileAreRefusedBeforeTheirProductOverflows) {
  std::string bytes = test::make_c3d(two_marker_spec());
  const std::size_t dims_at = bytes.find("LABELS") + 6 + 2 + 2;
  bytes[dims_at] = static_cast<char>(255);
  bytes[dims_at + 1] = static_cast<char>(255);
  EXPECT_EQ(error_of(bytes), fmt::format("bad.c3d:byte {}: parameter LABELS has dimensions whose product exceeds the "
                                         "file's {} bytes",
                                         dims_at + 1, bytes.size()));
}

}  // namespace
}  // namespace mg
