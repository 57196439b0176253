#pragma once
// Helpers shared by the tests: where the real recordings are, and skipping without them.
#include <unistd.h>
#include <clocale>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/base/error.h"

namespace mg::test {

inline std::filesystem::path shared_data() { return MG_SHARED_DATA_DIR; }

inline std::filesystem::path data_file(const std::string& rel) { return shared_data() / rel; }

/// The message of the ParseError that `parse` throws, or "no error".
template <typename Parse>
std::string parse_error_of(Parse&& parse) {
  try {
    parse();
  } catch (const ::mg::ParseError& e) {
    return e.what();
  }
  return "no error";
}

/// A scratch folder for one test, emptied first. Unique per test case and process, since CTest
/// runs cases of one executable in parallel.
inline std::filesystem::path scratch_dir(const std::string& name) {
  std::string id = name;
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info())
    id += std::string("_") + info->test_suite_name() + "_" + info->name();
  for (char& c : id) c = (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  auto d = std::filesystem::temp_directory_path() / ("mg_test_" + id + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

/// A manifest of the first `rows` UTD-MHAD trials, written in `dir` with absolute paths.
inline std::filesystem::path small_utd_manifest(const std::filesystem::path& dir, int rows) {
  const auto data = data_file("utd-mhad");
  std::ifstream in(data / "manifest.csv");
  std::string line, out;
  std::getline(in, line);
  out = line + "\n";
  for (int i = 0; i < rows && std::getline(in, line); ++i) {
    std::vector<std::string> c;  // take,action,motion,sensor,...
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    c[2] = (data / c[2]).string();
    c[3] = (data / c[3]).string();
    for (std::size_t k = 0; k < c.size(); ++k) out += (k ? "," : "") + c[k];
    out += "\n";
  }
  std::ofstream(dir / "manifest.csv") << out;
  return dir / "manifest.csv";
}

/// Switches the process's numeric locale to German (decimal comma), as QApplication does for a
/// user whose desktop is German, and back when it goes. The locale is compiled with localedef
/// (Debian's `locales` package, in packaging/debian-packages.txt) into a scratch folder when the
/// system has none, so the test needs no setup of the machine.
class GermanNumericLocale {
 public:
  GermanNumericLocale() {
    const char* now = std::setlocale(LC_NUMERIC, nullptr);
    previous_ = now ? now : "C";
    if (std::setlocale(LC_NUMERIC, "de_DE.UTF-8")) return;
    // Compiled once per machine (a second or so) into a folder the test processes share: made
    // under a name of its own, then renamed into place, so that parallel tests never see half.
    const auto dir = std::filesystem::temp_directory_path() / "mg_test_locale";
    if (!std::filesystem::exists(dir / "de_DE.UTF-8" / "LC_NUMERIC")) {
      const auto mine = std::filesystem::temp_directory_path() / ("mg_test_locale_" + std::to_string(::getpid()));
      std::filesystem::create_directories(mine);
      const std::string cmd = "localedef -i de_DE -f UTF-8 '" + (mine / "de_DE.UTF-8").string() + "' > /dev/null 2>&1";
      (void)std::system(cmd.c_str());  // exit status 1 for warnings; what counts is the file
      std::error_code ec;
      if (std::filesystem::exists(mine / "de_DE.UTF-8" / "LC_NUMERIC")) std::filesystem::rename(mine, dir, ec);
      std::filesystem::remove_all(mine, ec);
    }
    ::setenv("LOCPATH", dir.c_str(), 1);
    std::setlocale(LC_NUMERIC, "de_DE.UTF-8");
  }
  ~GermanNumericLocale() { std::setlocale(LC_NUMERIC, previous_.c_str()); }
  GermanNumericLocale(const GermanNumericLocale&) = delete;
  GermanNumericLocale& operator=(const GermanNumericLocale&) = delete;
  /// The decimal point is now ',' (false: no German locale could be had).
  bool active() const { return std::localeconv()->decimal_point[0] == ','; }

 private:
  std::string previous_;
};

}  // namespace mg::test

/// Skips the test when ../shared/data is absent (it is always present in CI).
#define MG_REQUIRE_SHARED_DATA()                                                  \
  do {                                                                            \
    if (!std::filesystem::exists(::mg::test::shared_data() / "README.md"))        \
      GTEST_SKIP() << "../shared/data not found at " << ::mg::test::shared_data() \
                   << ": tests on real recordings skipped";                       \
  } while (0)
