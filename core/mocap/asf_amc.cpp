#include "core/mocap/asf_amc.h"

#include <fmt/format.h>
#include <cmath>
#include <unordered_map>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/limits.h"
#include "core/base/text.h"
#include "core/math/rotation.h"

namespace mg {
namespace {

constexpr int kMaxBones = 10000;

struct RawBone {
  std::string name;
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();
  double length = 0;
  Eigen::Vector3d axis_angles = Eigen::Vector3d::Zero();
  EulerOrder axis_order{Axis::X, Axis::Y, Axis::Z};  ///< as written
  std::vector<AcclaimDof> dofs;
  std::int64_t line = 0;
};

std::optional<AcclaimDof> parse_dof(std::string_view t) {
  const std::string s = text::to_lower(t);
  if (s == "rx") return AcclaimDof::rx;
  if (s == "ry") return AcclaimDof::ry;
  if (s == "rz") return AcclaimDof::rz;
  if (s == "tx") return AcclaimDof::tx;
  if (s == "ty") return AcclaimDof::ty;
  if (s == "tz") return AcclaimDof::tz;
  if (s == "l") return AcclaimDof::l;
  return std::nullopt;
}

/// Rotation of the dofs' angles (first listed applied first) and translation.
void apply_dofs(const std::vector<AcclaimDof>& dofs, const double* values, double angle_scale, double length_scale,
                Eigen::Quaterniond& rot, Eigen::Vector3d& trans) {
  rot = Eigen::Quaterniond::Identity();
  trans = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const double v = values[i];
    switch (dofs[i]) {
      case AcclaimDof::rx:
        rot = Eigen::Quaterniond(Eigen::AngleAxisd(v * angle_scale, Eigen::Vector3d::UnitX())) * rot;
        break;
      case AcclaimDof::ry:
        rot = Eigen::Quaterniond(Eigen::AngleAxisd(v * angle_scale, Eigen::Vector3d::UnitY())) * rot;
        break;
      case AcclaimDof::rz:
        rot = Eigen::Quaterniond(Eigen::AngleAxisd(v * angle_scale, Eigen::Vector3d::UnitZ())) * rot;
        break;
      case AcclaimDof::tx:
        trans.x() = v * length_scale;
        break;
      case AcclaimDof::ty:
        trans.y() = v * length_scale;
        break;
      case AcclaimDof::tz:
        trans.z() = v * length_scale;
        break;
      case AcclaimDof::l:
        break;  // bone stretch: not supported by the rigid model, ignored
    }
  }
  rot.normalize();
}

}  // namespace

