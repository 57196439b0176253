#include "core/runtime/match_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {

namespace {

/// A still input window whose mean is shorter than this (g) is no gravity reading: the sensor
/// is in free fall or not a real accelerometer, so no tilt is calibrated from it (and a database
/// site without gravity at the default pose gets none either).
constexpr float kGravityGateG = 0.3f;
/// How long the calibration waits for a still window before it gives up and leaves the input as
/// it is (a session that starts moving at once), seconds.
constexpr double kCalibrationTimeoutS = 2.0;
/// A guard on walking a clip chain: no chain of a real graph is this long, but a broken graph
/// whose clips loop must not hang the search.
constexpr int kMaxChainClips = 100000;

int frames_of(double seconds, double rate_hz) { return std::max(1, static_cast<int>(std::lround(seconds * rate_hz))); }

const MatchParams& checked(const MatchParams& p) {
  check_params(p);
  return p;
}

}  // namespace

bool StartRule::push(bool confident, int motion, double d, double rival, bool playing) {
  // Each confident frame adds ln(rival / d) > 0 to the evidence.
  const double gain = confident && evidence_level_ > 0 ? std::log(rival / std::max(d, 1e-12)) : 0;
  if (confident && candidate_ == motion)
    ++streak_, evidence_ += gain;
  else if (confident)
    candidate_ = motion, streak_ = 1, evidence_ = gain;
  else
    clear();
  if (playing) return streak_ >= hold_interrupt_;
  return streak_ >= hold_ || (evidence_level_ > 0 && streak_ >= hold_min_ && evidence_ >= evidence_level_);
}

MatchSearch::MatchSearch(const MotionGraph& graph, const Database& db, const MatchParams& params)
    : g_(graph),
      db_(db),
      params_(checked(params)),
      W_(frames_of(params_.window_s, db.rate_hz)),
      H_(frames_of(params_.horizon_s, db.rate_hz)),
      S_(db.sensor_count()),
      still_frames_(frames_of(params_.still_s, db.rate_hz)),
      ways_(search_ways(graph, db)),
      table_(make_frame_table(graph, db, params_, W_)),
      distances_(db, W_, params_.tempi, params_.gyro_weight),
      history_(W_, S_, params_.gyro_weight),
      start_(params_) {
  if (!g_.rings.empty() && !g_.rings.front().nodes.empty()) ring_node_ = g_.rings.front().nodes.front();
  if (params_.accept_q > 0)
    accept_ = acceptance_limits(db_, table_, W_, params_.gyro_weight, params_.accept_q, params_.accept_scale);
  slow_tempo_ = *std::min_element(params_.tempi.begin(), params_.tempi.end());
  fast_tempo_ = *std::max_element(params_.tempi.begin(), params_.tempi.end());
  db_gyro_ = params_.gyro_weight > 0 && db_.gyro_everywhere();
  reset();
  // The nodes a walk at rest searches from, so that no step of a session pays for building them.
  for (const auto& ring : g_.rings)
    for (int n : ring.nodes) candidates(n);
}

const MatchSearch::Candidates& MatchSearch::candidates(int node) const {
  const auto it = candidates_.find(node);
  if (it != candidates_.end()) return *it->second;
  // The frames of the first horizon_s of every chain a way out of `node` leads to, each once
  // (with the first way that reaches it), in the order the ways list them.
  Candidates out;
  std::vector<char> seen_frame(static_cast<std::size_t>(db_.frames), 0);
  for (int e : ways_.ways[ix(node)]) {
    const auto& way = g_.edge(e);
    if (way.kind != EdgeKind::transition || way.ring || g_.node(way.to).gateway) continue;
    int seen = 0;
    for (int k = clip_leaving(way.to); k >= 0 && seen < H_; k = clip_leaving(g_.edge(k).to)) {
      const auto& ck = g_.edge(k);
      if (ck.ring) break;
      for (int f = ck.first; f < ck.last && seen < H_; ++f, ++seen)
        if (!seen_frame[ix(f)]) {
          seen_frame[ix(f)] = 1;
          out.frame.push_back(f);
          out.way.push_back(e);
          // A filler's frame and a still stretch inside an action are rivals like rest.
          const int cls = table_.motion[ix(f)];
          out.kind.push_back(table_.filler[ix(f)]    ? Candidates::kRest
                             : cls < 0               ? Candidates::kSkip
                             : !table_.moving[ix(f)] ? Candidates::kRest
                                                     : cls);
          for (int c = 0; c < distances_.tempi(); ++c) out.copies.push_back(distances_.copy_of(c, f));
        }
    }
  }
  for (const auto& known : distinct_candidates_)
    if (known->frame == out.frame && known->way == out.way) return *candidates_.emplace(node, known).first->second;
  auto made = std::make_shared<const Candidates>(std::move(out));
  distinct_candidates_.push_back(made);
  return *candidates_.emplace(node, std::move(made)).first->second;
}

