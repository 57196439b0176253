#include "core/demo/demo.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/random.h"
#include "core/mocap/bvh.h"
#include "core/sensors/resample.h"
#include "core/sensors/virtual_accel.h"

namespace mg::demo {
namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Quaterniond rx(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitX()));
}
Eigen::Quaterniond ry(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitY()));
}
Eigen::Quaterniond rz(double deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(deg * kDeg, Eigen::Vector3d::UnitZ()));
}

double bell(double s) { return s <= 0 || s >= 1 ? 0.0 : std::pow(std::sin(M_PI * s), 2); }
double smooth(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

/// Joint angles of one frame, degrees, for the joints that move (the rest stay at rest).
struct Pose {
  double spine_yaw = 0, spine_pitch = 0, chest_yaw = 0, breath = 0;
  double arm_abd[2] = {80, 80};  // 0 = left, 1 = right; 80 = hanging down, -80 = overhead
  double arm_fwd[2] = {0, 0};    // raise towards the front
  double arm_yaw[2] = {0, 0};    // horizontal swing (towards the body's front for + on the right)
  double elbow[2] = {5, 5};      // flexion
  double knee = 0;               // flexion of both knees
  double lift = 0;               // root height change, metres
};

Pose neutral(int kind) {
  Pose p;
  if (kind == 1) {  // arms a little forward, elbows bent
    p.arm_fwd[0] = p.arm_fwd[1] = 20;
    p.elbow[0] = p.elbow[1] = 35;
  } else if (kind == 2) {  // hands on hips
    p.arm_abd[0] = p.arm_abd[1] = 45;
    p.elbow[0] = p.elbow[1] = 100;
    p.arm_yaw[0] = p.arm_yaw[1] = -25;
  }
  return p;
}

/// One repetition of an action at phase s in [0, 1], with amplitude factor a.
Pose action_pose(const std::string& action, double s, double a) {
  Pose p = neutral(0);
  const double b = bell(s);
  if (action == "curl_right" || action == "curl_left") {
    const int side = action == "curl_right" ? 1 : 0;
    p.arm_fwd[side] = 10 * b;
    p.elbow[side] = 5 + 130 * a * b;
  } else if (action == "lift_right" || action == "lift_left") {
    const int side = action == "lift_right" ? 1 : 0;
    p.arm_abd[side] = 80 - 165 * a * b;
  } else if (action == "tennis_forehand") {
    // Backswing, then a fast swing across the body with the torso.
    const double back = smooth(s / 0.4), through = smooth((s - 0.45) / 0.25), settle = smooth((s - 0.75) / 0.25);
    const double swing = (-60 * back + 140 * through) * (1 - settle) * a;
    p.arm_abd[1] = 80 - 65 * bell(std::min(1.0, s * 1.1));
    p.arm_yaw[1] = swing;
    p.chest_yaw = 0.5 * swing;
    p.elbow[1] = 25 * b;
    p.knee = 15 * b;
  } else if (action == "tennis_serve") {
    // Toss with the left arm, right arm up behind the head, then down across the body.
    const double up = smooth(s / 0.45), down = smooth((s - 0.5) / 0.2), settle = smooth((s - 0.75) / 0.25);
    p.arm_abd[0] = 80 - 150 * bell(std::min(1.0, s / 0.6)) * a;
    p.arm_abd[1] = 80 - 165 * up * (1 - settle) * a;
    p.arm_fwd[1] = 150 * down * (1 - settle) * a;
    p.elbow[1] = 5 + 100 * up * (1 - down);
    p.knee = 25 * bell(std::min(1.0, s / 0.5));
    p.spine_pitch = -10 * up + 25 * down * (1 - settle);
  } else if (action == "basketball_dribble") {
    // Three bounces per repetition: the forearm pumps down and up.
    p.arm_fwd[1] = 35;
    p.arm_abd[1] = 70;
    p.elbow[1] = 40 + 45 * a * (0.5 - 0.5 * std::cos(2 * M_PI * 3 * s)) * std::min(1.0, 4 * b);
    p.knee = 20 * std::min(1.0, 4 * b);
    p.spine_pitch = 15 * std::min(1.0, 4 * b);
  } else if (action == "basketball_shot") {
    const double load = bell(std::min(1.0, s / 0.5)), push = smooth((s - 0.35) / 0.25),
                 settle = smooth((s - 0.7) / 0.3);
    for (int side = 0; side < 2; ++side) {
      p.arm_fwd[side] = (60 * load + 110 * push) * (1 - settle) * a;
      p.elbow[side] = 5 + 110 * load * (1 - push) + 10 * push * (1 - settle);
      p.arm_abd[side] = 80 - 10 * push * (1 - settle);
    }
    p.knee = 40 * load;
    p.lift = 0.12 * bell((s - 0.45) / 0.25) * a;
  } else if (action == "golf_swing") {
    // Address, backswing, downswing through the ball, follow-through.
    const double back = smooth(s / 0.4), through = smooth((s - 0.45) / 0.2), settle = smooth((s - 0.8) / 0.2);
    const double turn = (-85 * back + 185 * through) * (1 - settle) * a;
    const double address = std::min(1.0, 5 * b);
    p.spine_pitch = 30 * address;
    p.chest_yaw = 0.6 * turn;
    p.spine_yaw = 0.2 * turn;
    for (int side = 0; side < 2; ++side) {
      p.arm_fwd[side] = (35 + 40 * std::abs(std::sin(turn * kDeg))) * address;
      p.arm_yaw[side] = (side == 1 ? -20 : 20) * address + 0.5 * turn;
      p.elbow[side] = 10 + 30 * back * (1 - through);
    }
    p.knee = 20 * address;
  } else {
    throw InvalidArgument("unknown demo action '" + action + "'");
  }
  return p;
}

Pose blend(const Pose& x, const Pose& y, double w) {
  Pose o;
  auto mix = [&](double a, double b) { return (1 - w) * a + w * b; };
  o.spine_yaw = mix(x.spine_yaw, y.spine_yaw);
  o.spine_pitch = mix(x.spine_pitch, y.spine_pitch);
  o.chest_yaw = mix(x.chest_yaw, y.chest_yaw);
  o.breath = mix(x.breath, y.breath);
  for (int i = 0; i < 2; ++i) {
    o.arm_abd[i] = mix(x.arm_abd[i], y.arm_abd[i]);
    o.arm_fwd[i] = mix(x.arm_fwd[i], y.arm_fwd[i]);
    o.arm_yaw[i] = mix(x.arm_yaw[i], y.arm_yaw[i]);
    o.elbow[i] = mix(x.elbow[i], y.elbow[i]);
  }
  o.knee = mix(x.knee, y.knee);
  o.lift = mix(x.lift, y.lift);
  return o;
}

void apply(const Skeleton& sk, const Pose& p, Motion& m, int f, double sway) {
  auto set = [&](const char* joint, const Eigen::Quaterniond& q) { m.rotation(f, sk.find(joint)) = q.normalized(); };
  set("hips", ry(p.spine_yaw + sway));
  set("spine", rx(p.spine_pitch + p.breath));
  set("chest", ry(p.chest_yaw) * rx(0.5 * p.breath));
  // Left arm points +X at rest, right arm -X: abduction about Z has opposite signs.
  set("left_arm", ry(-p.arm_yaw[0]) * rx(-p.arm_fwd[0]) * rz(-p.arm_abd[0]));
  set("right_arm", ry(p.arm_yaw[1]) * rx(-p.arm_fwd[1]) * rz(p.arm_abd[1]));
  set("left_forearm", ry(-p.elbow[0]));
  set("right_forearm", ry(p.elbow[1]));
  set("left_upleg", rx(-0.5 * p.knee));
  set("right_upleg", rx(-0.5 * p.knee));
  set("left_leg", rx(p.knee));
  set("right_leg", rx(p.knee));
  set("left_foot", rx(-0.5 * p.knee));
  set("right_foot", rx(-0.5 * p.knee));
  // Bent knees lower the hips: two segments of 0.44 m and 0.43 m.
  const double drop = 0.435 * 2 * (1 - std::cos(0.5 * p.knee * kDeg));
  m.translation(f, 0) = Eigen::Vector3d(0, p.lift - drop, 0);
}

SensorStream wii_like(const SensorStream& virt, const std::string& name, double rate, double offset,
                      SeededRandom& rng) {
  // The sensor's sample i is taken at motion time i / rate + offset.
  std::vector<double> times;
  const double end = virt.times_s.back();
  for (int i = 0;; ++i) {
    const double t = i / rate + offset;
    if (t > end) break;
    if (t >= 0) times.push_back(t);
  }
  SensorStream s = resample(virt, times);
  s.name = name;
  s.site = name;
  // 9 bits over +-3 g: 511 levels, -255 .. 255 steps; the converter saturates beyond them.
  const double step = 6.0 / 511.0;
  for (auto& a : s.acc_g)
    for (int k = 0; k < 3; ++k)
      a[k] = std::clamp(std::round((a[k] + 0.015 * rng.normal()) / step), -255.0, 255.0) * step;
  for (double& t : s.times_s) t -= offset;  // the sensor's own clock
  classify_sample_times(s);
  return s;
}

DemoTake build_take(const std::string& name, bool is_default, int kind, const DemoOptions& o, SeededRandom& rng) {
  const Skeleton sk = performer();
  const double gen_rate = 120.0;  // generated finely, written at motion_rate_hz
  struct Segment {
    double start, duration, amplitude;
  };
  std::vector<Segment> reps;
  double t = 1.0 + rng.uniform(0, 0.3);  // still start, for default-pose detection
  if (!is_default) {
    const double base = name == "basketball_dribble"                               ? 2.4
                        : name.rfind("curl", 0) == 0 || name.rfind("lift", 0) == 0 ? 1.8
                                                                                   : 2.0;
    for (int r = 0; r < o.repetitions; ++r) {
      const double dur = base * rng.uniform(0.85, 1.15);
      reps.push_back({t, dur, rng.uniform(0.9, 1.1)});
      t += dur + rng.uniform(0.5, 0.9);
    }
  } else {
    t = 6.0;
  }
  const double total = t + 0.8;
  const int frames = static_cast<int>(total * gen_rate);
  Motion m(frames, sk.size(), gen_rate);
  const double sway_phase = rng.uniform(0, 2 * M_PI);
  for (int f = 0; f < frames; ++f) {
    const double time = f / gen_rate;
    Pose p = neutral(is_default ? kind : 0);
    for (const Segment& s : reps) {
      const double phase = (time - s.start) / s.duration;
      if (phase > 0 && phase < 1) {
        // Ease in and out of the neutral pose at the ends of the repetition.
        const double w = std::min(1.0, std::min(phase, 1 - phase) / 0.08);
        p = blend(p, action_pose(name, phase, s.amplitude), w);
      }
    }
    p.breath = 1.0 * std::sin(2 * M_PI * 0.25 * time + sway_phase);
    apply(sk, p, m, f, 0.8 * std::sin(2 * M_PI * 0.1 * time + sway_phase));
  }
  DemoTake out;
  out.take.name = "demo_" + name;
  out.take.format = "bvh";
  out.take.skeleton = sk;
  out.sensor_offset_s = rng.uniform(0.03, 0.15);
  for (const char* site : {"left_forearm", "right_forearm"}) {
    VirtualSensorSpec spec;
    spec.site = site;
    const SensorStream v = virtual_accelerometer(sk, m, spec);
    out.take.sensors.push_back(wii_like(v, site, o.sensor_rate_hz, out.sensor_offset_s, rng));
  }
  out.take.motion = resample(m, o.motion_rate_hz);
  const double r = o.motion_rate_hz;
  if (is_default) {
    out.take.labels.push_back({name, 0, out.take.motion->frames});
  } else {
    for (const Segment& s : reps)
      out.take.labels.push_back({name, static_cast<int>(std::lround(s.start * r)),
                                 static_cast<int>(std::lround((s.start + s.duration) * r))});
  }
  out.take.metadata["performer"] = "demo";
  out.take.metadata["repetitions"] = std::to_string(is_default ? 1 : o.repetitions);
  return out;
}

}  // namespace