AsfData parse_asf(std::string_view text_in, const std::string& file) {
  text::LineReader lines(text_in);
  std::string_view line;
  auto fail = [&](const std::string& msg) -> void {
    throw ParseError(file, FileLocation::at_line(lines.line_number()), msg);
  };
  auto num = [&](std::string_view t, const char* what) {
    const auto v = text::to_double(t);
    if (!v) fail(fmt::format("expected {} (a number), found '{}'", what, text::sanitize_utf8(t.substr(0, 40))));
    return *v;
  };

  AsfData out;
  double length_factor = 1.0;
  std::vector<AcclaimDof> root_dofs;
  EulerOrder root_axis{Axis::X, Axis::Y, Axis::Z};  // as written
  Eigen::Vector3d root_orientation = Eigen::Vector3d::Zero();
  std::vector<RawBone> bones;
  std::vector<std::pair<std::string, std::string>> edges;  // parent, child
  std::string section;
  RawBone* bone = nullptr;
  bool in_hierarchy_block = false;
  bool saw_root = false, saw_hierarchy = false;

  while (lines.next(line)) {
    const std::string_view t = text::trim(line);
    if (t.empty() || t.front() == '#') continue;
    const auto tok = text::split_ws(t);
    if (tok[0].front() == ':') {
      section = text::to_lower(tok[0]);
      bone = nullptr;
      if (section == ":version" && tok.size() > 1)
        out.version = text::sanitize_utf8(tok[1]);
      else if (section == ":name" && tok.size() > 1)
        out.skeleton.name = text::sanitize_utf8(tok[1]);
      else if (section == ":root")
        saw_root = true;
      else if (section == ":hierarchy")
        saw_hierarchy = true;
      continue;
    }
    const std::string key = text::to_lower(tok[0]);
    if (section == ":units") {
      if (tok.size() < 2) fail("expected a value after '" + key + "'");
      if (key == "length") {
        length_factor = num(tok[1], "the length unit factor");
        if (!(length_factor > 1e-9 && length_factor < 1e9)) fail("the length unit factor must be positive");
      } else if (key == "angle") {
        const std::string a = text::to_lower(tok[1]);
        if (a == "deg" || a == "degree" || a == "degrees")
          out.radians = false;
        else if (a == "rad" || a == "radian" || a == "radians")
          out.radians = true;
        else
          fail("expected 'deg' or 'rad' for the angle unit");
      }
    } else if (section == ":root") {
      if (key == "order") {
        for (std::size_t i = 1; i < tok.size(); ++i) {
          const auto d = parse_dof(tok[i]);
          if (!d || *d == AcclaimDof::l)
            fail(fmt::format("unknown root order entry '{}'", text::sanitize_utf8(tok[i])));
          root_dofs.push_back(*d);
        }
      } else if (key == "axis") {
        const auto o = tok.size() > 1 ? parse_axis_order(tok[1]) : std::nullopt;
        if (!o) fail("expected an axis order such as XYZ after 'axis'");
        root_axis = *o;
      } else if (key == "orientation") {
        if (tok.size() < 4) fail("expected three orientation angles");
        for (int a = 0; a < 3; ++a) root_orientation[a] = num(tok[ix(a) + 1], "an orientation angle");
      }
    } else if (section == ":bonedata") {
      if (key == "begin") {
        if (bones.size() >= static_cast<std::size_t>(kMaxBones)) fail(fmt::format("more than {} bones", kMaxBones));
        bones.emplace_back();
        bone = &bones.back();
        bone->line = lines.line_number();
      } else if (key == "end") {
        if (!bone) fail("'end' without 'begin'");
        if (bone->name.empty()) fail("bone without a name");
        bone = nullptr;
      } else if (bone) {
        if (key == "name") {
          if (tok.size() < 2) fail("expected a bone name");
          bone->name = text::sanitize_utf8(tok[1]);
        } else if (key == "direction") {
          if (tok.size() < 4) fail("expected three direction components");
          for (int a = 0; a < 3; ++a) bone->direction[a] = num(tok[ix(a) + 1], "a direction component");
        } else if (key == "length") {
          if (tok.size() < 2) fail("expected a bone length");
          bone->length = num(tok[1], "a bone length");
          if (bone->length < 0 || bone->length > 1e6) fail("bone length out of range");
        } else if (key == "axis") {
          if (tok.size() < 5) fail("expected three axis angles and an order such as XYZ");
          for (int a = 0; a < 3; ++a) bone->axis_angles[a] = num(tok[ix(a) + 1], "an axis angle");
          const auto o = parse_axis_order(tok[4]);
          if (!o) fail("expected an axis order such as XYZ");
          bone->axis_order = *o;
        } else if (key == "dof") {
          for (std::size_t i = 1; i < tok.size(); ++i) {
            const auto d = parse_dof(tok[i]);
            if (!d) fail(fmt::format("unknown dof '{}' (expected rx ry rz tx ty tz l)", text::sanitize_utf8(tok[i])));
            bone->dofs.push_back(*d);
          }
        }
        // id, limits, bodymass, cofmass: not needed for playback.
      }
    } else if (section == ":hierarchy") {
      if (key == "begin") {
        in_hierarchy_block = true;
      } else if (key == "end") {
        in_hierarchy_block = false;
      } else if (in_hierarchy_block) {
        for (std::size_t i = 1; i < tok.size(); ++i)
          edges.emplace_back(text::sanitize_utf8(tok[0]), text::sanitize_utf8(tok[i]));
      }
    }
  }
  if (bone) fail("the last bone has no 'end'");
  if (!saw_root) fail("no :root section");
  if (!saw_hierarchy) fail("no :hierarchy section");

  const double deg = out.radians ? 1.0 : kDegToRad;
  out.metres_per_unit = 0.0254 / length_factor;
  std::unordered_map<std::string, std::size_t> by_name;
  for (std::size_t i = 0; i < bones.size(); ++i) {
    if (bones[i].name == "root" || !by_name.emplace(bones[i].name, i).second)
      throw ParseError(file, FileLocation::at_line(bones[i].line), "bone name '" + bones[i].name + "' is used twice");
  }

  // Build joints parents-first by walking the hierarchy from the root.
  Skeleton& sk = out.skeleton;
  Joint root;
  root.name = "root";
  root.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
  {
    // BVH rotation channels for the root, outermost first, from the AMC order.
    std::vector<Channel> rot;
    for (auto d : root_dofs)
      if (d == AcclaimDof::rx || d == AcclaimDof::ry || d == AcclaimDof::rz)
        rot.insert(rot.begin(), static_cast<Channel>(static_cast<int>(Channel::Xrotation) + static_cast<int>(d)));
    if (rot.size() != 3) rot = {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation};
    root.channels.insert(root.channels.end(), rot.begin(), rot.end());
  }
  sk.joints.push_back(root);
  AsfBone root_bone;
  root_bone.axis = acclaim_rotation(root_axis, root_orientation * deg);
  root_bone.dofs = root_dofs;
  out.bones.push_back(root_bone);

  std::unordered_map<std::string, std::vector<std::string>> kids;
  for (const auto& [p, c] : edges) {
    if (p != "root" && !by_name.count(p)) fail(fmt::format("hierarchy names unknown bone '{}'", p));
    if (!by_name.count(c)) fail(fmt::format("hierarchy names unknown bone '{}'", c));
    kids[p].push_back(c);
  }
  std::vector<bool> placed(bones.size(), false);
  // Depth-first, children in hierarchy order: the joint order a BVH export of it has too.
  // A joint is created when its bone is taken off the stack; its end site follows at once.
  struct Pending {
    std::string bone;
    int parent_joint;
  };
  std::vector<Pending> stack;
  auto push_children = [&](const std::string& parent_bone, int joint) {
    const auto it = kids.find(parent_bone);
    if (it == kids.end()) return false;
    const auto& children = it->second;  // pushed last to first, so the first is read first
    for (std::size_t c = children.size(); c-- > 0;) stack.push_back({children[c], joint});
    return !it->second.empty();
  };
  push_children("root", 0);
  while (!stack.empty()) {
    const Pending cur = stack.back();
    stack.pop_back();
    const std::size_t bi = by_name[cur.bone];
    if (placed[bi]) fail(fmt::format("bone '{}' has two parents or lies on a cycle", cur.bone));
    placed[bi] = true;
    const RawBone& b = bones[bi];
    if (b.direction.norm() < 1e-12 && b.length > 0)
      throw ParseError(file, FileLocation::at_line(b.line), "bone '" + b.name + "' has a zero direction");
    const int parent_bone_joint = cur.parent_joint;
    // The joint sits at the tip of the parent bone (the root's children start at the root).
    const std::string& parent_name = sk.joints[ix(parent_bone_joint)].name;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    if (parent_bone_joint != 0) {
      const RawBone& pb = bones[by_name[parent_name]];
      offset = pb.length > 0 ? Eigen::Vector3d(pb.direction.normalized() * pb.length * out.metres_per_unit)
                             : Eigen::Vector3d::Zero();
    }
    Joint j;
    j.name = b.name;
    j.parent = parent_bone_joint;
    j.offset = offset;
    j.channels = {Channel::Zrotation, Channel::Yrotation, Channel::Xrotation};
    sk.joints.push_back(j);
    AsfBone ab;
    ab.axis = acclaim_rotation(b.axis_order, b.axis_angles * deg);
    ab.dofs = b.dofs;
    out.bones.push_back(ab);
    const int joint = sk.size() - 1;
    if (!push_children(b.name, joint)) {
      Joint end;
      end.name = b.name + "_End";
      end.parent = joint;
      end.offset = b.length > 0 ? Eigen::Vector3d(b.direction.normalized() * b.length * out.metres_per_unit)
                                : Eigen::Vector3d::Zero();
      end.end_site = true;
      sk.joints.push_back(end);
      out.bones.emplace_back();
    }
  }
  return out;
}

