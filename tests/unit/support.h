#pragma once
// Helpers shared by the tests: where the real recordings are, and skipping without them.
#include <filesystem>
#include <string>
#include <unistd.h>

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

}  // namespace mg::test

/// Skips the test when ../shared/data is absent (it is always present in CI).
#define MG_REQUIRE_SHARED_DATA()                                                                \
  do {                                                                                          \
    if (!std::filesystem::exists(::mg::test::shared_data() / "README.md"))                      \
      GTEST_SKIP() << "../shared/data not found at " << ::mg::test::shared_data()             \
                   << ": tests on real recordings skipped";                                     \
  } while (0)