bool MatchSearch::same_take(int a, int b) const { return table_.take[ix(a)] == table_.take[ix(b)]; }

int MatchSearch::clip_at(int node, int frame) const {
  for (int c = clip_leaving(node), n = 0; c >= 0 && n < kMaxChainClips; ++n) {
    const auto& e = g_.edge(c);
    if (frame >= e.first && frame < e.last) return c;
    if (frame < e.first) return -1;
    c = clip_leaving(e.to);
  }
  return -1;
}

void MatchSearch::reset(int node) {
  const int clip = clip_leaving(node);
  const int start = clip >= 0 ? clip : ways_.start_clip(g_);
  enter(start, g_.edge(start).first);
  t_ = 0;
  calibrated_ = !params_.align_gravity;
  exact_next_ = false;
  tilt_.assign(static_cast<std::size_t>(S_), Eigen::Quaternionf::Identity());
  raw_.clear();
  quiet_run_ = onset_run_ = astray_run_ = 0;
  astray_ = false;
  onset_at_rest_ = false;
  start_.clear();
  best_since_onset_.assign(static_cast<std::size_t>(table_.classes), 0);
}

void MatchSearch::enter(int clip, int frame) {
  clip_ = clip;
  frame_ = frame;
}

double MatchSearch::distance_at(int frame) const {
  if (t_ == 0 || frame < 0 || frame >= db_.frames) return std::numeric_limits<double>::infinity();
  return distances_.sum_at(frame) / (W_ * S_);
}

double MatchSearch::best_share(int motion) const {
  const int frames = std::accumulate(best_since_onset_.begin(), best_since_onset_.end(), 0);
  if (motion < 0 || motion >= table_.classes || frames == 0) return 0;
  return static_cast<double>(best_since_onset_[ix(motion)]) / frames;
}

double MatchSearch::variance_at(int frame) const {
  if (frame < 0 || frame >= db_.frames) return 0;
  return static_cast<double>((use_gyro_ ? table_.variance_full : table_.variance_acc)[ix(frame)]);
}

int MatchSearch::way_to_rest(int node) const {
  for (int e : ways_.ways[ix(node)]) {
    const auto& edge = g_.edge(e);
    if (edge.kind == EdgeKind::transition && g_.node(edge.to).gateway && clip_leaving(edge.to) >= 0) return e;
  }
  return -1;
}

bool MatchSearch::shows_filler(int clip) const {
  const auto& c = g_.edge(clip);
  return std::any_of(table_.filler.begin() + c.first, table_.filler.begin() + c.last,
                     [](std::uint8_t f) { return f != 0; });
}

int MatchSearch::continue_way(int node) const {
  if (clip_leaving(node) >= 0) return clip_leaving(node);
  // The end of a ring: its closing transition.
  for (int e : ways_.ways[ix(node)]) {
    const auto& edge = g_.edge(e);
    if (edge.ring && edge.kind == EdgeKind::transition && clip_leaving(edge.to) >= 0) return clip_leaving(edge.to);
  }
  return -1;
}

