#include "core/sensors/accel_csv.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/limits.h"
#include "core/base/text.h"
#include "core/math/units.h"

namespace mg {
namespace {

enum class Kind { none, time, acc, gyro };

struct Column {
  Kind kind = Kind::none;
  int axis = -1;       ///< 0..2 for acc/gyro
  double scale = 1.0;  ///< to seconds, g or deg/s; 0 = acceleration unit still unknown
  std::string prefix;
};

std::vector<std::string> parts_of(std::string_view name) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : name) {
    if (c == '_' || c == ' ' || c == '-' || c == '.' || c == '(' || c == ')' || c == '[' || c == ']' || c == ':') {
      if (!cur.empty()) parts.push_back(text::to_lower(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) parts.push_back(text::to_lower(cur));
  return parts;
}

int axis_of(const std::string& p) {
  if (p == "x") return 0;
  if (p == "y") return 1;
  if (p == "z") return 2;
  return -1;
}

Column classify(std::string_view raw) {
  Column c;
  const auto parts = parts_of(raw);
  if (parts.empty()) return c;
  static const std::vector<std::string> time_words = {"time", "t", "timestamp", "seconds", "sec"};
  if (std::find(time_words.begin(), time_words.end(), parts[0]) != time_words.end() && parts.size() <= 2) {
    c.kind = Kind::time;
    if (parts.size() == 2) {
      if (parts[1] == "ms")
        c.scale = 1e-3;
      else if (parts[1] == "us")
        c.scale = 1e-6;
      else if (parts[1] == "s" || parts[1] == "sec")
        c.scale = 1.0;
      else
        c.kind = Kind::none;
    }
    return c;
  }
  // Short forms: ax/ay/az, gx/gy/gz, x/y/z.
  if (parts.size() == 1 && parts[0].size() == 2 && (parts[0][0] == 'a' || parts[0][0] == 'g') &&
      axis_of(parts[0].substr(1)) >= 0) {
    c.kind = parts[0][0] == 'a' ? Kind::acc : Kind::gyro;
    c.axis = axis_of(parts[0].substr(1));
    c.scale = c.kind == Kind::acc ? 0.0 : 1.0;
    return c;
  }
  if (parts.size() == 1 && axis_of(parts[0]) >= 0) {
    c.kind = Kind::acc;
    c.axis = axis_of(parts[0]);
    c.scale = 0.0;
    return c;
  }
  std::size_t kind_at = parts.size();
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (p == "acc" || p == "accel" || p == "acceleration" || p == "accelerometer") {
      c.kind = Kind::acc;
      kind_at = i;
      break;
    }
    if (p == "gyr" || p == "gyro" || p == "gyroscope" || p == "angvel") {
      c.kind = Kind::gyro;
      kind_at = i;
      break;
    }
  }
  if (c.kind == Kind::none) return c;
  for (std::size_t i = 0; i < kind_at; ++i) c.prefix += (i ? "_" : "") + parts[i];
  c.scale = c.kind == Kind::acc ? 0.0 : 1.0;
  for (std::size_t i = kind_at + 1; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (axis_of(p) >= 0 && c.axis < 0)
      c.axis = axis_of(p);
    else if (p == "g" || p == "dps" || p == "deg/s" || p == "degs")  // the units kept
      c.scale = 1.0;
    else if (p == "ms2" || p == "m/s2" || p == "m/s^2" || p == "mps2" || p == "ms^2")
      c.scale = 1.0 / kStandardGravity;
    else if (p == "rads" || p == "rad/s" || p == "rps")
      c.scale = 57.295779513082320877;
  }
  if (c.axis < 0) c.kind = Kind::none;
  return c;
}

struct Sensor {
  std::string prefix;
  int acc[3] = {-1, -1, -1};
  int gyro[3] = {-1, -1, -1};
};

}  // namespace

bool looks_like_accel_csv(std::string_view t) {
  text::LineReader r(t);
  std::string_view line;
  if (!r.next(line)) return false;
  for (const auto& cell : text::split_csv(line))
    if (classify(cell).kind == Kind::acc) return true;
  return false;
}

std::vector<SensorStream> parse_accel_csv(std::string_view text_in, const std::string& file,
                                          const AccelCsvOptions& options) {
  text_in = text::strip_utf8_bom(text_in);
  text::LineReader lines(text_in);
  std::string_view line;
  auto fail = [&](const std::string& msg) { throw ParseError(file, FileLocation::at_line(lines.line_number()), msg); };
  if (!lines.next(line))
    throw ParseError(file, FileLocation::at_line(1), "empty file, expected a header line naming the columns");
  const auto header = text::split_csv(line);
  std::vector<Column> cols;
  int time_col = -1;
  std::vector<Sensor> sensors;
  for (std::size_t i = 0; i < header.size(); ++i) {
    cols.push_back(classify(header[i]));
    Column& c = cols.back();
    if (c.kind == Kind::time) {
      if (time_col < 0) time_col = static_cast<int>(i);
      continue;
    }
    if (c.kind != Kind::acc && c.kind != Kind::gyro) continue;
    auto it = std::find_if(sensors.begin(), sensors.end(), [&](const Sensor& s) { return s.prefix == c.prefix; });
    if (it == sensors.end()) {
      sensors.push_back({c.prefix, {-1, -1, -1}, {-1, -1, -1}});
      it = sensors.end() - 1;
    }
    int* slot = c.kind == Kind::acc ? &it->acc[c.axis] : &it->gyro[c.axis];
    if (*slot >= 0)
      fail(fmt::format("column '{}' repeats axis {} of sensor '{}'", text::sanitize_utf8(header[i]), "xyz"[c.axis],
                       c.prefix));
    *slot = static_cast<int>(i);
  }
  std::erase_if(sensors, [](const Sensor& s) { return s.acc[0] < 0 && s.acc[1] < 0 && s.acc[2] < 0; });
  if (sensors.empty()) fail("no acceleration columns found (expected names such as acc_x, acc_y, acc_z)");
  for (const Sensor& s : sensors) {
    for (int a = 0; a < 3; ++a)
      if (s.acc[a] < 0) fail(fmt::format("sensor '{}' has no acceleration column for axis {}", s.prefix, "xyz"[a]));
  }
  if (time_col < 0 && !options.rate_hz)
    fail("no time column (expected 'time_s', 'time' or 'timestamp'); give the sample rate instead");
  if (options.rate_hz && !(*options.rate_hz >= kMinCaptureRateHz && *options.rate_hz <= kMaxCaptureRateHz))
    throw InvalidArgument(fmt::format("sensor rate {} Hz is not plausible (expected {} to {} Hz)", *options.rate_hz,
                                      kMinCaptureRateHz, kMaxCaptureRateHz));

  std::vector<SensorStream> out(sensors.size());
  for (std::size_t s = 0; s < sensors.size(); ++s) {
    out[s].name = sensors[s].prefix.empty() ? std::filesystem::path(file).stem().string() : sensors[s].prefix;
    out[s].site = options.site.empty() ? sensors[s].prefix : options.site;
  }
  std::vector<double> values(header.size());
  std::int64_t n = 0;
  while (lines.next(line)) {
    if (text::trim(line).empty()) continue;
    const auto cells = text::split_csv(line);
    if (cells.size() != header.size())
      fail(fmt::format("row has {} cells, the header names {} columns", cells.size(), header.size()));
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cols[i].kind == Kind::none) continue;
      const auto v = text::to_double(cells[i]);
      if (!v)
        fail(fmt::format("column '{}': expected a number, found '{}'", text::sanitize_utf8(header[i]),
                         text::sanitize_utf8(std::string_view(cells[i]).substr(0, 40))));
      values[i] = *v;
    }
    double t =
        time_col >= 0 ? values[ix(time_col)] * cols[ix(time_col)].scale : static_cast<double>(n) / *options.rate_hz;
    if (!out[0].times_s.empty() && !(t > out[0].times_s.back()))
      fail(fmt::format("sample time {} s does not increase (previous {} s)", t, out[0].times_s.back()));
    // Resampling fills every gap at the database rate: what the file holds bounds what it costs.
    if (!out[0].times_s.empty() && t - out[0].times_s.back() > kMaxSensorGapSeconds)
      fail(
          fmt::format("{:.6g} s without a sample since the previous row (at most {} s); is this two recordings in "
                      "one file? split it",
                      t - out[0].times_s.back(), kMaxSensorGapSeconds));
    if (!out[0].times_s.empty() && t - out[0].times_s.front() > kMaxRecordingSeconds)
      fail(fmt::format("the recording runs past {} s (a take's sensor stream is far shorter); split the file",
                       kMaxRecordingSeconds));
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      SensorStream& st = out[s];
      st.times_s.push_back(t);
      Eigen::Vector3d a, g;
      bool has_gyro = true;
      for (int k = 0; k < 3; ++k) {
        const auto ai = static_cast<std::size_t>(sensors[s].acc[k]);
        a[k] = values[ai] * (cols[ai].scale == 0 ? 1.0 : cols[ai].scale);
        if (sensors[s].gyro[k] < 0) {
          has_gyro = false;
        } else {
          const auto gi = static_cast<std::size_t>(sensors[s].gyro[k]);
          g[k] = values[gi] * cols[gi].scale;
        }
      }
      st.acc_g.push_back(a);
      if (has_gyro) st.gyro_dps.push_back(g);
    }
    ++n;
  }
  if (n == 0) fail("no samples after the header");
  for (std::size_t s = 0; s < sensors.size(); ++s) {
    SensorStream& st = out[s];
    // Unit detection for columns that did not say: a worn sensor's median magnitude is near 1 g.
    if (cols[ix(sensors[s].acc[0])].scale == 0) {
      std::vector<double> mags;
      mags.reserve(st.acc_g.size());
      for (const auto& a : st.acc_g) mags.push_back(a.norm());
      std::nth_element(mags.begin(), mags.begin() + static_cast<std::ptrdiff_t>(mags.size() / 2), mags.end());
      if (mags[mags.size() / 2] > 4.0)
        for (auto& a : st.acc_g) a /= kStandardGravity;
    }
    if (time_col < 0) {
      st.rate_hz = *options.rate_hz;
      st.regular = true;
    } else {
      classify_sample_times(st);
    }
  }
  return out;
}

std::vector<SensorStream> read_accel_csv(const std::filesystem::path& path, const AccelCsvOptions& options) {
  return parse_file(path, [&](const std::string& text) { return parse_accel_csv(text, path.string(), options); });
}

}  // namespace mg
