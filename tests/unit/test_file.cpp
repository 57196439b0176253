// The atomic writer every save goes through: exclusive temporary files, links replaced rather
// than written through, permissions kept, and nothing left behind when it fails.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/output_guard.h"
#include "tests/unit/support.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicWrite, ANewFileGetsTheUmasksPermissionsAndAnOldOneKeepsItsOwn) {
  const auto dir = test::scratch_dir("file_perms");
  const mode_t before = ::umask(027);
  write_file_atomic(dir / "new.txt", "one");
  ::umask(before);
  EXPECT_EQ(fs::status(dir / "new.txt").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  fs::permissions(dir / "new.txt", fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
  write_file_atomic(dir / "new.txt", "two");
  EXPECT_EQ(read_file(dir / "new.txt"), "two");
  EXPECT_EQ(fs::status(dir / "new.txt").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::others_read);
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicWrite, ALinkAtTheTargetIsReplacedAndItsTargetKept) {
  const auto dir = test::scratch_dir("file_link");
  write_file_atomic(dir / "victim.txt", "precious");
  fs::create_symlink(dir / "victim.txt", dir / "out.txt");
  write_file_atomic(dir / "out.txt", "mine");
  EXPECT_FALSE(fs::is_symlink(dir / "out.txt"));
  EXPECT_EQ(read_file(dir / "out.txt"), "mine");
  EXPECT_EQ(read_file(dir / "victim.txt"), "precious");
  // A dangling link at the old fixed temporary name is not touched either.
  fs::create_symlink(dir / "nowhere.txt", dir / "out.txt.tmp~");
  write_file_atomic(dir / "out.txt", "again");
  EXPECT_FALSE(fs::exists(dir / "nowhere.txt"));
  EXPECT_EQ(entries(dir), 3u);  // victim, out, the planted link
}

TEST(AtomicWrite, AFailedWriteNamesTheFileAndLeavesNothingBehind) {
  const auto dir = test::scratch_dir("file_fail");
  fs::create_directory(dir / "folder");
  write_file_atomic(dir / "folder" / "inside.txt", "kept");
  const std::string error = test::parse_error_of([&] { write_file_atomic(dir / "folder", "x"); });
  EXPECT_NE(error.find((dir / "folder").string()), std::string::npos) << error;
  EXPECT_NE(error.find("cannot replace the file"), std::string::npos) << error;
  EXPECT_EQ(read_file(dir / "folder" / "inside.txt"), "kept");
  EXPECT_EQ(entries(dir), 1u) << "no temporary file left";
  const std::string missing = test::parse_error_of([&] { write_file_atomic(dir / "no" / "such.txt", "x"); });
  EXPECT_NE(missing.find("cannot create a temporary file"), std::string::npos) << missing;
}

// Every format the tools read is told from its first bytes, on the shared recordings.
TEST(FileKind, EachSharedRecordingIsToldFromItsFirstBytes) {
  for (const auto& [rel, kind] : std::vector<std::pair<std::string, FileKind>>{
           {"cmu-bvh/131_02.bvh", FileKind::bvh},
           {"cmu-asf-amc/07-walk.asf", FileKind::asf},
           {"cmu-asf-amc/07_05-walk.amc", FileKind::amc},
           {"hdm05/HDM_dg.asf", FileKind::asf},
           {"hdm05/HDM_dg_06-03_03_120.amc", FileKind::amc},
           {"hdm05/HDM_dg_06-03_03_120.c3d", FileKind::c3d},
           {"gears-golf-c3d/C3D_TA_Driver.c3d", FileKind::c3d},
           {"utd-mhad/a01_s1_t1.accel.csv", FileKind::csv},
           {"utd-mhad/a01_s1_t1.trajectories.csv", FileKind::csv},
       })
    EXPECT_EQ(sniff_file_kind(test::data_file(rel)), kind)
        << rel << " read as " << describe(sniff_file_kind(test::data_file(rel)));
  const auto dir = test::scratch_dir("file_kind");
  write_file_atomic(dir / "g.mggraph", R"({"format": "motion-graph-studio.graph", "format_version": 1})");
  write_file_atomic(dir / "p.mgproj",
                    "{\n  \"database\": {\"points\": [1, 2]},\n  \"format_version\": 1,\n  \"takes\": [");
  write_file_atomic(dir / "w.json", R"({"format": "motion-graph-studio.walk", "frames": 3})");
  write_file_atomic(dir / "t.json", R"({"format": "motion-graph-studio.search-trace", "version": 1, "records": [)");
  write_file_atomic(dir / "other.json", R"([{"format_version": 1, "takes": []}])");
  write_file_atomic(dir / "m.csv", "take,action,motion\nx,y,z.bvh\n");
  write_file_atomic(dir / "empty", "");
  write_file_atomic(dir / "bin", std::string("\x01\x02\0\x03", 4));
  for (const auto& [name, kind] :
       std::vector<std::pair<std::string, FileKind>>{{"g.mggraph", FileKind::graph},
                                                     {"p.mgproj", FileKind::project},  // a prefix is enough
                                                     {"w.json", FileKind::walk},
                                                     {"t.json", FileKind::trace},
                                                     {"other.json", FileKind::json},
                                                     {"m.csv", FileKind::manifest},
                                                     {"empty", FileKind::empty},
                                                     {"bin", FileKind::binary},
                                                     {"missing", FileKind::missing}})
    EXPECT_EQ(sniff_file_kind(dir / name), kind) << name;
  EXPECT_EQ(sniff_file_kind(dir), FileKind::directory);
  EXPECT_EQ(sniff_file_kind("/dev/null"), FileKind::special);
}

TEST(OutputGuard, InputsAreComparedAsFilesAndOtherKindsAreRefused) {
  const auto dir = test::scratch_dir("output_guard");
  write_file_atomic(dir / "take.bvh", "HIERARCHY\nROOT Hips\n");
  fs::create_hard_link(dir / "take.bvh", dir / "hard.mggraph");
  fs::create_symlink(dir / "take.bvh", dir / "soft.mggraph");
  const std::vector<fs::path> inputs{dir / "take.bvh"};
  const auto refusal = [&](const std::vector<PlannedOutput>& outs) {
    try {
      check_outputs(outs, inputs);
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_TRUE(same_file(dir / "take.bvh", dir / "." / "hard.mggraph"));
  EXPECT_FALSE(same_file(dir / "take.bvh", dir / "nothing"));
  for (const char* name : {"take.bvh", "hard.mggraph", "soft.mggraph"})
    EXPECT_NE(refusal({{dir / name, "-o", FileKind::graph}}).find("input"), std::string::npos) << name;
  EXPECT_EQ(refusal({{dir / "new.mggraph", "-o", FileKind::graph}}), "");
  const std::string two =
      refusal({{dir / "a.bvh", "-o", FileKind::bvh}, {dir / "." / "a.bvh", "--walk", FileKind::walk}});
  EXPECT_NE(two.find("-o and --walk name the same file"), std::string::npos) << two;
  write_file_atomic(dir / "old.mggraph", R"({"format": "motion-graph-studio.graph"})");
  write_file_atomic(dir / "blank.mggraph", "");
  EXPECT_EQ(refusal({{dir / "old.mggraph", "-o", FileKind::graph}}), "");
  EXPECT_EQ(refusal({{dir / "blank.mggraph", "-o", FileKind::graph}}), "") << "an empty file may be replaced";
  const std::string kind = refusal({{dir / "old.mggraph", "-o", FileKind::bvh}});
  EXPECT_NE(kind.find("is a motion graph (.mggraph), not a BVH motion"), std::string::npos) << kind;
  fs::create_symlink(dir / "nowhere", dir / "dangling.bvh");
  EXPECT_NE(refusal({{dir / "dangling.bvh", "-o", FileKind::bvh}}).find("link to a file that does not exist"),
            std::string::npos);
}

TEST(OutputGuard, AFileChangedSinceItWasReadIsNotSavedOver) {
  const auto dir = test::scratch_dir("output_stamp");
  write_file_atomic(dir / "p.mgproj", "one");
  const FileStamp stamp = file_stamp(dir / "p.mgproj");
  EXPECT_NO_THROW(check_unchanged(dir / "p.mgproj", stamp, "the sync"));
  write_file_atomic(dir / "p.mgproj", "two");  // another program saves it (a new file, renamed over)
  try {
    check_unchanged(dir / "p.mgproj", stamp, "the sync");
    ADD_FAILURE() << "a changed file was not noticed";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("changed on disk"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the sync was not saved"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mg