const std::vector<std::string>& action_names() {
  static const std::vector<std::string> names = {"curl_right",         "curl_left",       "lift_right",
                                                 "lift_left",          "tennis_forehand", "tennis_serve",
                                                 "basketball_dribble", "basketball_shot", "golf_swing"};
  return names;
}

const std::vector<std::string>& default_pose_names() {
  static const std::vector<std::string> names = {"default_arms_down", "default_arms_forward", "default_hands_on_hips"};
  return names;
}

Skeleton performer() {
  Skeleton s;
  s.name = "demo_performer";
  auto add = [&](const char* name, const char* parent, const Eigen::Vector3d& offset, bool end = false) {
    Joint j;
    j.name = name;
    j.parent = parent ? s.find(parent) : -1;
    j.offset = offset;
    j.end_site = end;
    if (!end) j.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
    if (!parent) j.channels.insert(j.channels.begin(), {Channel::Xposition, Channel::Yposition, Channel::Zposition});
    s.joints.push_back(j);
  };
  // Depth-first, as a BVH file lists them.
  add("hips", nullptr, {0, 0.95, 0});
  add("spine", "hips", {0, 0.10, 0});
  add("chest", "spine", {0, 0.20, 0});
  add("neck", "chest", {0, 0.22, 0});
  add("head", "neck", {0, 0.10, 0});
  add("head_End", "head", {0, 0.18, 0}, true);
  for (const auto& [side, sx] : {std::pair{"left", 1.0}, std::pair{"right", -1.0}}) {
    const std::string p = side;
    add((p + "_shoulder").c_str(), "chest", {sx * 0.04, 0.18, 0});
    add((p + "_arm").c_str(), (p + "_shoulder").c_str(), {sx * 0.14, 0, 0});
    add((p + "_forearm").c_str(), (p + "_arm").c_str(), {sx * 0.28, 0, 0});
    add((p + "_hand").c_str(), (p + "_forearm").c_str(), {sx * 0.25, 0, 0});
    add((p + "_hand_End").c_str(), (p + "_hand").c_str(), {sx * 0.12, 0, 0}, true);
  }
  for (const auto& [side, sx] : {std::pair{"left", 1.0}, std::pair{"right", -1.0}}) {
    const std::string p = side;
    add((p + "_upleg").c_str(), "hips", {sx * 0.10, -0.03, 0});
    add((p + "_leg").c_str(), (p + "_upleg").c_str(), {0, -0.44, 0});
    add((p + "_foot").c_str(), (p + "_leg").c_str(), {0, -0.43, 0});
    add((p + "_toe").c_str(), (p + "_foot").c_str(), {0, -0.05, 0.12});
    add((p + "_toe_End").c_str(), (p + "_toe").c_str(), {0, 0, 0.06}, true);
  }
  s.validate();
  return s;
}