void MatchSearch::calibrate(const Eigen::Vector3f* input) {
  // Wait for the first still window (at most kCalibrationTimeoutS), then turn the input's
  // gravity onto the database's.
  for (int s = 0; s < S_; ++s) raw_.push_back(input[s]);
  const int n = static_cast<int>(raw_.size()) / S_;
  bool still = n >= W_;
  std::vector<Eigen::Vector3f> mean(static_cast<std::size_t>(S_), Eigen::Vector3f::Zero());
  for (int s = 0; s < S_ && still; ++s) {
    auto& m = mean[ix(s)];
    for (int i = n - W_; i < n; ++i) m += raw_[ix(i * S_ + s)];
    m /= static_cast<float>(W_);
    double var = 0;
    for (int i = n - W_; i < n; ++i) var += (raw_[ix(i * S_ + s)] - m).squaredNorm();
    still = var / W_ < params_.still_g * params_.still_g && m.norm() > kGravityGateG &&
            table_.rest_gravity[ix(s)].norm() > kGravityGateG;
  }
  if (still) {
    for (int s = 0; s < S_; ++s)
      tilt_[ix(s)] = Eigen::Quaternionf::FromTwoVectors(mean[ix(s)], table_.rest_gravity[ix(s)]);
    history_.turn(tilt_);  // the frames taken so far count as calibrated too
    calibrated_ = exact_next_ = true;
  } else if (n >= static_cast<int>(kCalibrationTimeoutS * db_.rate_hz)) {
    calibrated_ = true;  // never still: leave the input as it is
  }
}

MatchSearch::Ranking MatchSearch::rank(int from) {
  Ranking r;
  r.best.resize(static_cast<std::size_t>(table_.classes));
  // Compared as window sums, divided into d once at the end (the search's hottest loop).
  const Candidates& cand = candidates(from);
  const int T = distances_.tempi();
  const int* copies = cand.copies.data();
  for (std::size_t i = 0; i < cand.kind.size(); ++i, copies += T) {
    const int kind = cand.kind[i];
    if (kind == Candidates::kSkip) continue;
    const double s = distances_.sum_of_copies(copies);
    if (kind == Candidates::kRest) {
      r.rest = std::min(r.rest, s);
      continue;
    }
    auto& b = r.best[ix(kind)];
    if (s < b.d) b = {s, cand.way[i], cand.frame[i]};
  }
  const double per_term = W_ * S_;
  r.rest /= per_term;
  for (auto& b : r.best) b.d /= per_term;
  for (int k = 0; k < table_.classes; ++k) {
    const double d = r.best[ix(k)].d;
    if (r.first < 0 || d < r.best[ix(r.first)].d) {
      if (r.first >= 0) r.second = std::min(r.second, r.best[ix(r.first)].d);
      r.first = k;
    } else {
      r.second = std::min(r.second, d);
    }
  }
  return r;
}

double MatchSearch::rival_of(const Ranking& r, int playing) const {
  double rival = playing < 0 ? std::min(r.second, r.rest) : r.best[ix(playing)].d;
  if (playing >= 0 && params_.track_window_s > 0) {
    // Against the motion shown where it is shown: does the user still do what the avatar does?
    rival = shown_match(params_.track_window_s);
  }
  // The user may be standing as the default pose does: rest is a rival too.
  if (playing < 0)
    for (const auto& ring : g_.rings)
      for (int f = ring.first; f < ring.first + ring.length; ++f) rival = std::min(rival, distance_at(f));
  return rival;
}

bool MatchSearch::stable(int motion, int playing) const {
  return playing >= 0 || params_.stability <= 0 ||
         best_since_onset_[ix(motion)] >=
             params_.stability * std::accumulate(best_since_onset_.begin(), best_since_onset_.end(), 0);
}

bool MatchSearch::timely(const Best& b, int playing, bool* early) const {
  // Started from rest: where the recorded motion begins, and soon after the user's onset. The
  // commit delay only holds the start back: the confidence streak runs on during it.
  *early = false;
  if (playing >= 0 || !onset_at_rest_ || b.frame < 0) return true;
  bool on_time = true;
  const double user = (onset_run_ - 1) / db_.rate_hz;
  const double at = since_motion_onset(b.frame);
  if (params_.phase_s > 0)
    on_time = at >= slow_tempo_ * user - params_.phase_s && at <= fast_tempo_ * user + params_.phase_s;
  if (params_.start_within_s > 0 && user > params_.start_within_s) on_time = false;
  *early = user < params_.start_after_s;
  return on_time;
}

