// Every reader, fed damaged versions of real files, must either read them or throw ParseError:
// never crash, hang, or throw anything else. (The libFuzzer targets in tests/fuzz go further.)
#include <gtest/gtest.h>

#include <random>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/c3d.h"
#include "core/mocap/nexus_csv.h"
#include "core/sensors/accel_csv.h"
#include "tests/unit/alloc_probe.h"
#include "tests/unit/c3d_writer.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

using Reader = std::function<void(const std::string&)>;

struct Outcome {
  int ok = 0, errors = 0;
};

Outcome damage(const std::string& original, const Reader& read) {
  Outcome o;
  auto attempt = [&](const std::string& bytes) {
    try {
      read(bytes);
      ++o.ok;
    } catch (const ParseError&) {
      ++o.errors;
    }
  };
  // Truncations at 40 places, including inside the header.
  for (int i = 0; i <= 40; ++i) attempt(original.substr(0, original.size() * static_cast<std::size_t>(i) / 40));
  // Random byte corruption.
  std::mt19937 rng(1234);
  for (int n = 0; n < 40; ++n) {
    std::string b = original;
    std::uniform_int_distribution<std::size_t> pos(0, b.size() - 1);
    for (int k = 0; k < 8; ++k) b[pos(rng)] = static_cast<char>(rng());
    attempt(b);
  }
  // Binary garbage and non-UTF-8 names.
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng());
  attempt(garbage);
  attempt("");
  return o;
}

std::string shared_or(const char* rel, const std::string& fallback) {
  const auto p = test::data_file(rel);
  return std::filesystem::exists(p) ? read_file(p) : fallback;
}

TEST(HostileInput, Bvh) {
  const std::string fallback =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      " JOINT b\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 5 0\n  "
      "}\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.01\n0 0 0 0 0 0 1 2 3\n1 1 1 1 1 1 1 1 1\n";
  const Outcome o =
      damage(shared_or("cmu-bvh/131_01.bvh", fallback), [](const std::string& b) { parse_bvh(b, "x.bvh"); });
  EXPECT_GT(o.errors, 30);
}

TEST(HostileInput, AsfAndAmc) {
  MG_REQUIRE_SHARED_DATA();
  const std::string asf_text = read_file(test::data_file("hdm05/HDM_dg.asf"));
  const std::string amc_text = read_file(test::data_file("hdm05/HDM_dg_06-03_03_120.amc"));
  const AsfData asf = parse_asf(asf_text, "x.asf");
  EXPECT_GT(damage(asf_text, [](const std::string& b) { parse_asf(b, "x.asf"); }).errors, 5);
  EXPECT_GT(damage(amc_text, [&](const std::string& b) { parse_amc(b, "x.amc", asf); }).errors, 5);
}

TEST(HostileInput, C3d) {
  test::C3dSpec s;
  s.labels = {"A", "B", "C"};
  for (int f = 0; f < 50; ++f) s.frames.push_back({{1.f, 2.f, 3.f, 1.f}, {4.f, 5.f, 6.f, 1.f}, {7.f, 8.f, 9.f, -1.f}});
  const Outcome o = damage(shared_or("hdm05/HDM_dg_06-03_03_120.c3d", test::make_c3d(s)),
                           [](const std::string& b) { parse_c3d(b, "x.c3d"); });
  EXPECT_GT(o.errors, 30);
}

// The CSV readers accept a file cut at a row boundary (it is still a valid, shorter recording),
// so fewer of the damaged versions are errors than for the binary and structured formats; but
// the whole file reads, garbage and the empty file do not, and neither does a corrupted number.
TEST(HostileInput, NexusCsv) {
  MG_REQUIRE_SHARED_DATA();
  const std::string text = read_file(test::data_file("utd-mhad/a01_s1_t1.trajectories.csv"));
  const Outcome o = damage(text, [](const std::string& b) { parse_nexus_csv(b, "x.csv"); });
  EXPECT_GE(o.ok, 1);
  EXPECT_GT(o.errors, 30) << o.ok << " read";
}

TEST(HostileInput, AccelCsv) {
  MG_REQUIRE_SHARED_DATA();
  const std::string text = read_file(test::data_file("utd-mhad/a01_s1_t1.accel.csv"));
  const Outcome o = damage(text, [](const std::string& b) { parse_accel_csv(b, "x.csv"); });
  EXPECT_GE(o.ok, 1);
  EXPECT_GT(o.errors, 30) << o.ok << " read";
}

TEST(HostileInput, HugeFrameClaimsFailFastWithoutAllocating) {
  const std::string bvh =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 2147483648\n"
      "Frame Time: 0.01\n0 0 0\n";
  const std::string bvh2 =
      "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 1e300\n"
      "Frame Time: 0.01\n0 0 0\n";
  {
    // 2^31 frames of 3 channels would be 48 GiB of doubles: refused before any of it is asked for.
    test::AllocationProbe probe;
    EXPECT_THROW(parse_bvh(bvh, "x.bvh"), ParseError);
    EXPECT_THROW(parse_bvh(bvh2, "x.bvh"), ParseError);
    EXPECT_LT(probe.largest(), std::size_t{1} << 16)
        << "a 100-byte file made the reader ask for " << probe.largest() << " bytes";
  }
  const std::string neg = "HIERARCHY\nROOT a\n{\n OFFSET 0 0 0\n CHANNELS -3 Xrotation\n}\n";
  EXPECT_THROW(parse_bvh(neg, "x.bvh"), ParseError);
  // Deep nesting is refused instead of exhausting the stack.
  std::string deep = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < 100000; ++i) deep += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  EXPECT_THROW(parse_bvh(deep, "x.bvh"), ParseError);
}

}  // namespace
}  // namespace mg