std::vector<DemoTake> generate(const DemoOptions& o) {
  if (o.repetitions < 1 || o.repetitions > 100) throw InvalidArgument("demo repetitions must lie in 1..100");
  SeededRandom rng(o.seed);
  std::vector<DemoTake> out;
  for (const auto& a : action_names()) out.push_back(build_take(a, false, 0, o, rng));
  for (std::size_t k = 0; k < default_pose_names().size(); ++k)
    out.push_back(build_take(default_pose_names()[k], true, static_cast<int>(k), o, rng));
  return out;
}

std::vector<DemoTake> split_repetitions(const DemoTake& d, double margin_s) {
  const Take& t = d.take;
  std::vector<DemoTake> out;
  if (!t.motion || t.labels.empty()) return out;
  const double rate = t.motion->rate_hz;
  const int margin = static_cast<int>(std::lround(margin_s * rate));
  for (std::size_t r = 0; r < t.labels.size(); ++r) {
    const Label& l = t.labels[r];
    const int before = r == 0 ? l.begin : (l.begin - t.labels[r - 1].end) / 2;
    const int after = r + 1 == t.labels.size() ? t.motion->frames - l.end : (t.labels[r + 1].begin - l.end) / 2;
    const int first = std::max(0, l.begin - std::min(margin, before));
    const int last = std::min(t.motion->frames, l.end + std::min(margin, after));
    DemoTake p;
    p.sensor_offset_s = d.sensor_offset_s;
    Take& c = p.take;
    c.name = fmt::format("{}_r{}", t.name, r + 1);
    c.format = t.format;
    c.skeleton = t.skeleton;
    Motion m(last - first, t.motion->joints, rate);
    for (int f = first; f < last; ++f)
      for (int j = 0; j < m.joints; ++j) {
        m.rotation(f - first, j) = t.motion->rotation(f, j);
        m.translation(f - first, j) = t.motion->translation(f, j);
      }
    c.motion = std::move(m);
    // Sensor samples whose motion time (sensor time + offset) falls in the cut, on the cut's clock.
    const double t0 = first / rate, t1 = last / rate;
    for (const auto& s : t.sensors) {
      SensorStream cs;
      cs.name = s.name;
      cs.site = s.site;
      for (int i = 0; i < s.samples(); ++i) {
        const double tm = s.times_s[ix(i)] + d.sensor_offset_s;
        if (tm < t0 || tm >= t1) continue;
        cs.times_s.push_back(s.times_s[ix(i)] - t0);
        cs.acc_g.push_back(s.acc_g[ix(i)]);
      }
      classify_sample_times(cs);
      c.sensors.push_back(std::move(cs));
    }
    c.labels.push_back({l.name, l.begin - first, l.end - first});
    c.metadata = t.metadata;
    c.metadata["repetition"] = std::to_string(r + 1);
    out.push_back(std::move(p));
  }
  return out;
}