SearchStep MatchSearch::step(const Eigen::Vector3f* input, const Eigen::Vector3f* gyro) {
  SearchStep out;
  out.threshold = params_.threshold;
  if (!calibrated_) calibrate(input);
  if (t_ == 0) use_gyro_ = db_gyro_ && gyro != nullptr;
  history_.put(t_, input, use_gyro_ ? gyro : nullptr, tilt_);
  distances_.update(history_, t_, use_gyro_, t_ == 0 || exact_next_);
  exact_next_ = false;
  ++t_;
  const bool onset = history_.rms(t_) >= params_.onset_g;
  // Below the onset level no motion may start, so that long ends the user's action (a still
  // piece that trembles above still_g is still rest).
  quiet_run_ = onset ? 0 : quiet_run_ + 1;
  if (!onset) best_since_onset_.assign(static_cast<std::size_t>(table_.classes), 0);
  if (quiet_run_ >= still_frames_) astray_ = false;

  const auto& c = g_.edge(clip_);
  out.clip = clip_;
  out.frame = frame_;
  out.node = c.to;
  const int playing = c.ring ? -1 : table_.motion[ix(frame_)];
  onset_run_ = onset ? onset_run_ + 1 : 0;
  if (onset_run_ == 1) onset_at_rest_ = playing < 0;

  // Look for the user's motion: at rest inside the chains the ways out of this clip's end lead
  // to; during an action (interrupt) inside the chains the default ring leads to.
  const int from = playing < 0 ? c.to : params_.interrupt ? ring_node_ : -1;
  SearchWhy& why = out.why;
  why.margin = params_.margin;
  why.rule = !calibrated_ || t_ < W_ ? SearchRule::warming_up : SearchRule::play_on;
  if (from >= 0 && calibrated_ && t_ >= W_) {
    const Ranking r = rank(from);
    const int c1 = r.first;
    why.rest = r.rest;
    for (int k = 0; k < table_.classes; ++k) {
      const Best& cand = r.best[ix(k)];
      if (cand.way >= 0) why.offer({cand.way, clip_at(g_.edge(cand.way).to, cand.frame), cand.frame, k, cand.d});
    }
    if (c1 >= 0 && onset && std::isfinite(r.best[ix(c1)].d)) ++best_since_onset_[ix(c1)];
    if (c1 >= 0) {
      const Best& b = r.best[ix(c1)];
      out.d_min = b.d;
      out.best = b.way;
      // At rest: onset, threshold, margin over every other motion. During an action only another
      // motion can interrupt it, by the margin over the one playing, held longer.
      const double rival = rival_of(r, playing);
      // The novelty gates: the matched window's variance explained, and the motion matched as well
      // as its recorded repetitions match each other (the acceptance model).
      const bool explained = (params_.fit <= 0 || b.d < params_.fit * variance_at(b.frame)) &&
                             (accept_.acc.empty() || b.d < (use_gyro_ ? accept_.full : accept_.acc)[ix(c1)]);
      bool early = false;
      const bool on_time = timely(b, playing, &early);
      const bool is_stable = stable(c1, playing);
      const bool confident = c1 != playing && onset && !astray_ && b.d < params_.threshold &&
                             b.d < params_.margin * rival && explained && is_stable && on_time;
      why.rival = rival;
      // The first gate that failed (the order of `confident`), for the trace.
      why.rule = c1 == playing                     ? SearchRule::playing
                 : !onset                          ? SearchRule::still
                 : astray_                         ? SearchRule::left
                 : !(b.d < params_.threshold)      ? SearchRule::above_threshold
                 : !(b.d < params_.margin * rival) ? SearchRule::no_margin
                 : !explained                      ? SearchRule::novel
                 : !is_stable                      ? SearchRule::unstable
                 : !on_time                        ? SearchRule::off_time
                                                   : SearchRule::holding;
      const bool sure = start_.push(confident, c1, b.d, rival, playing >= 0);
      why.streak = start_.streak();
      if (sure && early) why.rule = SearchRule::early;
      if (sure && !early) {
        const int to = g_.edge(b.way).to;
        // The user is at b.frame: show its successor next.
        int f = b.frame + 1;
        int k = clip_at(to, f);
        if (k < 0) f = b.frame, k = clip_at(to, f);
        if (k >= 0) {
          start_.clear();
          why.rule = SearchRule::started;
          out.decided = true;
          out.chosen = b.way;
          out.transition = true;
          enter(k, f);
          return out;
        }
      }
    }
  }
  if (params_.verify > 0 && playing >= 0 && calibrated_ && t_ >= W_) {
    astray_run_ = shown_match(params_.verify_window_s) < params_.verify * params_.threshold ? 0 : astray_run_ + 1;
    if (astray_run_ >= std::max(1, static_cast<int>(std::lround(params_.verify_s * db_.rate_hz)))) {
      // The input has left the action shown: back to the default pose at once (the synthesizer
      // blends the jump), and nothing starts until the input is still.
      astray_ = true, astray_run_ = 0;
      const int start = ways_.start_clip(g_);
      out.decided = out.transition = true;
      out.why.rule = SearchRule::left;
      enter(start, g_.edge(start).first);
      return out;
    }
  }
  if (++frame_ < c.last) return out;  // play on
  play_on(c, out);
  return out;
}

