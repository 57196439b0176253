#pragma once
// Accelerometer CSV files: a header line naming the columns, then one row per sample.
//
// Columns are found by name (case-insensitive, split at '_', ' ', '-', '.', '(' and ')'):
// - time: "time", "t", "timestamp", "seconds" with an optional unit "s", "ms" or "us";
// - acceleration: a part "acc"/"accel"/"acceleration" (or a column named "ax"/"ay"/"az" or
//   just "x"/"y"/"z") and an axis part x/y/z; unit part "g" or "ms2"/"m/s2"/"m/s^2";
// - angular rate: a part "gyr"/"gyro" (or "gx"/"gy"/"gz") and an axis; unit "dps" or "rads".
// Whatever precedes the "acc"/"gyro" part is the sensor's prefix: "left_wrist_acc_x" and
// "right_wrist_acc_x" are two sensors of one file. Acceleration without a unit is taken as g
// unless its median magnitude exceeds 4, when it is m/s^2 (a worn sensor's median is near 1 g).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/sensors/sensor_stream.h"

namespace mg {

struct AccelCsvOptions {
  std::optional<double> rate_hz;  ///< required when the file has no time column
  std::string site;               ///< stored on every stream
};

/// Throws ParseError. Returns one stream per sensor prefix, in column order.
std::vector<SensorStream> parse_accel_csv(std::string_view text, const std::string& file,
                                          const AccelCsvOptions& options = {});
std::vector<SensorStream> read_accel_csv(const std::filesystem::path& path, const AccelCsvOptions& options = {});
/// True when the first line names at least one acceleration column.
bool looks_like_accel_csv(std::string_view text);

}  // namespace mg