std::filesystem::path write_demo(const std::filesystem::path& dir, const DemoOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw ParseError(dir.string(), {}, "cannot create the folder: " + ec.message());
  std::string manifest = o.split_repetitions
                             ? "take,action,motion,sensor,sensor_site,labels,performer,repetition,true_offset_s\n"
                             : "take,action,motion,sensor,sensor_site,labels,performer,repetitions,true_offset_s\n";
  std::vector<DemoTake> takes;
  for (DemoTake& d : generate(o)) {
    const bool held = d.take.metadata.at("repetitions") == "1" && d.take.labels.size() == 1 &&
                      std::find(default_pose_names().begin(), default_pose_names().end(), d.take.labels.front().name) !=
                          default_pose_names().end();
    if (!o.split_repetitions || held) {
      if (o.split_repetitions) d.take.metadata["repetition"] = "0";
      takes.push_back(std::move(d));
    } else {
      for (auto& r : split_repetitions(d)) takes.push_back(std::move(r));
    }
  }
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  for (const DemoTake& d : takes) {
    const Take& t = d.take;
    files.emplace_back(dir / (t.name + ".bvh"), format_bvh(*t.skeleton, *t.motion, 1.0));
    std::string csv = "time_s";
    for (const auto& s : t.sensors) csv += fmt::format(",{0}_acc_x_g,{0}_acc_y_g,{0}_acc_z_g", s.name);
    csv += "\n";
    const std::size_t n = std::min(t.sensors[0].acc_g.size(), t.sensors[1].acc_g.size());
    for (std::size_t i = 0; i < n; ++i) {
      csv += fmt::format("{:.4f}", t.sensors[0].times_s[i]);
      for (const auto& s : t.sensors)
        csv += fmt::format(",{:.5f},{:.5f},{:.5f}", s.acc_g[i].x(), s.acc_g[i].y(), s.acc_g[i].z());
      csv += "\n";
    }
    files.emplace_back(dir / (t.name + ".accel.csv"), std::move(csv));
    std::string labels;
    for (const Label& l : t.labels)
      labels += fmt::format("{}{}:{}-{}", labels.empty() ? "" : ";", l.name, l.begin, l.end);
    manifest += fmt::format("{},{},{}.bvh,{}.accel.csv,,{},{},{},{:.6f}\n", t.name, t.labels.front().name, t.name,
                            t.name, labels, t.metadata.at("performer"),
                            t.metadata.at(o.split_repetitions ? "repetition" : "repetitions"), d.sensor_offset_s);
  }
  files.emplace_back(dir / "manifest.csv", std::move(manifest));

  // Nothing is written while a file there differs from what the demo would put in its place.
  std::vector<std::string> changed;
  for (const auto& [path, content] : files) {
    if (std::filesystem::symlink_status(path, ec).type() == std::filesystem::file_type::not_found) continue;
    std::string old;
    try {
      old = read_file(path);
    } catch (const ParseError&) {
      old = std::string(1, '\0');  // a folder, device or unreadable file: never the same
    }
    if (old != content) changed.push_back(path.filename().string());
  }
  if (!changed.empty() && !o.replace_changed)
    throw InvalidArgument(
        fmt::format("{}: already holds {} file(s) the demo would change ({}{}); choose an empty "
                    "folder or give --force to replace them",
                    dir.string(), changed.size(), changed.front(),
                    changed.size() > 1 ? fmt::format(" and {} more", changed.size() - 1) : ""));
  for (const auto& [path, content] : files) write_file_atomic(path, content);
  return dir / "manifest.csv";
}

}  // namespace mg::demo
