#include "core/database/database.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/database/take_sync.h"
#include "core/sensors/filter.h"
#include "core/sensors/resample.h"

namespace mg {
namespace {

std::vector<std::string> point_names_of(const Take& t) {
  std::vector<std::string> names;
  if (t.skeleton) {
    for (const Joint& j : t.skeleton->joints)
      if (!j.end_site) names.push_back(j.name);
  } else if (t.markers) {
    for (const auto& n : t.markers->names) {
      const auto colon = n.rfind(':');
      names.push_back(colon == std::string::npos ? n : n.substr(colon + 1));
    }
  }
  return names;
}

bool has_point(const Take& t, const std::string& name) {
  return (t.skeleton && t.skeleton->find(name) >= 0) || (t.markers && t.markers->find(name) >= 0);
}

// Positions of the named points at the given times (seconds from the take's start).
std::vector<Eigen::Vector3f> cloud_at(const Take& t, const DatabaseTake& dt, const std::vector<std::string>& points,
                                      double rate) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(static_cast<std::size_t>(dt.frames) * points.size());
  if (dt.motion) {
    std::vector<int> idx;
    idx.reserve(points.size());
    for (const auto& p : points) idx.push_back(dt.skeleton->find(p));
    for (int f = 0; f < dt.frames; ++f) {
      const WorldPose pose = forward_kinematics(*dt.skeleton, *dt.motion, f);
      for (int j : idx) out.push_back(pose.positions[ix(j)].cast<float>());
    }
    return out;
  }
  const MarkerSet& ms = *t.markers;
  std::vector<std::vector<Eigen::Vector3d>> tracks;
  std::vector<double> times(static_cast<std::size_t>(dt.frames));
  for (int f = 0; f < dt.frames; ++f) times[ix(f)] = f / rate;
  for (const auto& p : points) {
    const int m = ms.find(p);
    std::vector<double> tt, x, y, z;
    for (int f = 0; f < ms.frames; ++f) {
      if (!ms.valid(f, m)) continue;  // gaps are bridged by the interpolation
      tt.push_back(f / ms.rate_hz);
      x.push_back(ms.at(f, m).x());
      y.push_back(ms.at(f, m).y());
      z.push_back(ms.at(f, m).z());
    }
    if (tt.empty()) throw InvalidArgument("take '" + t.name + "': marker '" + p + "' has no valid sample");
    const auto X = interpolate(tt, x, times), Y = interpolate(tt, y, times), Z = interpolate(tt, z, times);
    std::vector<Eigen::Vector3d> track;
    for (std::size_t k = 0; k < times.size(); ++k) track.emplace_back(X[k], Y[k], Z[k]);
    tracks.push_back(std::move(track));
  }
  for (int f = 0; f < dt.frames; ++f)
    for (const auto& tr : tracks) out.push_back(tr[ix(f)].cast<float>());
  return out;
}

}  // namespace

int Database::take_of(int frame) const {
  const auto it =
      std::upper_bound(takes.begin(), takes.end(), frame, [](int f, const DatabaseTake& t) { return f < t.first; });
  return static_cast<int>(it - takes.begin()) - 1;
}

std::vector<std::pair<int, int>> Database::point_bones(int take) const {
  std::vector<std::pair<int, int>> bones;
  if (take < 0 || take >= static_cast<int>(takes.size())) return bones;
  const auto& skeleton = takes[ix(take)].skeleton;
  if (!skeleton) return bones;
  std::vector<int> point_of_joint(static_cast<std::size_t>(skeleton->size()), -1);
  for (int p = 0; p < point_count(); ++p) {
    const int joint = skeleton->find(points[ix(p)]);
    if (joint >= 0) point_of_joint[ix(joint)] = p;
  }
  for (int joint = 0; joint < skeleton->size(); ++joint) {
    const int p = point_of_joint[ix(joint)];
    if (p < 0) continue;
    for (int up = skeleton->joints[ix(joint)].parent; up >= 0; up = skeleton->joints[ix(up)].parent)
      if (point_of_joint[ix(up)] >= 0) {
        bones.emplace_back(point_of_joint[ix(up)], p);
        break;
      }
  }
  return bones;
}

std::vector<int> Database::take_per_frame() const {
  std::vector<int> out(static_cast<std::size_t>(frames), 0);
  for (std::size_t t = 0; t < takes.size(); ++t)
    std::fill(out.begin() + takes[t].first, out.begin() + takes[t].first + takes[t].frames, static_cast<int>(t));
  return out;
}

std::vector<int> Database::label_per_frame(const std::vector<std::string>& names) const {
  std::vector<int> out(static_cast<std::size_t>(frames), -1);
  for (const auto& l : labels) {
    const auto it = std::find(names.begin(), names.end(), l.name);
    if (it == names.end()) continue;
    const int id = static_cast<int>(it - names.begin());
    for (int f = std::max(0, l.begin); f < std::min(frames, l.end); ++f) out[ix(f)] = id;
  }
  return out;
}

