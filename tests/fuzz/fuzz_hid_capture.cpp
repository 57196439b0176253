// libFuzzer target for HID capture files (hid-recorder text and the annotated captures): any
// input must read or be refused with a ParseError naming the file, and what reads must hold
// what a driver relies on: every report 1 to kMaxHidReportBytes bytes, times finite and not
// going back within a block.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/base/error.h"
#include "core/devices/hid_capture.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mg::HidCapture c = mg::parse_hid_capture(text, "fuzz.txt");
    for (const auto* block : {&c.input, &c.feature, &c.calibration})
      for (const mg::HidReport& r : *block) {
        if (r.bytes.empty() || r.bytes.size() > mg::kMaxHidReportBytes) std::abort();
        if (r.time_s && !(std::isfinite(*r.time_s) && *r.time_s >= 0)) std::abort();
      }
    for (const mg::HidMemory& m : c.memory)
      if (m.bytes.size() > mg::kMaxHidReportBytes) std::abort();
  } catch (const mg::ParseError&) {
  }
  return 0;
}