double MatchSearch::shown_match(double seconds) const {
  const int k = static_cast<int>(std::lround(seconds * db_.rate_hz));
  double here = std::numeric_limits<double>::infinity();
  for (int f = std::max(table_.take_first[ix(frame_)], frame_ - k);
       f <= frame_ + k && f < db_.frames && same_take(f, frame_); ++f)
    here = std::min(here, distance_at(f));
  return here;
}

void MatchSearch::play_on(const GraphEdge& c, SearchStep& out) {
  const int node = c.to;
  const bool action_over = quiet_run_ >= still_frames_ || table_.motion[ix(c.last - 1)] < 0;
  auto take = [&](int e, SearchRule rule) {
    out.decided = true, out.chosen = e, out.transition = true;
    out.why.rule = rule;
    const int k = clip_leaving(g_.edge(e).to);
    enter(k, g_.edge(k).first);
  };
  if (!c.ring && action_over) {
    const int e = way_to_rest(node);
    if (e >= 0) return take(e, SearchRule::to_rest);
  }
  const int on = continue_way(node);
  if (on >= 0 && !shows_filler(on)) {
    const auto& k = g_.edge(on);
    out.transition = k.first != c.last;
    out.why.rule = SearchRule::continued;
    return enter(on, k.first);
  }
  // The take ends here (or goes on into a filler). Still input: into the ring if there is a way,
  // else to the closest destination whose clip shows no action at all (a ring, an unlabelled
  // stretch), else back to the default ring (the published search's fallback). Moving input: the
  // destination that starts closest to it. Never into a filler.
  int chosen = action_over ? way_to_rest(node) : -1;
  SearchRule rule = chosen >= 0 ? SearchRule::to_rest : SearchRule::to_closest;
  double best = std::numeric_limits<double>::infinity();
  for (int e : ways_.ways[ix(node)]) {
    if (chosen >= 0 && action_over) break;
    const auto& way = g_.edge(e);
    const int k = clip_leaving(way.to);
    if (k < 0 || way.kind != EdgeKind::transition) continue;
    const auto& clip = g_.edge(k);
    if (shows_filler(k)) continue;  // a filler is never played; at rest neither is an action
    if (action_over && !clip.ring &&
        std::any_of(table_.motion.begin() + clip.first, table_.motion.begin() + clip.last,
                    [](int l) { return l >= 0; }))
      continue;
    const double d = distance_at(clip.first);
    if (d < best) best = d, chosen = e;
  }
  if (chosen < 0) chosen = way_to_rest(node), rule = SearchRule::to_rest;
  if (chosen < 0) {
    const int start = ways_.start_clip(g_);
    out.why.rule = SearchRule::restarted;
    return enter(start, g_.edge(start).first);
  }
  take(chosen, rule);
}

}  // namespace mg
