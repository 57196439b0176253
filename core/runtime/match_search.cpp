#include "core/runtime/match_search.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "core/base/error.h"

namespace mg {

namespace {
constexpr int kExactEvery = 4096;  // steps between exact recomputations of the running sums
}

MatchSearch::MatchSearch(const MotionGraph& graph, const Database& db, MatchParams params) : g_(graph), db_(db), params_(params) {
  if (params_.window_s <= 0 || params_.horizon_s <= 0) throw InvalidArgument("window and horizon must be positive");
  if (params_.hold < 1 || params_.hold_min < 1) throw InvalidArgument("hold and hold_min must be at least one frame");
  if (!(params_.evidence >= 0)) throw InvalidArgument("evidence must not be negative");
  if (!(params_.fit >= 0)) throw InvalidArgument("fit must not be negative");
  if (!(params_.stability >= 0 && params_.stability <= 1)) throw InvalidArgument("stability must lie in [0, 1]");
  if (!(params_.phase_s >= 0) || !(params_.start_within_s >= 0) || !(params_.start_after_s >= 0))
    throw InvalidArgument("phase_s, start_within_s and start_after_s must not be negative");
  GraphWays w = search_ways(g_, db_);
  ways_ = std::move(w.ways);
  clip_out_ = std::move(w.clip_out);
  W_ = std::max(1, static_cast<int>(std::lround(params_.window_s * db_.rate_hz)));
  H_ = std::max(1, static_cast<int>(std::lround(params_.horizon_s * db_.rate_hz)));
  S_ = db_.sensor_count();
  still_frames_ = std::max(1, static_cast<int>(std::lround(params_.still_s * db_.rate_hz)));

  // Motion classes: the labels over frames, else the takes.
  const auto N = static_cast<std::size_t>(db_.frames);
  frame_label_.assign(N, -1);
  frame_take_.assign(N, 0);
  take_first_.assign(N, 0);
  for (std::size_t t = 0; t < db_.takes.size(); ++t)
    for (int f = db_.takes[t].first; f < db_.takes[t].first + db_.takes[t].frames; ++f) {
      frame_take_[static_cast<std::size_t>(f)] = static_cast<int>(t);
      take_first_[static_cast<std::size_t>(f)] = db_.takes[t].first;
    }
  std::map<std::string, int> ids;
  filler_.assign(N, 0);
  std::set<std::string> fillers_seen;
  for (const auto& l : db_.labels) {
    if (std::find(params_.fillers.begin(), params_.fillers.end(), l.name) != params_.fillers.end()) {
      fillers_seen.insert(l.name);
      for (int f = std::max(0, l.begin); f < std::min(db_.frames, l.end); ++f) filler_[static_cast<std::size_t>(f)] = 1;
      continue;
    }
    const auto [it, added] = ids.emplace(l.name, static_cast<int>(ids.size()));
    for (int f = std::max(0, l.begin); f < std::min(db_.frames, l.end); ++f) frame_label_[static_cast<std::size_t>(f)] = it->second;
  }
  for (const auto& name : params_.fillers)
    if (!fillers_seen.count(name)) throw InvalidArgument(fmt::format("filler '{}' is not a label of the database", name));
  classes_ = static_cast<int>(ids.size());
  if (classes_ == 0 && !params_.fillers.empty()) throw InvalidArgument("every label of the database is a filler: there is no motion to start");
  if (classes_ == 0) {
    frame_label_ = frame_take_;
    classes_ = static_cast<int>(db_.takes.size());
  }
  for (const auto& r : g_.rings)
    for (int f = r.first; f < r.first + r.length; ++f) frame_label_[static_cast<std::size_t>(f)] = -1, filler_[static_cast<std::size_t>(f)] = 0;

  // Gravity at the default pose: the database's sensors over the first ring (else all frames).
  int a = 0, b = db_.frames;
  if (!g_.rings.empty()) a = g_.rings.front().first, b = a + g_.rings.front().length;
  rest_gravity_.assign(static_cast<std::size_t>(S_), Eigen::Vector3f::Zero());
  for (int s = 0; s < S_; ++s) {
    for (int f = a; f < b; ++f) rest_gravity_[static_cast<std::size_t>(s)] += db_.sensor(f, s);
    rest_gravity_[static_cast<std::size_t>(s)] /= static_cast<float>(b - a);
  }

  if (!g_.rings.empty()) ring_node_ = g_.rings.front().nodes.front();
  // Database windows that are still (acceleration RMS deviation under still_g) are rest; each
  // window's variance scales the novelty gate.
  moving_.assign(N, 1);
  std::vector<std::uint8_t> at_onset(N, 0);  // the window reaches the onset level
  variance_acc_.assign(N, 0.f);
  variance_full_.assign(N, 0.f);
  const bool rates = db_.gyro_everywhere();
  const double wgyro = std::max(0.0, params_.gyro_weight);
  for (int j = 0; j < db_.frames; ++j) {
    const int first = take_first_[static_cast<std::size_t>(j)];
    double worst = 0, acc = 0, rate = 0;
    for (int s = 0; s < S_; ++s) {
      auto spread = [&](auto signal) {
        Eigen::Vector3d mean = Eigen::Vector3d::Zero();
        for (int i = 0; i < W_; ++i) mean += signal(std::max(first, j - i)).template cast<double>();
        mean /= W_;
        double var = 0;
        for (int i = 0; i < W_; ++i) var += (signal(std::max(first, j - i)).template cast<double>() - mean).squaredNorm();
        return var / W_;
      };
      const double va = spread([&](int f) { return db_.sensor(f, s); });
      worst = std::max(worst, va);
      acc += va;
      if (rates) rate += spread([&](int f) { return db_.gyro(f, s); });
    }
    moving_[static_cast<std::size_t>(j)] = worst >= params_.still_g * params_.still_g;
    at_onset[static_cast<std::size_t>(j)] = worst >= params_.onset_g * params_.onset_g;
    variance_acc_[static_cast<std::size_t>(j)] = static_cast<float>(acc / S_);
    variance_full_[static_cast<std::size_t>(j)] = static_cast<float>((acc + wgyro * rate) / S_);
  }
  // Each recorded motion's clock, counted as the input's is in step(): from the frame whose window
  // reaches the onset level (so every repetition in a take has its own). Frames below the level
  // count down to the next onset in their take (minus infinity after the last).
  since_onset_.assign(N, -std::numeric_limits<float>::infinity());
  for (const auto& take : db_.takes) {
    const int end = take.first + take.frames;
    auto on = [&](int f) { return at_onset[static_cast<std::size_t>(f)] != 0; };
    for (int f = take.first, onset = -1; f < end; ++f) {
      onset = !on(f) ? -1 : onset < 0 ? f : onset;
      if (onset >= 0) since_onset_[static_cast<std::size_t>(f)] = static_cast<float>((f - onset) / db_.rate_hz);
    }
    for (int f = end - 1, next = -1; f >= take.first; --f) {
      if (on(f)) next = f;  // below the level, next is the first frame of the run that follows
      else if (next >= 0) since_onset_[static_cast<std::size_t>(f)] = static_cast<float>((f - next) / db_.rate_hz);
    }
  }
  // The database's signals at every tempo: copy frame k of a take stands for its frame k x rate.
  if (params_.tempi.empty()) throw InvalidArgument("at least one tempo is needed");
  slow_tempo_ = *std::min_element(params_.tempi.begin(), params_.tempi.end());
  fast_tempo_ = *std::max_element(params_.tempi.begin(), params_.tempi.end());
  const bool gyro = db_.gyro_everywhere();
  for (double r : params_.tempi) {
    if (!(r >= 0.25 && r <= 4)) throw InvalidArgument("tempi must lie in [0.25, 4]");
    Tempo c;
    c.rate = r;
    c.of_frame.assign(N, 0);
    for (const auto& take : db_.takes) {
      const int first = c.frames;
      const int n = std::max(1, static_cast<int>(std::lround((take.frames - 1) / r)) + 1);
      for (int k = 0; k < n; ++k) {
        const double src = std::min<double>(k * r, take.frames - 1);
        const int f0 = static_cast<int>(src), f1 = std::min(f0 + 1, take.frames - 1);
        const float u = static_cast<float>(src - f0);
        for (int s = 0; s < S_; ++s) {
          const auto& a0 = db_.sensor(take.first + f0, s);
          c.acc_v.push_back(a0 + u * (db_.sensor(take.first + f1, s) - a0));
          c.gyro.push_back(gyro ? Eigen::Vector3f(db_.gyro(take.first + f0, s) + u * (db_.gyro(take.first + f1, s) - db_.gyro(take.first + f0, s)))
                                : Eigen::Vector3f::Zero());
        }
        c.first.push_back(first);
      }
      for (int f = 0; f < take.frames; ++f)
        c.of_frame[static_cast<std::size_t>(take.first + f)] = first + std::clamp(static_cast<int>(std::lround(f / r)), 0, n - 1);
      c.frames += n;
    }
    c.diag.assign(static_cast<std::size_t>(c.frames), 0.0);
    const float wg = static_cast<float>(std::sqrt(std::max(0.0, params_.gyro_weight)));
    for (int k = 0; k < c.frames; ++k)
      for (int s = 0; s < S_; ++s)
        for (int x = 0; x < 3; ++x) c.acc.push_back(c.acc_v[static_cast<std::size_t>(k * S_ + s)][x]);
    if (gyro)
      for (int k = 0; k < c.frames; ++k) {
        for (int s = 0; s < S_; ++s)
          for (int x = 0; x < 3; ++x) c.full.push_back(c.acc_v[static_cast<std::size_t>(k * S_ + s)][x]);
        for (int s = 0; s < S_; ++s)
          for (int x = 0; x < 3; ++x) c.full.push_back(wg * c.gyro[static_cast<std::size_t>(k * S_ + s)][x]);
      }
    c.acc_v.clear();
    c.gyro.clear();
    tempi_.push_back(std::move(c));
  }
  history_.assign(static_cast<std::size_t>(W_ + 1) * static_cast<std::size_t>(S_), Eigen::Vector3f::Zero());
  history_gyro_ = history_;
  hist_.assign(static_cast<std::size_t>(W_ + 1) * static_cast<std::size_t>(6 * S_), 0.f);
  db_gyro_ = params_.gyro_weight > 0 && db_.gyro_everywhere();
  reset();
}

const std::vector<MatchSearch::Candidate>& MatchSearch::candidates(int node) const {
  const auto it = candidates_.find(node);
  if (it != candidates_.end()) return it->second;
  // The frames of the first horizon_s of every chain a way out of `node` leads to, each once
  // (with the first way that reaches it).
  std::vector<Candidate> out;
  std::vector<char> seen_frame(static_cast<std::size_t>(db_.frames), 0);
  for (int e : ways_[static_cast<std::size_t>(node)]) {
    const auto& way = g_.edges[static_cast<std::size_t>(e)];
    if (way.kind != EdgeKind::transition || way.ring || g_.nodes[static_cast<std::size_t>(way.to)].gateway) continue;
    int seen = 0;
    for (int k = clip_leaving(way.to); k >= 0 && seen < H_; k = clip_leaving(g_.edges[static_cast<std::size_t>(k)].to)) {
      const auto& ck = g_.edges[static_cast<std::size_t>(k)];
      if (ck.ring) break;
      for (int f = ck.first; f < ck.last && seen < H_; ++f, ++seen)
        if (!seen_frame[static_cast<std::size_t>(f)]) {
          seen_frame[static_cast<std::size_t>(f)] = 1;
          out.push_back({f, e});
        }
    }
  }
  return candidates_.emplace(node, std::move(out)).first->second;
}

bool MatchSearch::same_take(int a, int b) const {
  return frame_take_[static_cast<std::size_t>(a)] == frame_take_[static_cast<std::size_t>(b)];
}

int MatchSearch::clip_at(int node, int frame) const {
  for (int c = clip_leaving(node), n = 0; c >= 0 && n < 100000; ++n) {
    const auto& e = g_.edges[static_cast<std::size_t>(c)];
    if (frame >= e.first && frame < e.last) return c;
    if (frame < e.first) return -1;
    c = clip_leaving(e.to);
  }
  return -1;
}

void MatchSearch::reset(int node) {
  const int clip = clip_leaving(node);
  if (clip >= 0) enter(clip, g_.edges[static_cast<std::size_t>(clip)].first);
  else play_from_start();
  t_ = 0;
  calibrated_ = !params_.align_gravity;
  exact_next_ = false;
  tilt_.assign(static_cast<std::size_t>(S_), Eigen::Quaternionf::Identity());
  raw_.clear();
  quiet_run_ = onset_run_ = 0;
  onset_at_rest_ = false;
  candidate_ = -1, streak_ = 0, evidence_ = 0;
  best_since_onset_.assign(static_cast<std::size_t>(classes_), 0);
}

void MatchSearch::play_from_start() {
  int clip = -1;
  if (clip < 0 && !g_.rings.empty()) clip = clip_leaving(g_.rings.front().nodes.front());
  for (std::size_t e = 0; clip < 0 && e < g_.edges.size(); ++e)
    if (g_.edges[e].alive() && g_.edges[e].kind == EdgeKind::clip && g_.nodes[static_cast<std::size_t>(g_.edges[e].from)].alive())
      clip = static_cast<int>(e);
  if (clip < 0) throw InvalidArgument("the graph has no clip to play");
  enter(clip, g_.edges[static_cast<std::size_t>(clip)].first);
}

void MatchSearch::enter(int clip, int frame) {
  clip_ = clip;
  frame_ = frame;
}

double MatchSearch::distance_at(int frame) const {
  if (t_ == 0 || frame < 0 || frame >= db_.frames) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  for (const Tempo& c : tempi_) {
    // slot of copy frame k after the newest input t_ - 1: (k - (t_ - 1)) mod frames = k + c.base
    int slot = c.of_frame[static_cast<std::size_t>(frame)] + c.base;
    if (slot >= c.frames) slot -= c.frames;
    best = std::min(best, c.diag[static_cast<std::size_t>(slot)]);
  }
  return best / (W_ * S_);
}

double MatchSearch::best_share(int motion) const {
  const int frames = std::accumulate(best_since_onset_.begin(), best_since_onset_.end(), 0);
  if (motion < 0 || motion >= classes_ || frames == 0) return 0;
  return static_cast<double>(best_since_onset_[static_cast<std::size_t>(motion)]) / frames;
}

double MatchSearch::variance_at(int frame) const {
  if (frame < 0 || frame >= db_.frames) return 0;
  return static_cast<double>((use_gyro_ ? variance_full_ : variance_acc_)[static_cast<std::size_t>(frame)]);
}

double MatchSearch::input_rms() const {
  // RMS deviation of the last W input frames from their mean, per site, worst site.
  const int n = std::min(t_, W_);
  if (n < 2) return 0;  // no window yet: still
  double worst = 0;
  for (int s = 0; s < S_; ++s) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) mean += history_[static_cast<std::size_t>(((t_ - 1 - i) % (W_ + 1)) * S_ + s)].cast<double>();
    mean /= n;
    double var = 0;
    for (int i = 0; i < n; ++i) var += (history_[static_cast<std::size_t>(((t_ - 1 - i) % (W_ + 1)) * S_ + s)].cast<double>() - mean).squaredNorm();
    worst = std::max(worst, var / n);
  }
  return std::sqrt(worst);
}