AsfData read_asf(const std::filesystem::path& path) {
  return parse_file(path, [&](const std::string& text) { return parse_asf(text, path.string()); });
}

AcclaimData parse_amc(std::string_view text_in, const std::string& file, const AsfData& asf,
                      const AcclaimOptions& options) {
  if (!(options.rate_hz >= kMinCaptureRateHz && options.rate_hz <= kMaxCaptureRateHz))
    throw InvalidArgument(fmt::format("AMC rate {} Hz is not plausible (expected {} to {} Hz)", options.rate_hz,
                                      kMinCaptureRateHz, kMaxCaptureRateHz));
  text::LineReader lines(text_in);
  std::string_view line;
  auto fail = [&](const std::string& msg) { throw ParseError(file, FileLocation::at_line(lines.line_number()), msg); };
  const Skeleton& sk = asf.skeleton;
  std::unordered_map<std::string, int> joint_of;
  for (int i = 0; i < sk.size(); ++i)
    if (!sk.joints[ix(i)].end_site) joint_of[sk.joints[ix(i)].name] = i;

  bool radians = asf.radians;
  AcclaimData out;
  out.asf = asf;
  std::vector<Eigen::Quaterniond> rotations;
  std::vector<Eigen::Vector3d> translations;
  const auto nj = static_cast<std::size_t>(sk.size());
  int frames = 0;
  bool frame_has_data = true;
  std::vector<double> values;
  std::int64_t last_number = 0;
  while (lines.next(line)) {
    const std::string_view t = text::trim(line);
    if (t.empty() || t.front() == '#') continue;
    if (t.front() == ':') {
      if (text::iequals(t, ":RADIANS"))
        radians = true;
      else if (text::iequals(t, ":DEGREES"))
        radians = false;
      continue;
    }
    const auto tok = text::split_ws(t);
    if (tok.size() == 1 && text::to_int(tok[0])) {
      if (!frame_has_data) fail(fmt::format("frame {} has no bone values", last_number));
      const std::int64_t number = *text::to_int(tok[0]);
      if (frames == 0)
        out.first_frame = number;
      else if (number != last_number + 1)
        fail(fmt::format("expected frame number {}, found {}", last_number + 1, number));
      last_number = number;
      ++frames;
      rotations.resize(nj * static_cast<std::size_t>(frames), Eigen::Quaterniond::Identity());
      translations.resize(nj * static_cast<std::size_t>(frames), Eigen::Vector3d::Zero());
      frame_has_data = false;
      continue;
    }
    if (frames == 0) fail("bone values before the first frame number");
    const std::string name(tok[0]);
    const auto it = joint_of.find(name);
    if (it == joint_of.end())
      fail(fmt::format("bone '{}' is not in the skeleton", text::sanitize_utf8(name.substr(0, 40))));
    const AsfBone& bone = asf.bones[ix(it->second)];
    if (tok.size() - 1 != bone.dofs.size())
      fail(fmt::format("bone '{}' has {} dofs in the ASF but {} values here", name, bone.dofs.size(), tok.size() - 1));
    values.resize(bone.dofs.size());
    for (std::size_t i = 0; i < bone.dofs.size(); ++i) {
      const auto v = text::to_double(tok[i + 1]);
      if (!v)
        fail(
            fmt::format("expected a number for '{}', found '{}'", name, text::sanitize_utf8(tok[i + 1].substr(0, 40))));
      values[i] = *v;
    }
    Eigen::Quaterniond m;
    Eigen::Vector3d tr;
    apply_dofs(bone.dofs, values.data(), radians ? 1.0 : kDegToRad, asf.metres_per_unit, m, tr);
    const std::size_t idx = nj * static_cast<std::size_t>(frames - 1) + static_cast<std::size_t>(it->second);
    rotations[idx] = (bone.axis * m * bone.axis.conjugate()).normalized();
    // Root translation is absolute in world axes; a bone translation is in the bone's frame.
    translations[idx] = it->second == 0 ? tr : Eigen::Vector3d(bone.axis * tr);
    frame_has_data = true;
  }
  if (!frame_has_data) fail(fmt::format("frame {} has no bone values", last_number));
  if (frames / options.rate_hz > kMaxRecordingSeconds)
    fail(fmt::format("{} frames at {} Hz make {:.0f} s, longer than a take can be ({} s); is the rate right?", frames,
                     options.rate_hz, frames / options.rate_hz, kMaxRecordingSeconds));
  out.motion.rate_hz = options.rate_hz;
  out.motion.frames = frames;
  out.motion.joints = sk.size();
  out.motion.rotations = std::move(rotations);
  out.motion.translations = std::move(translations);
  return out;
}

AcclaimData read_asf_amc(const std::filesystem::path& asf, const std::filesystem::path& amc,
                         const AcclaimOptions& options) {
  const AsfData a = read_asf(asf);
  return parse_file(amc, [&](const std::string& text) { return parse_amc(text, amc.string(), a, options); });
}

}  // namespace mg
