#include "core/mocap/c3d.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/limits.h"
#include "core/base/text.h"
#include "core/math/units.h"

namespace mg {
namespace {

constexpr std::size_t kBlock = 512;

class Bytes {
 public:
  Bytes(std::string_view data, const std::string& file, C3dProcessor proc)
      : d_(reinterpret_cast<const unsigned char*>(data.data())), n_(data.size()), file_(file), proc_(proc) {}

  [[noreturn]] void fail(std::size_t at, const std::string& msg) const {
    throw ParseError(file_, FileLocation::at_byte(static_cast<std::int64_t>(at)), msg);
  }
  void need(std::size_t at, std::size_t len, const char* what) const {
    if (at > n_ || len > n_ - at)
      fail(n_, fmt::format("file ends inside {} (needs {} bytes at offset {}, file has {})", what, len, at, n_));
  }
  std::uint8_t u8(std::size_t at) const {
    need(at, 1, "a byte");
    return d_[at];
  }
  /// A signed byte (two's complement), as an int.
  int i8(std::size_t at) const {
    const int v = u8(at);
    return v < 128 ? v : v - 256;
  }
  std::uint16_t u16(std::size_t at) const {
    need(at, 2, "a 16-bit word");
    return proc_ == C3dProcessor::mips ? static_cast<std::uint16_t>(d_[at] << 8 | d_[at + 1])
                                       : static_cast<std::uint16_t>(d_[at + 1] << 8 | d_[at]);
  }
  std::int16_t i16(std::size_t at) const { return static_cast<std::int16_t>(u16(at)); }
  float f32(std::size_t at) const {
    need(at, 4, "a float");
    unsigned char b[4] = {0, 0, 0, 0};
    switch (proc_) {
      case C3dProcessor::intel:
        std::memcpy(b, d_ + at, 4);
        break;
      case C3dProcessor::mips:
        b[0] = d_[at + 3];
        b[1] = d_[at + 2];
        b[2] = d_[at + 1];
        b[3] = d_[at];
        break;
      case C3dProcessor::dec:
        // VAX F-float: 16-bit words swapped relative to IEEE, exponent bias 2 higher.
        b[0] = d_[at + 2];
        b[1] = d_[at + 3];
        b[2] = d_[at];
        b[3] = d_[at + 1];
        break;
    }
    float f;
    std::memcpy(&f, b, 4);
    if (proc_ == C3dProcessor::dec) f = (b[3] & 0x7F) == 0 && (b[2] & 0x80) == 0 ? 0.0f : f / 4.0f;
    return f;
  }
  std::string_view str(std::size_t at, std::size_t len) const {
    need(at, len, "a string");
    return {reinterpret_cast<const char*>(d_ + at), len};
  }
  std::size_t size() const { return n_; }