Database build_database(const std::vector<Take>& takes, const std::vector<TakeEntry>& entries,
                        const DatabaseParams& params, const std::function<bool(std::size_t, std::size_t)>& progress) {
  if (takes.size() != entries.size()) throw InvalidArgument("takes and project entries differ in number");
  if (!(params.rate_hz > 0)) throw InvalidArgument("database rate must be positive");
  Database db;
  db.rate_hz = params.rate_hz;
  if (takes.empty()) return db;

  // The point cloud: the user's choice, or every joint/marker name all takes share.
  db.points = params.points;
  if (db.points.empty()) {
    for (const auto& n : point_names_of(takes.front()))
      if (std::all_of(takes.begin(), takes.end(), [&](const Take& t) { return has_point(t, n); }))
        db.points.push_back(n);
    if (db.points.empty()) throw InvalidArgument("the takes share no joint or marker name for the point cloud");
  }
  for (const auto& t : takes)
    for (const auto& p : db.points)
      if (!has_point(t, p)) throw InvalidArgument("take '" + t.name + "' has no joint or marker '" + p + "'");
  db.weights.assign(db.points.size(), 1.0f);
  if (!params.point_weights.empty()) {
    if (params.point_weights.size() != db.points.size()) throw InvalidArgument("point_weights must match points");
    for (std::size_t i = 0; i < db.points.size(); ++i) db.weights[i] = static_cast<float>(params.point_weights[i]);
  }
  for (const auto& e : entries)
    for (const auto& s : e.sensors)
      if (!s.site.empty() && std::find(db.sensor_sites.begin(), db.sensor_sites.end(), s.site) == db.sensor_sites.end())
        db.sensor_sites.push_back(s.site);

  for (std::size_t ti = 0; ti < takes.size(); ++ti) {
    const Take& t = takes[ti];
    const TakeEntry& e = entries[ti];
    DatabaseTake dt;
    dt.name = t.name;
    dt.first = db.frames;
    // Whole frames in the duration; the 1e-3 absorbs rates read from rounded frame times
    // ("Frame Time: .0333333"), which would otherwise lose the last frame.
    dt.frames = std::max(1, static_cast<int>(std::floor(t.duration_s() * params.rate_hz + 1e-3)));
    if (t.skeleton && t.motion) {
      dt.skeleton = *t.skeleton;
      dt.motion = resample(*t.motion, params.rate_hz);
      dt.frames = std::min(dt.frames, dt.motion->frames);
    }
    const auto cloud = cloud_at(t, dt, db.points, params.rate_hz);
    db.clouds.insert(db.clouds.end(), cloud.begin(), cloud.end());

    std::vector<double> times(static_cast<std::size_t>(dt.frames));
    for (int f = 0; f < dt.frames; ++f) times[ix(f)] = f / params.rate_hz;
    const std::size_t ns = db.sensor_sites.size();
    std::vector<Eigen::Vector3f> frames(static_cast<std::size_t>(dt.frames) * ns, Eigen::Vector3f::Zero());
    std::vector<SensorSource> source(frames.size(), SensorSource::missing);
    std::vector<Eigen::Vector3f> gyro(frames.size(), Eigen::Vector3f::Zero());
    std::vector<std::uint8_t> gyro_ok(frames.size(), 0);
    for (std::size_t si = 0; si < ns; ++si) {
      const std::string& site = db.sensor_sites[si];
      const SensorEntry* se = nullptr;
      for (const auto& s : e.sensors)
        if (s.site == site) se = &s;
      const SensorStream* measured = nullptr;
      if (se)
        for (const auto& s : t.sensors)
          if (s.name == se->name) measured = &s;
      SensorStream values;
      SensorSource src = SensorSource::missing;
      if (measured && measured->samples() > 1) {
        SensorStream m = apply_sync(*measured, se->sync.offset_s, se->sync.rate_ratio);
        const double cutoff = std::min(kDefaultCutoffHz, 0.45 * params.rate_hz);
        if (m.rate_hz > 2.0 * cutoff && m.samples() > 3) {
          const LowPass lp = butterworth_lowpass(cutoff, m.rate_hz, kDefaultOrder);
          m.acc_g = filter_zero_phase(lp, m.acc_g);
          if (m.has_gyro()) m.gyro_dps = filter_zero_phase(lp, m.gyro_dps);
        }
        values = resample(m, times);
        src = SensorSource::measured;
      } else if (params.fill_missing_sensors && has_point(t, site)) {
        values = resample(virtual_sensor(t, site), times);
        src = SensorSource::virtual_signal;
      }
      if (src == SensorSource::missing) continue;
      for (int f = 0; f < dt.frames; ++f) {
        frames[ix(f) * ns + si] = values.acc_g[ix(f)].cast<float>();
        source[ix(f) * ns + si] = src;
        if (values.has_gyro()) {
          gyro[ix(f) * ns + si] = (values.gyro_dps[ix(f)] * (std::numbers::pi / 180.0)).cast<float>();
          gyro_ok[ix(f) * ns + si] = 1;
        }
      }
    }
    db.sensor_frames.insert(db.sensor_frames.end(), frames.begin(), frames.end());
    db.sensor_source.insert(db.sensor_source.end(), source.begin(), source.end());
    db.sensor_gyro.insert(db.sensor_gyro.end(), gyro.begin(), gyro.end());
    db.gyro_measured.insert(db.gyro_measured.end(), gyro_ok.begin(), gyro_ok.end());
    const double scale = t.rate_hz() > 0 ? params.rate_hz / t.rate_hz() : 1.0;
    for (const Label& l : e.labels) {
      const int b = std::clamp(static_cast<int>(std::lround(l.begin * scale)), 0, dt.frames);
      const int en = std::clamp(static_cast<int>(std::lround(l.end * scale)), b, dt.frames);
      db.labels.push_back({l.name, dt.first + b, dt.first + en});
    }
    db.frames += dt.frames;
    db.takes.push_back(std::move(dt));
    if (progress && !progress(ti + 1, takes.size())) break;
  }
  return db;
}

bool Database::gyro_everywhere() const {
  return !gyro_measured.empty() &&
         std::all_of(gyro_measured.begin(), gyro_measured.end(), [](std::uint8_t m) { return m != 0; });
}

Database build_database(const Project& project, const std::function<bool(std::size_t, std::size_t)>& progress) {
  std::vector<Take> takes;
  takes.reserve(project.takes.size());
  for (const auto& e : project.takes) takes.push_back(load_take(e));
  return build_database(takes, project.takes, project.database, progress);
}

}  // namespace mg
