#include "core/runtime/paper_search.h"

#include <algorithm>

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {

PaperSearch::PaperSearch(const MotionGraph& graph, const Database& db, PaperParams params)
    : g_(graph), db_(db), params_(params) {
  check_params(params_);
  ways_ = search_ways(g_, db_);
  std::size_t most_ways = 0;
  for (const auto& w : ways_.ways) most_ways = std::max(most_ways, w.size());
  way_min_.assign(most_ways, std::numeric_limits<double>::infinity());
  window_.assign(static_cast<std::size_t>(params_.csw) * static_cast<std::size_t>(db_.sensor_count()),
                 Eigen::Vector3f::Zero());
  reset();
}

int PaperSearch::destination_clip(int edge) const {
  const auto& e = g_.edge(edge);
  return clip_leaving(e.kind == EdgeKind::self_loop ? e.from : e.to);
}

void PaperSearch::reset(int node) {
  filled_ = head_ = 0;
  const int clip = clip_leaving(node);
  enter(clip >= 0 ? clip : ways_.start_clip(g_));
}

void PaperSearch::enter(int clip) {
  clip_ = clip;
  frame_ = g_.edge(clip).first;
  chosen_ = best_ = -1;
  d_min_ = std::numeric_limits<double>::infinity();
  decided_ = false;
  std::fill(way_min_.begin(), way_min_.end(), std::numeric_limits<double>::infinity());
}

double PaperSearch::distance_to(int node) const {
  const int clip = clip_leaving(node);
  if (clip < 0 || filled_ == 0) return std::numeric_limits<double>::infinity();
  const auto& c = g_.edge(clip);
  const int S = db_.sensor_count(), csw = params_.csw;
  const int take_end = db_.takes[ix(db_.take_of(c.first))].first + db_.takes[ix(db_.take_of(c.first))].frames;
  // The buffered frames, oldest first, against the destination's first frames (clamped to its take).
  double d = 0;
  for (int i = 0; i < filled_; ++i) {
    const int slot = (head_ - filled_ + i + csw) % csw;
    const int f = std::min(c.first + i, take_end - 1);
    for (int s = 0; s < S; ++s) d += (window_[ix(slot) * S + s] - db_.sensor(f, s)).squaredNorm();
  }
  return d / csw;
}

SearchStep PaperSearch::step(const Eigen::Vector3f* input, const Eigen::Vector3f* /*gyro*/) {
  const int S = db_.sensor_count(), csw = params_.csw;
  for (int s = 0; s < S; ++s) window_[ix(head_) * S + s] = input[s];
  head_ = (head_ + 1) % csw;
  filled_ = std::min(filled_ + 1, csw);

  SearchStep out;
  out.threshold = params_.threshold;
  const auto& c = g_.edge(clip_);
  const int node = c.to;
  const int middle = c.first + (c.last - c.first - 1) / 2;
  // Search while the first half plays.
  SearchWhy& why = out.why;
  why.rule = SearchRule::play_on;
  if (!decided_ && frame_ <= middle) {
    why.rule = SearchRule::searching;
    const auto& ways = ways_.ways[ix(node)];
    for (std::size_t i = 0; i < ways.size(); ++i) {
      const int e = ways[i];
      const int dest = destination_clip(e);
      if (dest < 0) continue;
      const double d = distance_to(g_.edge(dest).from);
      // Each way with its least d so far: the best of them is what the middle will choose.
      way_min_[i] = std::min(way_min_[i], d);
      why.offer({e, dest, g_.edge(dest).first, -1, way_min_[i]});
      if (d < d_min_) d_min_ = d, best_ = e;
    }
    if (frame_ == middle) {
      decided_ = true;
      out.decided = true;
      if (best_ >= 0 && d_min_ < params_.threshold) {
        chosen_ = best_;
        why.rule = recognised_ = SearchRule::chose;
      } else {
        why.rule = recognised_ = SearchRule::fell_back;
        // Not recognised: into a default ring if this node has a way there, else play on.
        for (int e : ways_.ways[ix(node)]) {
          const auto& to = g_.node(g_.edge(e).to);
          if (g_.edge(e).kind == EdgeKind::transition && to.gateway && destination_clip(e) >= 0) chosen_ = e;
        }
        if (chosen_ < 0)
          for (int e : ways_.ways[ix(node)])
            if (g_.edge(e).kind == EdgeKind::self_loop && destination_clip(e) >= 0) chosen_ = e;
        if (chosen_ < 0 && best_ >= 0) chosen_ = best_;
      }
    }
  }
  out.clip = clip_;
  out.frame = frame_;
  out.node = node;
  out.chosen = chosen_;
  out.d_min = d_min_;
  out.best = best_;
  // Advance; at the clip's end follow the chosen way (or restart at the default ring).
  if (++frame_ >= c.last) {
    const int next = chosen_ >= 0 ? destination_clip(chosen_) : -1;
    const bool jump = chosen_ >= 0 && g_.edge(chosen_).kind == EdgeKind::transition;
    if (next >= 0)
      enter(next);
    else
      reset(-1);
    out.transition = jump;
    // The way the middle chose is taken: a recognised start, a fall back to a ring, on.
    why.rule = next < 0                           ? SearchRule::restarted
               : !jump                            ? SearchRule::continued
               : recognised_ == SearchRule::chose ? SearchRule::started
                                                  : SearchRule::to_rest;
  }
  return out;
}

}  // namespace mg