 private:
  const unsigned char* d_;
  std::size_t n_;
  const std::string& file_;
  C3dProcessor proc_;
};

std::string upper(std::string_view s) {
  std::string o(s);
  for (char& c : o) c = (c >= 'a' && c <= 'z') ? static_cast<char>(c - 'a' + 'A') : c;
  return o;
}

std::string rtrim(std::string_view s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.remove_suffix(1);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  return text::sanitize_utf8(s);
}

void read_parameters(const Bytes& b, std::size_t start, std::size_t end, C3dData& out) {
  std::map<int, std::string> groups;
  struct Pending {
    int group;
    std::string name;
    C3dParameter param;
  };
  std::vector<Pending> params;
  std::size_t pos = start + 4;
  for (int guard = 0; guard < 100000 && pos + 2 <= end; ++guard) {
    const int nlen = std::abs(b.i8(pos));
    const int id = b.i8(pos + 1);
    if (nlen == 0) break;
    const std::string name = upper(rtrim(b.str(pos + 2, static_cast<std::size_t>(nlen))));
    const std::size_t off_at = pos + 2 + static_cast<std::size_t>(nlen);
    const std::uint16_t next = b.u16(off_at);
    std::size_t p = off_at + 2;
    if (id < 0) {
      groups[-id] = name;
    } else if (id > 0) {
      C3dParameter prm;
      prm.type = b.i8(p);
      const int ndims = b.u8(p + 1);
      p += 2;
      if (prm.type != -1 && prm.type != 1 && prm.type != 2 && prm.type != 4)
        b.fail(p - 2, fmt::format("parameter {} has data type {} (expected -1, 1, 2 or 4)", name, prm.type));
      // The element count is the product of up to 255 dimensions of up to 255 each: it is
      // checked against the bytes the file holds as it grows, so that it cannot overflow.
      const std::size_t elem = static_cast<std::size_t>(std::abs(prm.type));
      std::size_t count = 1;
      for (int k = 0; k < ndims; ++k) {
        prm.dims.push_back(b.u8(p + static_cast<std::size_t>(k)));
        count *= static_cast<std::size_t>(prm.dims.back());
        if (count * elem > b.size())
          b.fail(p + static_cast<std::size_t>(k),
                 fmt::format("parameter {} has dimensions whose product exceeds the file's {} bytes", name, b.size()));
      }
      p += static_cast<std::size_t>(ndims);
      b.need(p, count * elem, "parameter data");
      // Records follow one another: a next-record offset that points into this record's data
      // would let one stretch of bytes be decoded again by every record that overlaps it (a
      // 64 KiB file could then cost gigabytes and minutes).
      const std::size_t data_end = p + count * elem;
      if (next != 0 && off_at + next < data_end)
        b.fail(off_at,
               fmt::format("parameter {}'s next-record offset {} points into its own data (which ends at byte {})",
                           name, next, data_end));
      if (prm.type == -1) {
        const std::size_t len = prm.dims.empty() ? 1 : static_cast<std::size_t>(prm.dims[0]);
        const std::size_t cols = len == 0 ? 0 : count / len;
        for (std::size_t c = 0; c < cols; ++c) prm.strings.push_back(rtrim(b.str(p + c * len, len)));
      } else {
        prm.numbers.reserve(count);
        for (std::size_t k = 0; k < count; ++k) {
          const std::size_t at = p + k * elem;
          prm.numbers.push_back(prm.type == 1 ? b.u8(at) : prm.type == 2 ? b.i16(at) : b.f32(at));
        }
      }
      params.push_back({id, name, std::move(prm)});
    }
    if (next == 0) break;
    const std::size_t np = off_at + next;
    if (np <= pos) b.fail(off_at, "parameter offset points backwards");
    pos = np;
  }
  for (auto& p : params) {
    const auto g = groups.find(p.group);
    const std::string key = (g != groups.end() ? g->second : fmt::format("GROUP{}", p.group)) + ":" + p.name;
    out.parameters[key] = std::move(p.param);
  }
}

// Mean over frames of the extent of the marker cloud along each axis, from the 10th to the 90th
// percentile so that a few far markers (a reference marker on the floor, a club) do not count.
Eigen::Vector3d mean_extent(const MarkerSet& ms) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  const int step = std::max(1, ms.frames / 200);
  std::vector<double> v[3];
  for (int f = 0; f < ms.frames; f += step) {
    for (auto& a : v) a.clear();
    for (int m = 0; m < ms.markers(); ++m) {
      if (!ms.valid(f, m)) continue;
      for (int k = 0; k < 3; ++k) v[k].push_back(ms.at(f, m)[k]);
    }
    if (v[0].size() < 5) continue;
    for (int k = 0; k < 3; ++k) {
      std::sort(v[k].begin(), v[k].end());
      const std::size_t lo = v[k].size() / 10, hi = v[k].size() - 1 - v[k].size() / 10;
      sum[k] += v[k][hi] - v[k][lo];
    }
    ++n;
  }
  return n > 0 ? Eigen::Vector3d(sum / n) : Eigen::Vector3d::Zero();
}

// The file's up axis, unless the markers say clearly otherwise: a standing or moving person is
// taller than wide, so along the true vertical the cloud's extent is the largest. Some exports
// (the GEARS golf files) declare +Z but store Y up.
std::string choose_up_axis(const MarkerSet& ms, const std::string& declared, bool& from_data) {
  from_data = false;
  const Eigen::Vector3d e = mean_extent(ms);
  int best = 0;
  e.maxCoeff(&best);
  const int decl = declared[1] - 'X';
  if (e[best] > 0 && e[decl] < 0.6 * e[best]) {
    from_data = true;
    return std::string("+") + static_cast<char>('X' + best);
  }
  return declared;
}

Eigen::Vector3d to_y_up(const Eigen::Vector3d& p, const std::string& up) {
  if (up == "+Z") return z_up_to_y_up(p);
  if (up == "-Z") return {p.x(), -p.z(), p.y()};
  if (up == "-Y") return {p.x(), -p.y(), -p.z()};
  if (up == "+X") return {-p.y(), p.x(), p.z()};
  if (up == "-X") return {p.y(), -p.x(), p.z()};
  return p;  // +Y
}

const C3dParameter* find(const C3dData& d, const char* key) {
  const auto it = d.parameters.find(key);
  return it == d.parameters.end() ? nullptr : &it->second;
}
// A count stored in a 16-bit parameter: C3D writers store counts above 32767 in int16 words,
// so a negative value is read back as unsigned. Anything that is no 16-bit whole number
// (a float parameter with a huge value, say) is not a count: nullopt.
std::optional<std::uint16_t> as_u16(std::optional<double> v) {
  if (!v || !std::isfinite(*v) || *v < -32768.0 || *v > 65535.0 || *v != std::floor(*v)) return std::nullopt;
  const double u = *v < 0 ? *v + 65536.0 : *v;
  return static_cast<std::uint16_t>(u);
}

std::optional<double> number(const C3dData& d, const char* key) {
  const C3dParameter* p = find(d, key);
  if (!p || p->numbers.empty()) return std::nullopt;
  return p->numbers[0];
}
std::optional<std::string> string(const C3dData& d, const char* key) {
  const C3dParameter* p = find(d, key);
  if (!p || p->strings.empty()) return std::nullopt;
  return p->strings[0];
}

}  // namespace