void MatchSearch::store_input(int slot) {
  // hist_ entry: accelerations, then sqrt(gyro_weight) x rates, so that a term is one sum of squares.
  const float wg = static_cast<float>(std::sqrt(std::max(0.0, params_.gyro_weight)));
  float* h = hist_.data() + static_cast<std::size_t>(slot) * static_cast<std::size_t>(6 * S_);
  for (int s = 0; s < S_; ++s)
    for (int a = 0; a < 3; ++a) {
      h[3 * s + a] = history_[static_cast<std::size_t>(slot * S_ + s)][a];
      h[3 * S_ + 3 * s + a] = wg * history_gyro_[static_cast<std::size_t>(slot * S_ + s)][a];
    }
}

namespace {
// Sum of squared differences of C floats (an input frame against a database frame).
inline float term(const float* u, const float* s, int C) {
  float d = 0;
  for (int c = 0; c < C; ++c) {
    const float x = u[c] - s[c];
    d += x * x;
  }
  return d;
}
}  // namespace

void MatchSearch::update_distances() {
  const int ring = W_ + 1, C = use_gyro_ ? 6 * S_ : 3 * S_;
  auto in = [&](int u) { return hist_.data() + static_cast<std::size_t>(std::max(u, 0) % ring) * static_cast<std::size_t>(6 * S_); };
  const int t = t_;  // the newest input frame's index
  const bool exact = t % kExactEvery == 0 || exact_next_;
  exact_next_ = false;
  const float* now = in(t);
  const float* gone = in(t - W_);
  for (Tempo& c : tempi_) {
    const int N = c.frames;
    c.base = ((0 - t) % N + N) % N;
    const float* sig = use_gyro_ ? c.full.data() : c.acc.data();
    auto at = [&](int j) { return sig + static_cast<std::size_t>(j) * static_cast<std::size_t>(C); };
    int slot = ((0 - t) % N + N) % N;
    for (int j = 0; j < N; ++j, slot = slot + 1 == N ? 0 : slot + 1) {
      const int first = c.first[static_cast<std::size_t>(j)];
      double& d = c.diag[static_cast<std::size_t>(slot)];
      if (exact || j == first) {
        d = 0;
        for (int i = 0; i < W_; ++i) d += term(in(t - i), at(std::max(j - i, first)), C);
      } else {
        d += static_cast<double>(term(now, at(j), C)) - static_cast<double>(term(gone, at(std::max(j - W_, first)), C));
      }
    }
  }
}

