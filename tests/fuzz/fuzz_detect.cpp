// libFuzzer target for format detection: the first byte picks the file name's extension, the
// rest is the head of the file. Detection must never crash, read past the head or throw, and
// must name a format (or unknown) whatever the bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/database/import.h"
#include "tests/fuzz/fuzz_detect_names.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto& names = mg::fuzz::kDetectNames;
  const char* name = names[data[0] % names.size()];
  const std::string_view head(reinterpret_cast<const char*>(data + 1), size - 1);
  const mg::FileFormat f = mg::detect_format(name, head);
  if (mg::format_name(f).empty()) std::abort();
  return 0;
}
