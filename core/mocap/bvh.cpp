#include "core/mocap/bvh.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/limits.h"
#include "core/base/text.h"

namespace mg {
namespace {

constexpr int kMaxJoints = 10000;
constexpr int kMaxDepth = 512;

struct Parser {
  text::Tokenizer tok;
  const std::string& file;

  [[noreturn]] void fail(const std::string& msg) { throw ParseError(file, FileLocation::at_line(tok.line()), msg); }

  std::string_view expect_token(const char* what) {
    const std::string_view t = tok.next();
    if (t.empty()) fail(fmt::format("unexpected end of file, expected {}", what));
    return t;
  }
  void expect_keyword(std::string_view kw) {
    const std::string_view t = expect_token(std::string(kw).c_str());
    if (!text::iequals(t, kw)) fail(fmt::format("expected '{}', found '{}'", kw, text::sanitize_utf8(t.substr(0, 40))));
  }
  double number(const char* what) {
    const std::string_view t = expect_token(what);
    const auto v = text::to_double(t);
    if (!v) fail(fmt::format("expected {} (a finite number), found '{}'", what, text::sanitize_utf8(t.substr(0, 40))));
    return *v;
  }
};

std::optional<Channel> parse_channel(std::string_view t) {
  static constexpr std::string_view names[] = {"Xposition", "Yposition", "Zposition",
                                               "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (text::iequals(t, names[i])) return static_cast<Channel>(i);
  return std::nullopt;
}

struct Unit {
  double metres;
  const char* name;
};

Unit guess_unit(const Skeleton& s) {
  const auto rest = rest_positions(s);
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < rest.size(); ++i) {
    lo = i == 0 ? rest[i].y() : std::min(lo, rest[i].y());
    hi = i == 0 ? rest[i].y() : std::max(hi, rest[i].y());
  }
  const double height = hi - lo;
  static constexpr Unit units[] = {{1.0, "m"}, {0.01, "cm"}, {0.001, "mm"}, {0.0254, "in"}, {0.0254 / 0.45, "cmu"}};
  if (!(height > 0)) return units[0];
  Unit best = units[0];
  double best_err = 1e300;
  for (const Unit& u : units) {
    const double err = std::abs(std::log(height * u.metres / 1.75));
    if (err < best_err) {
      best_err = err;
      best = u;
    }
  }
  return best;
}

}  // namespace

BvhData parse_bvh(std::string_view text_in, const std::string& file, const BvhOptions& options) {
  Parser p{text::Tokenizer(text_in), file};
  BvhData out;
  Skeleton& sk = out.skeleton;
  p.expect_keyword("HIERARCHY");

  // Iterative descent: `stack` holds the open joints; no recursion on hostile nesting.
  std::vector<int> stack;
  int total_channels = 0;
  while (true) {
    const std::string_view t = p.expect_token("ROOT, JOINT, End Site, '}' or MOTION");
    if (text::iequals(t, "MOTION")) {
      if (!stack.empty()) p.fail("MOTION before all joints were closed with '}'");
      break;
    }
    if (t == "}") {
      if (stack.empty()) p.fail("'}' without an open joint");
      stack.pop_back();
      continue;
    }
    const bool is_root = text::iequals(t, "ROOT");
    const bool is_joint = text::iequals(t, "JOINT");
    const bool is_end = text::iequals(t, "End");
    if (!is_root && !is_joint && !is_end)
      p.fail(fmt::format("expected ROOT, JOINT, End Site, '}}' or MOTION, found '{}'",
                         text::sanitize_utf8(t.substr(0, 40))));
    if (is_root && !stack.empty()) p.fail("ROOT inside another joint");
    if ((is_joint || is_end) && stack.empty()) p.fail("JOINT or End Site outside a ROOT");
    if (sk.size() >= kMaxJoints) p.fail(fmt::format("more than {} joints", kMaxJoints));
    if (static_cast<int>(stack.size()) >= kMaxDepth) p.fail(fmt::format("joints nested deeper than {}", kMaxDepth));
    Joint j;
    j.parent = stack.empty() ? -1 : stack.back();
    if (is_end) {
      p.expect_keyword("Site");
      j.end_site = true;
      j.name = sk.joints[ix(j.parent)].name + "_End";
    } else {
      j.name = text::sanitize_utf8(p.expect_token("a joint name"));
      if (j.name == "{") p.fail("expected a joint name before '{'");
    }
    p.expect_keyword("{");
    p.expect_keyword("OFFSET");
    for (int a = 0; a < 3; ++a) j.offset[a] = p.number("an OFFSET value");
    if (!is_end) {
      p.expect_keyword("CHANNELS");
      const double n = p.number("the channel count");
      if (n < 0 || n > 6 || n != std::floor(n)) p.fail("the channel count must be a whole number from 0 to 6");
      bool seen[6] = {false, false, false, false, false, false};
      for (int c = 0; c < static_cast<int>(n); ++c) {
        const std::string_view ct = p.expect_token("a channel name");
        const auto ch = parse_channel(ct);
        if (!ch)
          p.fail(fmt::format("unknown channel '{}' (expected Xposition ... Zrotation)",
                             text::sanitize_utf8(ct.substr(0, 40))));
        if (seen[static_cast<int>(*ch)]) p.fail(fmt::format("channel {} listed twice", channel_name(*ch)));
        seen[static_cast<int>(*ch)] = true;
        j.channels.push_back(*ch);
      }
      total_channels += static_cast<int>(n);
    }
    if (!j.end_site && sk.find(j.name) >= 0) p.fail(fmt::format("joint name '{}' used twice", j.name));
    sk.joints.push_back(std::move(j));
    stack.push_back(sk.size() - 1);
  }
  if (sk.size() == 0) p.fail("no joints in HIERARCHY");

  p.expect_keyword("Frames:");
  const double frames_d = p.number("the frame count");
  const std::int64_t frames_line = p.tok.line();
  if (frames_d < 0 || frames_d != std::floor(frames_d)) p.fail("the frame count must be a whole number >= 0");
  p.expect_keyword("Frame");
  p.expect_keyword("Time:");
  const double frame_time = p.number("the frame time");
  if (!(frame_time >= 1 / kMaxCaptureRateHz && frame_time <= 1 / kMinCaptureRateHz))
    p.fail(fmt::format("frame time {} s is not plausible (expected {} to {} s)", frame_time, 1 / kMaxCaptureRateHz,
                       1 / kMinCaptureRateHz));
  // Each value takes at least two bytes ("0 "): a claim beyond that cannot be honoured, and is
  // refused before anything is allocated.
  const double needed = frames_d * total_channels * 2.0 - 1.0;
  if (needed > static_cast<double>(p.tok.remaining()))
    throw ParseError(
        file, FileLocation::at_line(frames_line),
        fmt::format("the header claims {} frames of {} channels, more than the file holds", frames_d, total_channels));
  if (frames_d * frame_time > kMaxRecordingSeconds)
    throw ParseError(file, FileLocation::at_line(frames_line),
                     fmt::format("{} frames of {} s make {:.0f} s, longer than a take can be ({} s)", frames_d,
                                 frame_time, frames_d * frame_time, kMaxRecordingSeconds));
  const int frames = static_cast<int>(frames_d);

  Unit unit{1.0, "given"};
  if (options.metres_per_unit) {
    if (!(*options.metres_per_unit > 0)) throw InvalidArgument("metres per unit must be positive");
    unit.metres = *options.metres_per_unit;
  } else {
    unit = guess_unit(sk);
  }
  out.metres_per_unit = unit.metres;
  out.unit_name = unit.name;
  for (Joint& j : sk.joints) j.offset *= unit.metres;

  Motion& m = out.motion;
  m = Motion(frames, sk.size(), 1.0 / frame_time);
  for (int f = 0; f < frames; ++f) {
    for (int ji = 0; ji < sk.size(); ++ji) {
      const Joint& j = sk.joints[ix(ji)];
      if (j.channels.empty()) continue;
      Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      for (Channel c : j.channels) {
        if (p.tok.at_end())
          p.fail(fmt::format("the file ends in frame {} of {} (expected {} values per frame)", f + 1, frames,
                             total_channels));
        const double v = p.number("a channel value");
        if (is_rotation(c)) {
          q = q * Eigen::Quaterniond(Eigen::AngleAxisd(v * kDegToRad, axis_vector(channel_axis(c))));
        } else {
          t[static_cast<int>(channel_axis(c))] = v * unit.metres;
        }
      }
      m.rotation(f, ji) = q.normalized();
      m.translation(f, ji) = t;
    }
  }
  if (!p.tok.at_end()) {
    p.tok.next();
    p.fail(fmt::format("unexpected data after the {} frames the header announced", frames));
  }
  return out;
}

BvhData read_bvh(const std::filesystem::path& path, const BvhOptions& options) {
  return parse_file(path, [&](const std::string& text) { return parse_bvh(text, path.string(), options); });
}

namespace {
std::vector<Channel> writer_channels(const Joint& j) {
  std::vector<Channel> out;
  if (j.end_site) return out;
  std::vector<Channel> rot;
  for (Channel c : j.channels) {
    if (is_rotation(c))
      rot.push_back(c);
    else
      out.push_back(c);
  }
  if (j.parent < 0 && out.size() != 3) out = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
  if (rot.size() != 3) rot = {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation};
  // Positions first, then rotations, as every BVH consumer expects.
  out.insert(out.end(), rot.begin(), rot.end());
  return out;
}
}  // namespace

std::string format_bvh(const Skeleton& sk, const Motion& m, double metres_per_unit) {
  if (m.joints != sk.size()) throw InvalidArgument("motion and skeleton differ in joint count");
  if (!(metres_per_unit > 0)) throw InvalidArgument("metres per unit must be positive");
  sk.validate();
  std::string s = "HIERARCHY\n";
  std::vector<std::vector<Channel>> layout(static_cast<std::size_t>(sk.size()));
  std::vector<int> depth(static_cast<std::size_t>(sk.size()), 0);
  // Joints are stored parents-first; BVH needs depth-first nesting, so emit recursively by order.
  std::vector<std::vector<int>> kids(static_cast<std::size_t>(sk.size()));
  for (int i = 0; i < sk.size(); ++i)
    if (sk.joints[ix(i)].parent >= 0) kids[ix(sk.joints[ix(i)].parent)].push_back(i);
  std::vector<int> dfs_order;
  std::vector<std::pair<int, bool>> work;  // (joint, closing)
  for (int i = sk.size() - 1; i >= 0; --i)
    if (sk.joints[ix(i)].parent < 0) work.emplace_back(i, false);
  while (!work.empty()) {
    auto [ji, closing] = work.back();
    work.pop_back();
    const Joint& j = sk.joints[ix(ji)];
    const std::size_t jj = static_cast<std::size_t>(ji);
    const std::string indent(static_cast<std::size_t>(depth[jj]), '\t');
    if (closing) {
      s += indent + "}\n";
      continue;
    }
    if (j.end_site)
      s += indent + "End Site\n";
    else
      s += indent + (j.parent < 0 ? "ROOT " : "JOINT ") + j.name + "\n";
    s += indent + "{\n";
    const Eigen::Vector3d o = j.offset / metres_per_unit;
    s += fmt::format("{}\tOFFSET {:.10g} {:.10g} {:.10g}\n", indent, o.x(), o.y(), o.z());
    if (!j.end_site) {
      layout[jj] = writer_channels(j);
      s += fmt::format("{}\tCHANNELS {}", indent, layout[jj].size());
      for (Channel c : layout[jj]) s += fmt::format(" {}", channel_name(c));
      s += "\n";
      dfs_order.push_back(ji);
    }
    work.emplace_back(ji, true);
    for (auto it = kids[jj].rbegin(); it != kids[jj].rend(); ++it) {
      depth[ix(*it)] = depth[jj] + 1;
      work.emplace_back(*it, false);
    }
  }
  s += fmt::format("MOTION\nFrames: {}\nFrame Time: {:.10g}\n", m.frames, 1.0 / m.rate_hz);
  std::vector<Eigen::Vector3d> hint(static_cast<std::size_t>(sk.size()), Eigen::Vector3d::Zero());
  for (int f = 0; f < m.frames; ++f) {
    bool first = true;
    for (int ji : dfs_order) {
      const auto jj = static_cast<std::size_t>(ji);
      EulerOrder order{};
      int r = 0;
      for (Channel c : layout[jj])
        if (is_rotation(c)) order[ix(r++)] = channel_axis(c);
      const Eigen::Vector3d angles = quat_to_euler(order, m.rotation(f, ji), hint[jj]);
      hint[jj] = angles;
      const Eigen::Vector3d t = m.translation(f, ji) / metres_per_unit;
      r = 0;
      for (Channel c : layout[jj]) {
        const double v = is_rotation(c) ? angles[r++] * kRadToDeg : t[static_cast<int>(channel_axis(c))];
        if (!first) s += ' ';
        s += fmt::format("{:.10g}", v);
        first = false;
      }
    }
    s += "\n";
  }
  return s;
}

void write_bvh(const std::filesystem::path& path, const Skeleton& skeleton, const Motion& motion,
               double metres_per_unit) {
  write_file_atomic(path, format_bvh(skeleton, motion, metres_per_unit));
}

}  // namespace mg
