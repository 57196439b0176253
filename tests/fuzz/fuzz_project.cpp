// libFuzzer target for project files (.mgproj): any input must load or be refused with a
// ParseError naming the file; anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/base/error.h"
#include "core/database/project.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)mg::project_from_json(text, "fuzz.mgproj", "/nonexistent");
  } catch (const mg::ParseError&) {
  }
  return 0;
}
