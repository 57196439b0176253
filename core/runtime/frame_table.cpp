#include "core/runtime/frame_table.h"

#include <algorithm>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {

namespace {

// Variance about its mean of a signal over the window ending at frame j (clamped to its take).
template <typename Signal>
double window_variance(const Signal& signal, int first, int j, int W) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < W; ++i) mean += signal(std::max(first, j - i)).template cast<double>();
  mean /= W;
  double var = 0;
  for (int i = 0; i < W; ++i) var += (signal(std::max(first, j - i)).template cast<double>() - mean).squaredNorm();
  return var / W;
}

}  // namespace

std::vector<Eigen::Vector3f> rest_gravity(const MotionGraph& g, const Database& db) {
  // Gravity at the default pose: the database's sensors over the first ring (else all frames).
  const int S = db.sensor_count();
  int a = 0, b = db.frames;
  if (!g.rings.empty()) a = g.rings.front().first, b = a + g.rings.front().length;
  std::vector<Eigen::Vector3f> out(static_cast<std::size_t>(S), Eigen::Vector3f::Zero());
  if (b <= a) return out;
  for (int s = 0; s < S; ++s) {
    for (int f = a; f < b; ++f) out[ix(s)] += db.sensor(f, s);
    out[ix(s)] /= static_cast<float>(b - a);
  }
  return out;
}

FrameTable make_frame_table(const MotionGraph& g, const Database& db, const MatchParams& params, int W) {
  FrameTable t;
  const auto N = static_cast<std::size_t>(db.frames);
  const int S = db.sensor_count();
  auto at = [](int f) { return static_cast<std::size_t>(f); };

  // Motion classes: the labels over frames, else the takes.
  t.take = db.take_per_frame();
  t.take_first.resize(N);
  for (std::size_t f = 0; f < N; ++f) t.take_first[f] = db.takes[ix(t.take[f])].first;
  // The motions, numbered in the order their labels first appear; the fillers apart.
  std::vector<std::string> motions;
  for (const auto& l : db.labels)
    if (std::find(params.fillers.begin(), params.fillers.end(), l.name) == params.fillers.end() &&
        std::find(motions.begin(), motions.end(), l.name) == motions.end())
      motions.push_back(l.name);
  t.motion = db.label_per_frame(motions);
  const std::vector<int> filler = db.label_per_frame(params.fillers);
  t.filler.assign(N, 0);
  for (std::size_t f = 0; f < N; ++f) t.filler[f] = filler[f] >= 0;
  for (const auto& name : params.fillers)
    if (std::none_of(db.labels.begin(), db.labels.end(), [&](const Label& l) { return l.name == name; }))
      throw InvalidArgument(fmt::format("filler '{}' is not a label of the database", name));
  t.classes = static_cast<int>(motions.size());
  if (t.classes == 0 && !params.fillers.empty())
    throw InvalidArgument("every label of the database is a filler: there is no motion to start");
  if (t.classes == 0) {
    t.motion = t.take;
    t.classes = static_cast<int>(db.takes.size());
  }
  for (const auto& r : g.rings)
    for (int f = r.first; f < r.first + r.length; ++f) t.motion[at(f)] = -1, t.filler[at(f)] = 0;

  t.rest_gravity = rest_gravity(g, db);

  // Database windows that are still (acceleration RMS deviation under still_g) are rest; each
  // window's variance scales the novelty gate.
  t.moving.assign(N, 1);
  std::vector<std::uint8_t> at_onset(N, 0);  // the window reaches the onset level
  t.variance_acc.assign(N, 0.f);
  t.variance_full.assign(N, 0.f);
  const bool rates = db.gyro_everywhere();
  const double wgyro = std::max(0.0, params.gyro_weight);
  for (int j = 0; j < db.frames; ++j) {
    const int first = t.take_first[at(j)];
    double worst = 0, acc = 0, rate = 0;
    for (int s = 0; s < S; ++s) {
      const double va = window_variance([&](int f) { return db.sensor(f, s); }, first, j, W);
      worst = std::max(worst, va);
      acc += va;
      if (rates) rate += window_variance([&](int f) { return db.gyro(f, s); }, first, j, W);
    }
    t.moving[at(j)] = worst >= params.still_g * params.still_g;
    at_onset[at(j)] = worst >= params.onset_g * params.onset_g;
    t.variance_acc[at(j)] = static_cast<float>(acc / S);
    t.variance_full[at(j)] = static_cast<float>((acc + wgyro * rate) / S);
  }
  // Each recorded motion's clock, counted as the input's is: from the frame whose window reaches
  // the onset level (so every repetition in a take has its own). Frames below the level count
  // down to the next onset in their take (minus infinity after the last).
  t.since_onset.assign(N, -std::numeric_limits<float>::infinity());
  for (const auto& take : db.takes) {
    const int end = take.first + take.frames;
    auto on = [&](int f) { return at_onset[at(f)] != 0; };
    for (int f = take.first, onset = -1; f < end; ++f) {
      onset = !on(f) ? -1 : onset < 0 ? f : onset;
      if (onset >= 0) t.since_onset[at(f)] = static_cast<float>((f - onset) / db.rate_hz);
    }
    for (int f = end - 1, next = -1; f >= take.first; --f) {
      if (on(f))
        next = f;  // below the level, next is the first frame of the run that follows
      else if (next >= 0)
        t.since_onset[at(f)] = static_cast<float>((f - next) / db.rate_hz);
    }
  }
  return t;
}

}  // namespace mg