int MatchSearch::way_to_rest(int node) const {
  for (int e : ways_[static_cast<std::size_t>(node)]) {
    const auto& edge = g_.edges[static_cast<std::size_t>(e)];
    if (edge.kind == EdgeKind::transition && g_.nodes[static_cast<std::size_t>(edge.to)].gateway && clip_leaving(edge.to) >= 0) return e;
  }
  return -1;
}

bool MatchSearch::shows_filler(int clip) const {
  const auto& c = g_.edges[static_cast<std::size_t>(clip)];
  return std::any_of(filler_.begin() + c.first, filler_.begin() + c.last, [](std::uint8_t f) { return f != 0; });
}

int MatchSearch::continue_way(int node) const {
  if (clip_leaving(node) >= 0) return clip_leaving(node);
  // The end of a ring: its closing transition.
  for (int e : ways_[static_cast<std::size_t>(node)]) {
    const auto& edge = g_.edges[static_cast<std::size_t>(e)];
    if (edge.ring && edge.kind == EdgeKind::transition && clip_leaving(edge.to) >= 0) return clip_leaving(edge.to);
  }
  return -1;
}

SearchStep MatchSearch::step(const Eigen::Vector3f* input, const Eigen::Vector3f* gyro) {
  SearchStep out;
  out.threshold = params_.threshold;
  // Calibration: wait for the first still window (at most two seconds), then turn the input's
  // gravity onto the database's.
  if (!calibrated_) {
    for (int s = 0; s < S_; ++s) raw_.push_back(input[s]);
    const int n = static_cast<int>(raw_.size()) / S_;
    bool still = n >= W_;
    std::vector<Eigen::Vector3f> mean(static_cast<std::size_t>(S_), Eigen::Vector3f::Zero());
    for (int s = 0; s < S_ && still; ++s) {
      auto& m = mean[static_cast<std::size_t>(s)];
      for (int i = n - W_; i < n; ++i) m += raw_[static_cast<std::size_t>(i * S_ + s)];
      m /= static_cast<float>(W_);
      double var = 0;
      for (int i = n - W_; i < n; ++i) var += (raw_[static_cast<std::size_t>(i * S_ + s)] - m).squaredNorm();
      still = var / W_ < params_.still_g * params_.still_g && m.norm() > 0.3f && rest_gravity_[static_cast<std::size_t>(s)].norm() > 0.3f;
    }
    if (still) {
      for (int s = 0; s < S_; ++s)
        tilt_[static_cast<std::size_t>(s)] = Eigen::Quaternionf::FromTwoVectors(mean[static_cast<std::size_t>(s)], rest_gravity_[static_cast<std::size_t>(s)]);
      // The frames taken so far count as calibrated too.
      for (std::size_t k = 0; k < history_.size(); ++k) {
        history_[k] = tilt_[k % static_cast<std::size_t>(S_)] * history_[k];
        history_gyro_[k] = tilt_[k % static_cast<std::size_t>(S_)] * history_gyro_[k];
      }
      for (int u = 0; u <= W_; ++u) store_input(u);
      calibrated_ = exact_next_ = true;
    } else if (n >= static_cast<int>(2 * db_.rate_hz)) {
      calibrated_ = true;  // never still: leave the input as it is
    }
  }
  const int ring = W_ + 1;
  if (t_ == 0) use_gyro_ = db_gyro_ && gyro != nullptr;
  for (int s = 0; s < S_; ++s) {
    const auto k = static_cast<std::size_t>((t_ % ring) * S_ + s);
    history_[k] = tilt_[static_cast<std::size_t>(s)] * input[s];
    history_gyro_[k] = use_gyro_ && gyro ? Eigen::Vector3f(tilt_[static_cast<std::size_t>(s)] * gyro[s]) : Eigen::Vector3f::Zero();
  }
  store_input(t_ % ring);
  if (t_ == 0)  // the window before the first frame repeats it
    for (int u = 1; u < ring; ++u) {
      for (int s = 0; s < S_; ++s) {
        history_[static_cast<std::size_t>(u * S_ + s)] = history_[static_cast<std::size_t>(s)];
        history_gyro_[static_cast<std::size_t>(u * S_ + s)] = history_gyro_[static_cast<std::size_t>(s)];
      }
      store_input(u);
    }
  update_distances();
  ++t_;
  const double rms = input_rms();
  const bool onset = rms >= params_.onset_g;
  // Below the onset level no motion may start, so that long ends the user's action (a still
  // piece that trembles above still_g is still rest).
  quiet_run_ = onset ? 0 : quiet_run_ + 1;
  if (!onset) best_since_onset_.assign(static_cast<std::size_t>(classes_), 0);

  const auto& c = g_.edges[static_cast<std::size_t>(clip_)];
  out.clip = clip_;
  out.frame = frame_;
  out.node = c.to;
  const int playing = c.ring ? -1 : frame_label_[static_cast<std::size_t>(frame_)];
  onset_run_ = onset ? onset_run_ + 1 : 0;
  if (onset_run_ == 1) onset_at_rest_ = playing < 0;

  // Look for the user's motion: at rest inside the chains the ways out of this clip's end lead
  // to; during an action (interrupt) inside the chains the default ring leads to.
  int next_clip = -1, next_frame = -1;
  const int from = playing < 0 ? c.to : params_.interrupt ? ring_node_ : -1;
  if (from >= 0 && calibrated_ && t_ >= W_) {
    std::vector<Best> best(static_cast<std::size_t>(classes_));
    double rest = std::numeric_limits<double>::infinity();
    for (const Candidate& k : candidates(from)) {
      const int f = k.frame;
      const int cls = frame_label_[static_cast<std::size_t>(f)];
      if (filler_[static_cast<std::size_t>(f)]) {  // a filler motion is a rival like rest
        rest = std::min(rest, distance_at(f));
        continue;
      }
      if (cls < 0) continue;
      const double d = distance_at(f);
      if (!moving_[static_cast<std::size_t>(f)]) {  // a still stretch inside an action is rest
        rest = std::min(rest, d);
        continue;
      }
      auto& b = best[static_cast<std::size_t>(cls)];
      if (d < b.d) b = {d, k.way, f};
    }
    int c1 = -1;
    double d2 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < classes_; ++k) {
      const double d = best[static_cast<std::size_t>(k)].d;
      if (c1 < 0 || d < best[static_cast<std::size_t>(c1)].d) {
        if (c1 >= 0) d2 = std::min(d2, best[static_cast<std::size_t>(c1)].d);
        c1 = k;
      } else {
        d2 = std::min(d2, d);
      }
    }
    if (c1 >= 0 && onset && std::isfinite(best[static_cast<std::size_t>(c1)].d)) ++best_since_onset_[static_cast<std::size_t>(c1)];
    if (c1 >= 0) {
      const Best& b = best[static_cast<std::size_t>(c1)];
      out.d_min = b.d;
      out.best = b.way;
      // At rest: onset, threshold, margin over every other motion. During an action only another
      // motion can interrupt it, by the margin over the one playing, held longer.
      double rival = playing < 0 ? std::min(d2, rest) : best[static_cast<std::size_t>(playing)].d;
      if (playing >= 0 && params_.track_window_s > 0) {
        // Against the motion shown where it is shown: does the user still do what the avatar does?
        const int k = static_cast<int>(std::lround(params_.track_window_s * db_.rate_hz));
        double here = std::numeric_limits<double>::infinity();
        for (int f = std::max(take_first_[static_cast<std::size_t>(frame_)], frame_ - k); f <= frame_ + k && f < db_.frames && same_take(f, frame_); ++f)
          here = std::min(here, distance_at(f));
        rival = here;
      }
      // The user may be standing as the default pose does: rest is a rival too.
      if (playing < 0)
        for (const auto& r : g_.rings)
          for (int f = r.first; f < r.first + r.length; ++f) rival = std::min(rival, distance_at(f));
      // The novelty gate, and (at rest) the motion's share of the frames since onset.
      const bool explained = params_.fit <= 0 || b.d < params_.fit * variance_at(b.frame);
      const bool stable = playing >= 0 || params_.stability <= 0 ||
                          best_since_onset_[static_cast<std::size_t>(c1)] >=
                              params_.stability * std::accumulate(best_since_onset_.begin(), best_since_onset_.end(), 0);
      // Started from rest: where the recorded motion begins, and soon after the user's onset. The
      // commit delay only holds the start back: the confidence streak runs on during it.
      bool timely = true, early = false;
      if (playing < 0 && onset_at_rest_ && b.frame >= 0) {
        const double user = (onset_run_ - 1) / db_.rate_hz;
        const double at = since_motion_onset(b.frame);
        if (params_.phase_s > 0) timely = at >= slow_tempo_ * user - params_.phase_s && at <= fast_tempo_ * user + params_.phase_s;
        if (params_.start_within_s > 0 && user > params_.start_within_s) timely = false;
        early = user < params_.start_after_s;
      }
      const bool confident =
          c1 != playing && onset && b.d < params_.threshold && b.d < params_.margin * rival && explained && stable && timely;
      // The streak, and (with the evidence rule) the evidence it gathered: each confident frame
      // adds ln(rival / d) > 0.
      const double gain = confident && params_.evidence > 0 ? std::log(rival / std::max(b.d, 1e-12)) : 0;
      if (confident && candidate_ == c1) ++streak_, evidence_ += gain;
      else if (confident) candidate_ = c1, streak_ = 1, evidence_ = gain;
      else candidate_ = -1, streak_ = 0, evidence_ = 0;
      const bool sure = playing >= 0 ? streak_ >= params_.hold_interrupt
                                     : streak_ >= params_.hold || (params_.evidence > 0 && streak_ >= params_.hold_min && evidence_ >= params_.evidence);
      if (sure && !early) {
        const int to = g_.edges[static_cast<std::size_t>(b.way)].to;
        // The user is at b.frame: show its successor next.
        int f = b.frame + 1;
        int k = clip_at(to, f);
        if (k < 0) f = b.frame, k = clip_at(to, f);
        if (k >= 0) {
          next_clip = k, next_frame = f;
          candidate_ = -1, streak_ = 0, evidence_ = 0;
          out.decided = true;
          out.chosen = b.way;
          out.transition = true;
        }
      }
    }
  }
  if (next_clip >= 0) {
    enter(next_clip, next_frame);
    return out;
  }

  // Play on.
  if (++frame_ < c.last) return out;
  const int node = c.to;
  const bool action_over = quiet_run_ >= still_frames_ || frame_label_[static_cast<std::size_t>(c.last - 1)] < 0;
  if (!c.ring && action_over) {
    const int e = way_to_rest(node);
    if (e >= 0) {
      out.decided = true, out.chosen = e, out.transition = true;
      enter(clip_leaving(g_.edges[static_cast<std::size_t>(e)].to), g_.edges[static_cast<std::size_t>(clip_leaving(g_.edges[static_cast<std::size_t>(e)].to))].first);
      return out;
    }
  }
  const int on = continue_way(node);
  if (on >= 0 && !shows_filler(on)) {
    const auto& k = g_.edges[static_cast<std::size_t>(on)];
    out.transition = k.first != c.last;
    enter(on, k.first);
    return out;
  }
  // The take ends here (or goes on into a filler). Still input: into the ring if there is a way,
  // else to the closest destination whose clip shows no action at all (a ring, an unlabelled
  // stretch), else back to the default ring (the published search's fallback). Moving input: the
  // destination that starts closest to it. Never into a filler.
  int chosen = action_over ? way_to_rest(node) : -1;
  double best = std::numeric_limits<double>::infinity();
  for (int e : ways_[static_cast<std::size_t>(node)]) {
    if (chosen >= 0 && action_over) break;
    const auto& way = g_.edges[static_cast<std::size_t>(e)];
    const int k = clip_leaving(way.to);
    if (k < 0 || way.kind != EdgeKind::transition) continue;
    const auto& clip = g_.edges[static_cast<std::size_t>(k)];
    if (shows_filler(k)) continue;  // a filler is never played; at rest neither is an action
    if (action_over && !clip.ring &&
        std::any_of(frame_label_.begin() + clip.first, frame_label_.begin() + clip.last, [](int l) { return l >= 0; }))
      continue;
    const double d = distance_at(clip.first);
    if (d < best) best = d, chosen = e;
  }
  if (chosen < 0) chosen = way_to_rest(node);
  if (chosen < 0) {
    play_from_start();
    return out;
  }
  out.decided = true, out.chosen = chosen, out.transition = true;
  const auto& way = g_.edges[static_cast<std::size_t>(chosen)];
  const int k = clip_leaving(way.to);
  enter(k, g_.edges[static_cast<std::size_t>(k)].first);
  return out;
}

}  // namespace mg
