// The atomic writer every save goes through: exclusive temporary files, links replaced rather
// than written through, permissions kept, and nothing left behind when it fails.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "core/base/error.h"
#include "core/base/file.h"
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

}  // namespace
}  // namespace mg
