// libFuzzer target for motion graph files (.mggraph): any input must load or be refused with a
// ParseError naming the file, and what loads must save and reload to the same text.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/base/error.h"
#include "core/graph/graph_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mg::MotionGraph g = mg::graph_from_json(text, "fuzz.mggraph");
    const std::string saved = mg::graph_to_json(g);
    if (mg::graph_to_json(mg::graph_from_json(saved, "saved.mggraph")) != saved) std::abort();
  } catch (const mg::ParseError&) {
  }
  return 0;
}
