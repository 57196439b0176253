// libFuzzer target for AMC motion against a fixed Acclaim skeleton (a root and a chain with
// one, two and three rotation dofs and a translation dof), so that mutations reach every dof path.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/base/error.h"
#include "core/mocap/asf_amc.h"

namespace {
const char* kAsf =
    ":version 1.10\n:name fuzz\n:units\n  mass 1.0\n  length 0.45\n  angle deg\n:root\n   order TX TY TZ RX RY RZ\n"
    "   axis XYZ\n   position 0 0 0\n   orientation 0 0 0\n:bonedata\n"
    "  begin\n     id 1\n     name lowerback\n     direction 0 1 0\n     length 2\n     axis 0 0 0 XYZ\n    dof rx ry rz\n  end\n"
    "  begin\n     id 2\n     name lhumerus\n     direction 1 0 0\n     length 5\n     axis 180 -30 -90 XYZ\n    dof rx rz\n  end\n"
    "  begin\n     id 3\n     name lradius\n     direction 1 0 0\n     length 4\n     axis 0 0 90 XYZ\n    dof rx tx l\n  end\n"
    ":hierarchy\n  begin\n    root lowerback\n    lowerback lhumerus\n    lhumerus lradius\n  end\n";
const mg::AsfData& skeleton() {
  static const mg::AsfData asf = mg::parse_asf(kAsf, "fuzz.asf");
  return asf;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)mg::parse_amc(text, "fuzz.amc", skeleton());
  } catch (const mg::ParseError&) {
  }
  return 0;
}
