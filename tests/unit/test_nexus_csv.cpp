#include <gtest/gtest.h>

#include <fstream>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/text.h"
#include "core/mocap/nexus_csv.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

TEST(NexusCsv, UtdMhadTrajectories) {
  MG_REQUIRE_SHARED_DATA();
  const auto path = test::data_file("utd-mhad/a01_s1_t1.trajectories.csv");
  const NexusData d = read_nexus_csv(path);
  ASSERT_TRUE(d.has_trajectories);
  // Independent count: data rows are the lines after the 5 header lines.
  std::ifstream in(path);
  std::string line;
  int lines = 0;
  std::string first_row;
  while (std::getline(in, line)) {
    if (++lines == 6) first_row = line;
  }
  EXPECT_EQ(d.markers.frames, lines - 5);
  EXPECT_EQ(d.markers.markers(), 20);
  EXPECT_DOUBLE_EQ(d.markers.rate_hz, 15.0);
  EXPECT_EQ(d.markers.first_frame, 1);
  EXPECT_EQ(d.markers.names[0], "UTD:head");
  EXPECT_EQ(d.markers.find("right_wrist"), 10);
  // First row, head: Z-up mm (-45.76, -2830.19, 483.99) -> Y-up m (x, z, -y).
  const auto cells = text::split_csv(first_row);
  const double x = *text::to_double(cells[2]), y = *text::to_double(cells[3]), z = *text::to_double(cells[4]);
  EXPECT_NEAR(d.markers.at(0, 0).x(), x / 1000, 1e-12);
  EXPECT_NEAR(d.markers.at(0, 0).y(), z / 1000, 1e-12);
  EXPECT_NEAR(d.markers.at(0, 0).z(), -y / 1000, 1e-12);
  // Head above the hip centre.
  EXPECT_GT(d.markers.at(0, 0).y(), d.markers.at(0, d.markers.find("hip_center")).y() + 0.3);
}

const char* kTwoSections =
    "Devices\n1000\n,,Force Plate 1,,\nFrame,Sub Frame,Fx,Fy,Fz\n,,N,N,N\n1,0,1.5,2,3\n1,1,,5,6\n\n"
    "Trajectories\n100\n,,Bob:LASI,,,Bob:RASI,,\nFrame,Sub Frame,X,Y,Z,X,Y,Z\n,,mm,mm,mm,mm,mm,mm\n"
    "7,0,1,2,3,4,5,6\n8,0,,,,4,5,6\n9,0,1,2,3,4,5,6\n";

TEST(NexusCsv, DevicesAndTrajectoriesWithGaps) {
  const NexusData d = parse_nexus_csv(kTwoSections, "t.csv");
  ASSERT_EQ(d.devices.size(), 1u);
  EXPECT_DOUBLE_EQ(d.devices[0].rate_hz, 1000.0);
  EXPECT_EQ(d.devices[0].channels,
            (std::vector<std::string>{"Force Plate 1 - Fx", "Force Plate 1 - Fy", "Force Plate 1 - Fz"}));
  ASSERT_EQ(d.devices[0].samples.size(), 2u);
  EXPECT_TRUE(std::isnan(d.devices[0].samples[1][0]));
  ASSERT_TRUE(d.has_trajectories);
  EXPECT_EQ(d.markers.frames, 3);
  EXPECT_EQ(d.markers.first_frame, 7);
  EXPECT_EQ(d.markers.names[1], "Bob:RASI");
  EXPECT_FALSE(d.markers.valid(1, 0));
  EXPECT_TRUE(d.markers.valid(1, 1));
  EXPECT_NEAR(d.markers.at(2, 1).y(), 0.006, 1e-12);
}

TEST(NexusCsv, ErrorsNameTheLine) {
  auto err = [](const std::string& t) { return test::parse_error_of([&] { parse_nexus_csv(t, "n.csv"); }); };
  EXPECT_EQ(err("Trajectories\nfast\n"), "n.csv:line 2: expected the sampling rate in Hz (1 to 10000)");
  EXPECT_EQ(err("Trajectories\n100\n,,A,,\nFrame,Sub Frame,X,Y\n,,mm,mm\n"),
            "n.csv:line 4: expected X,Y,Z triples after 'Frame,Sub Frame', found 2 columns");
  EXPECT_EQ(err("Trajectories\n100\n,,A,,\nFrame,Sub Frame,X,Y,Z\n,,mm,mm,mm\n1,0,1,two,3\n"),
            "n.csv:line 6: column 4: expected a number or an empty cell, found 'two'");
  EXPECT_EQ(err("Trajectories\n100\n,,A,,\nFrame,Sub Frame,X,Y,Z\n,,furlong,mm,mm\n"),
            "n.csv:line 5: unknown length unit 'furlong' in the units line");
  EXPECT_EQ(err(""), "n.csv:line 1: empty file, expected a 'Trajectories' or 'Devices' section");
}

}  // namespace
}  // namespace mg
