// libFuzzer target for the Wii Remote's report parsers: any bytes must decode or be declined,
// never read past the report; what decodes must be in range (10-bit counts, at most 16 data
// bytes in a read reply, a calibration whose one-g points lie above zero).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "core/devices/wiimote.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  namespace w = mg::wiimote;
  if (const auto core = w::parse_core(bytes); core && core->accel)
    if (core->accel->x > 1023 || core->accel->y > 1023 || core->accel->z > 1023) std::abort();
  if (const auto s = w::parse_status(bytes); s && s->leds > 15) std::abort();
  if (const auto r = w::parse_read_reply(bytes); r && r->data.size() > 16) std::abort();
  if (const auto c = w::parse_calibration(bytes))
    if (c->one_g.x <= c->zero.x || c->one_g.y <= c->zero.y || c->one_g.z <= c->zero.z) std::abort();
  return 0;
}
