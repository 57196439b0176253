#include "core/math/units.h"

#include "core/base/text.h"

namespace mg {

std::optional<double> length_unit_metres(std::string_view unit) {
  const std::string u = text::to_lower(text::trim(unit));
  if (u == "mm" || u == "millimeter" || u == "millimetre" || u == "millimeters" || u == "millimetres") return 1e-3;
  if (u == "cm" || u == "centimeter" || u == "centimetre") return 1e-2;
  if (u == "m" || u == "meter" || u == "metre" || u == "meters" || u == "metres") return 1.0;
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  if (u == "ft" || u == "foot" || u == "feet") return 0.3048;
  return std::nullopt;
}

}  // namespace mg
