#pragma once
// C3D (www.c3d.org) marker files. Hand-written because Debian ships no C3D library; the reader
// needs bounded memory and byte offsets in its errors. Reads Intel, DEC (VAX floats) and MIPS
// (big-endian) files, float and integer storage; marker samples with a negative residual are
// gaps. Points are converted to metres (POINT:UNITS) and to Y up: the up axis is the file's
// POINT:Y_SCREEN (default +Z) unless the markers clearly disagree (see up_axis_from_data).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/mocap/marker_set.h"

namespace mg {

enum class C3dProcessor : std::uint8_t { intel = 84, dec = 85, mips = 86 };

/// One parameter of the parameter section, decoded as numbers or strings.
struct C3dParameter {
  int type = 0;  ///< -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  std::vector<double> numbers;       ///< for numeric types, all values in storage order
  std::vector<std::string> strings;  ///< for char type: one string per column (trailing blanks removed)
};

struct C3dData {
  MarkerSet markers;
  C3dProcessor processor = C3dProcessor::intel;
  bool float_storage = true;
  double point_scale = 1.0;
  std::string point_units = "mm";
  std::string up_axis = "+Z";      ///< the source axis that was turned to +Y
  bool up_axis_from_data = false;  ///< POINT:Y_SCREEN was overruled by the marker cloud's shape
  int analog_channels = 0;
  double analog_rate_hz = 0.0;
  std::map<std::string, C3dParameter> parameters;  ///< key "GROUP:NAME", upper case
};

C3dData parse_c3d(std::string_view bytes, const std::string& file);
C3dData read_c3d(const std::filesystem::path& path);

}  // namespace mg
