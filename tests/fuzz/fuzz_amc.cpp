// libFuzzer target for AMC motion: every input is read against a fixed Acclaim skeleton
// (fuzz_skeleton.h) and, when MG_FUZZ_ASF names one (the test sets it to HDM05's), against a
// real one, so that the seeds cut from real takes parse and mutations reach the dof paths.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "core/base/error.h"
#include "core/mocap/asf_amc.h"
#include "tests/fuzz/fuzz_skeleton.h"

namespace {
const mg::AsfData& skeleton() {
  static const mg::AsfData asf = mg::parse_asf(mg::fuzz::kAsf, "fuzz.asf");
  return asf;
}
const std::optional<mg::AsfData>& real_skeleton() {
  static const std::optional<mg::AsfData> asf = []() -> std::optional<mg::AsfData> {
    const char* path = std::getenv("MG_FUZZ_ASF");
    if (!path || !*path) return std::nullopt;
    return mg::read_asf(path);
  }();
  return asf;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)mg::parse_amc(text, "fuzz.amc", skeleton());
  } catch (const mg::ParseError&) {
  }
  if (real_skeleton()) try {
      (void)mg::parse_amc(text, "fuzz.amc", *real_skeleton());
    } catch (const mg::ParseError&) {
    }
  return 0;
}