C3dData parse_c3d(std::string_view data, const std::string& file) {
  C3dData out;
  const Bytes raw(data, file, C3dProcessor::intel);
  raw.need(0, kBlock, "the 512-byte header");
  if (raw.u8(1) != 0x50) raw.fail(1, fmt::format("not a C3D file (byte 1 is 0x{:02x}, expected 0x50)", raw.u8(1)));
  const std::size_t param_block = raw.u8(0);
  if (param_block < 2)
    raw.fail(0, fmt::format("parameter section starts in block {} (expected 2 or later)", param_block));
  const std::size_t pstart = (param_block - 1) * kBlock;
  raw.need(pstart, 4, "the parameter section header");
  const int proc = raw.u8(pstart + 3);
  if (proc != 84 && proc != 85 && proc != 86)
    raw.fail(pstart + 3, fmt::format("unknown processor type {} (expected 84 Intel, 85 DEC or 86 MIPS)", proc));
  out.processor = static_cast<C3dProcessor>(proc);
  const Bytes b(data, file, out.processor);
  const std::size_t pblocks = b.u8(pstart + 2);
  const std::size_t pend = std::min(b.size(), pstart + std::max<std::size_t>(pblocks, 1) * kBlock);
  read_parameters(b, pstart, pend, out);

  // Header words (1-based word n is at byte 2*(n-1)); parameters override where present.
  std::size_t points = b.u16(2);
  std::size_t analog_per_frame = b.u16(4);
  std::int64_t first = b.u16(6);
  std::int64_t last = b.u16(8);
  double scale = b.f32(12);
  std::size_t data_block = b.u16(16);
  double rate = b.f32(20);
  if (auto v = as_u16(number(out, "POINT:USED"))) points = *v;
  if (auto v = number(out, "POINT:SCALE")) scale = *v;
  if (auto v = number(out, "POINT:RATE"); v && *v > 0) rate = *v;
  if (auto v = as_u16(number(out, "POINT:DATA_START")); v && *v >= 2) data_block = *v;
  std::int64_t frames = last >= first ? last - first + 1 : 0;
  if (auto v = as_u16(number(out, "POINT:FRAMES")); v && *v > 0) frames = *v;
  if (const C3dParameter* s = find(out, "TRIAL:ACTUAL_START_FIELD"); s && s->numbers.size() >= 2) {
    const C3dParameter* e = find(out, "TRIAL:ACTUAL_END_FIELD");
    auto field = [](const C3dParameter* p) {
      const auto lo = as_u16(p->numbers[0]), hi = as_u16(p->numbers[1]);
      return static_cast<std::int64_t>(lo.value_or(0)) | static_cast<std::int64_t>(hi.value_or(0)) << 16;
    };
    first = field(s);
    if (e && e->numbers.size() >= 2 && field(e) >= first) frames = field(e) - first + 1;
  }
  if (auto v = as_u16(number(out, "ANALOG:USED"))) out.analog_channels = *v;
  if (auto v = number(out, "ANALOG:RATE")) out.analog_rate_hz = *v;
  if (out.analog_channels == 0 && b.u16(18) > 0) out.analog_channels = static_cast<int>(analog_per_frame / b.u16(18));
  if (!(rate >= kMinCaptureRateHz && rate <= kMaxCaptureRateHz))
    b.fail(20, fmt::format("point rate {} Hz is not plausible (expected {} to {} Hz)", rate, kMinCaptureRateHz,
                           kMaxCaptureRateHz));
  if (!std::isfinite(scale) || scale == 0) b.fail(12, "point scale is zero or not a number");
  if (data_block < 2) b.fail(16, fmt::format("data start block {} (expected 2 or later)", data_block));
  if (static_cast<double>(frames) / rate > kMaxRecordingSeconds)
    b.fail(6, fmt::format("{} frames at {} Hz make {:.0f} s, longer than a take can be ({} s)", frames, rate,
                          static_cast<double>(frames) / rate, kMaxRecordingSeconds));

  out.float_storage = scale < 0;
  out.point_scale = std::abs(scale);
  if (auto u = string(out, "POINT:UNITS")) out.point_units = *u;
  const auto unit_m = length_unit_metres(out.point_units);
  if (!unit_m) b.fail(pstart, fmt::format("POINT:UNITS '{}' is not a length unit", out.point_units));
  std::string up = "+Z";
  if (auto y = string(out, "POINT:Y_SCREEN");
      y && y->size() == 2 && (y->front() == '+' || y->front() == '-') && (upper(*y)[1] >= 'X' && upper(*y)[1] <= 'Z'))
    up = upper(*y);
  // Bound everything by what the file holds before allocating.
  const std::size_t word = out.float_storage ? 4 : 2;
  const std::size_t frame_bytes = (points * 4 + analog_per_frame) * word;
  const std::size_t dstart = (data_block - 1) * kBlock;
  if (frames > 0 && frame_bytes > 0) {
    const std::size_t avail = dstart < b.size() ? b.size() - dstart : 0;
    if (static_cast<double>(frames) * static_cast<double>(frame_bytes) > static_cast<double>(avail))
      b.fail(std::min(dstart, b.size()),
             fmt::format("the file holds {} of the {} frames its header announces ({} bytes per frame)",
                         avail / frame_bytes, frames, frame_bytes));
  }

  MarkerSet& ms = out.markers;
  ms.rate_hz = rate;
  ms.first_frame = first;
  ms.frames = static_cast<int>(frames);
  std::vector<std::string> labels;
  for (const char* key : {"POINT:LABELS", "POINT:LABELS2", "POINT:LABELS3", "POINT:LABELS4"})
    if (const C3dParameter* p = find(out, key)) labels.insert(labels.end(), p->strings.begin(), p->strings.end());
  for (std::size_t i = 0; i < points; ++i)
    ms.names.push_back(i < labels.size() && !labels[i].empty() ? labels[i] : fmt::format("M{:03}", i + 1));
  ms.positions.assign(static_cast<std::size_t>(frames) * points, gap_value());
  const double to_m = *unit_m;
  for (std::int64_t f = 0; f < frames; ++f) {
    std::size_t at = dstart + static_cast<std::size_t>(f) * frame_bytes;
    for (std::size_t m = 0; m < points; ++m, at += 4 * word) {
      double v[4];
      for (std::size_t k = 0; k < 4; ++k)
        v[k] = out.float_storage ? static_cast<double>(b.f32(at + k * word))
                                 : static_cast<double>(b.i16(at + k * word)) * out.point_scale;
      // The residual word: negative marks an invalid sample. With integer storage it is the
      // raw word; with float storage its value truncated to a 16-bit integer.
      const double residual = out.float_storage ? v[3] : static_cast<double>(b.i16(at + 3 * word));
      if (residual < 0 || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) continue;
      ms.at(static_cast<int>(f), static_cast<int>(m)) = Eigen::Vector3d(v[0] * to_m, v[1] * to_m, v[2] * to_m);
    }
  }
  out.up_axis = choose_up_axis(ms, up, out.up_axis_from_data);
  for (auto& p : ms.positions)
    if (!std::isnan(p.x())) p = to_y_up(p, out.up_axis);
  return out;
}

C3dData read_c3d(const std::filesystem::path& path) {
  return parse_file(path, [&](const std::string& text) { return parse_c3d(text, path.string()); });
}

}  // namespace mg
