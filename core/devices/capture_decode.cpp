#include "core/devices/capture_decode.h"

#include <algorithm>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/devices/motion_decoder.h"

namespace mg {

DecodedCapture decode_capture(const HidCapture& capture, const std::string& file) {
  if (capture.vendor_id == 0 && capture.product_id == 0)
    throw InvalidArgument(fmt::format(
        "{}: names no controller (no '# hid: VID PID BUS' line and no hid-recorder 'I:' line), so no driver can "
        "be chosen",
        file));
  const auto kind = controller_kind(capture.vendor_id, capture.product_id);
  if (!kind)
    throw InvalidArgument(fmt::format(
        "{}: vendor {:04x} product {:04x} is not a supported controller (Wii Remote, Joy-Con, Pro Controller, "
        "DualShock 4, DualSense)",
        file, capture.vendor_id, capture.product_id));
  DecodedCapture out;
  out.kind = *kind;
  out.vendor_id = capture.vendor_id;
  out.product_id = capture.product_id;
  out.bus = capture.bus;
  auto decoder = make_decoder(*kind, capture.bus);
  calibrate_from_capture(*decoder, capture);
  out.calibrated = decoder->calibrated();
  out.calibration_problem = decoder->calibration_problem();
  out.has_gyro = decoder->has_gyro();

  const auto entry = [](const HidReport& r) {
    DecodedReport d;
    d.line = r.line;
    d.section = r.section;
    d.id = r.bytes.front();
    d.time_s = r.time_s;
    return d;
  };
  for (const auto* block : {&capture.feature, &capture.calibration})
    for (const HidReport& r : *block) out.reports.push_back(entry(r));
  for (const HidReport& r : capture.input) {
    DecodedReport d = entry(r);
    d.samples = decoder->decode(r.bytes, r.time_s.value_or(0));
    out.reports.push_back(std::move(d));
  }
  std::stable_sort(out.reports.begin(), out.reports.end(),
                   [](const DecodedReport& a, const DecodedReport& b) { return a.line < b.line; });
  out.crc_failures = decoder->crc_failures();
  return out;
}

}  // namespace mg
