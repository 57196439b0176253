// libFuzzer target: any input must be read or refused with a ParseError; anything else
// (a crash, a sanitizer report, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/base/error.h"
#include "core/mocap/c3d.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)mg::parse_c3d(text, "fuzz.c3d");
  } catch (const mg::ParseError&) {
  }
  return 0;
}
