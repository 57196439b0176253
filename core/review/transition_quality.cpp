#include "core/review/transition_quality.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "core/base/error.h"
#include "core/base/index.h"

namespace mg {

namespace {

constexpr double kDegrees = 180.0 / M_PI;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// The turn from `a` to `b` in the parent's frame, as a rotation vector (axis times angle).
Eigen::Vector3d turn(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  Eigen::Quaterniond r = b * a.conjugate();
  if (r.w() < 0) r.coeffs() *= -1;  // the short way
  const Eigen::AngleAxisd aa(r.normalized());
  return aa.axis() * aa.angle();
}

const DatabaseTake& skeletal_take(const Database& db) {
  for (const auto& t : db.takes)
    if (t.skeleton && t.motion) return t;
  throw InvalidArgument("the database has no skeletal takes: transitions can only be measured on skeletons");
}

}  // namespace

TransitionReview review_key(const MotionGraph& graph, int edge) {
  TransitionReview key;
  const auto cut = [&graph](int node, std::string& take, int& frame) {
    const GraphNode& n = graph.node(node);
    take = graph.takes[ix(n.take)].name;
    frame = n.frame - graph.takes[ix(n.take)].first;
  };
  cut(graph.edge(edge).from, key.from_take, key.from_frame);
  cut(graph.edge(edge).to, key.to_take, key.to_frame);
  return key;
}

std::vector<int> reviews_by_edge(const MotionGraph& graph, const std::vector<TransitionReview>& reviews) {
  std::map<std::tuple<std::string, int, std::string, int>, int> by_cuts;
  for (std::size_t i = 0; i < reviews.size(); ++i)
    by_cuts[{reviews[i].from_take, reviews[i].from_frame, reviews[i].to_take, reviews[i].to_frame}] =
        static_cast<int>(i);
  std::vector<int> out(graph.edges.size(), -1);
  if (by_cuts.empty()) return out;
  for (int e = 0; e < static_cast<int>(graph.edges.size()); ++e) {
    if (graph.edge(e).kind != EdgeKind::transition) continue;
    const TransitionReview k = review_key(graph, e);
    const auto it = by_cuts.find({k.from_take, k.from_frame, k.to_take, k.to_frame});
    if (it != by_cuts.end()) out[ix(e)] = it->second;
  }
  return out;
}

std::vector<std::vector<std::string>> labels_into(const MotionGraph& graph) {
  std::vector<std::vector<std::string>> out(graph.nodes.size());
  for (const auto& e : graph.edges)
    if (e.alive() && e.kind == EdgeKind::clip)
      for (const auto& l : e.labels) {
        auto& labels = out[ix(e.from)];
        if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
      }
  return out;
}

std::vector<int> foot_joints(const Skeleton& skeleton) {
  std::vector<int> feet;
  for (int j = 0; j < skeleton.size(); ++j) {
    if (skeleton.joints[ix(j)].end_site) continue;
    const std::string n = lower(skeleton.joints[ix(j)].name);
    if (n.find("foot") != std::string::npos || n.find("ankle") != std::string::npos ||
        n.find("heel") != std::string::npos)
      feet.push_back(j);
  }
  if (!feet.empty()) return feet;
  // No names to go by: the parents of the two lowest end sites at rest.
  const std::vector<Eigen::Vector3d> rest = rest_positions(skeleton);
  std::vector<int> ends;
  for (int j = 0; j < skeleton.size(); ++j)
    if (skeleton.joints[ix(j)].end_site && skeleton.joints[ix(j)].parent >= 0) ends.push_back(j);
  std::sort(ends.begin(), ends.end(), [&rest](int a, int b) { return rest[ix(a)].y() < rest[ix(b)].y(); });
  for (std::size_t i = 0; i < ends.size() && feet.size() < 2; ++i) {
    const int parent = skeleton.joints[ix(ends[i])].parent;
    if (std::find(feet.begin(), feet.end(), parent) == feet.end()) feet.push_back(parent);
  }
  return feet;
}

double foot_skate_cm(const std::vector<Eigen::Vector3d>& foot, const std::vector<bool>& planted, int first, int last) {
  double path = 0;
  const int n = static_cast<int>(std::min(foot.size(), planted.size()));
  for (int f = std::max(first, 1); f < std::min(last, n); ++f)
    if (planted[ix(f)] && planted[ix(f - 1)])
      path += std::hypot(foot[ix(f)].x() - foot[ix(f - 1)].x(), foot[ix(f)].z() - foot[ix(f - 1)].z());
  return path * 100.0;
}

double max_angular_velocity_jump_dps(const Skeleton& skeleton, const Motion& motion, int first, int last) {
  double worst = 0;
  for (int f = std::max(first, 2); f < std::min(last, motion.frames); ++f)
    for (int j = 0; j < std::min(skeleton.size(), motion.joints); ++j) {
      if (skeleton.joints[ix(j)].end_site) continue;
      const Eigen::Vector3d before = turn(motion.rotation(f - 2, j), motion.rotation(f - 1, j));
      const Eigen::Vector3d after = turn(motion.rotation(f - 1, j), motion.rotation(f, j));
      worst = std::max(worst, (after - before).norm() * motion.rate_hz * kDegrees);
    }
  return worst;
}

double root_speed_change_mps(const Motion& motion, int first, int last) {
  double worst = 0;
  const auto velocity = [&motion](int f) {
    Eigen::Vector3d d = motion.translation(f, 0) - motion.translation(f - 1, 0);
    d.y() = 0;
    return Eigen::Vector3d(d * motion.rate_hz);
  };
  for (int f = std::max(first, 2); f < std::min(last, motion.frames); ++f)
    worst = std::max(worst, (velocity(f) - velocity(f - 1)).norm());
  return worst;
}

PlayedTransition play_transition(Synthesizer& synth, const Database& db, const MotionGraph& graph, int edge,
                                 double lead_s) {
  if (edge < 0 || edge >= static_cast<int>(graph.edges.size()))
    throw InvalidArgument("edge " + std::to_string(edge) + " is not in the graph");
  const GraphEdge& e = graph.edge(edge);
  if (e.kind != EdgeKind::transition) throw InvalidArgument("edge " + std::to_string(edge) + " is not a transition");
  const int s = graph.node(e.from).frame, t = graph.node(e.to).frame;
  const int lead = std::max(1, static_cast<int>(std::lround(lead_s * db.rate_hz)));
  // The source clip's frames before the cut (at least its last one), then the destination's.
  const DatabaseTake& a = db.takes[ix(db.take_of(std::max(s - 1, 0)))];
  const DatabaseTake& b = db.takes[ix(db.take_of(t))];
  const int hi = std::clamp(s, a.first + 1, a.first + a.frames);
  const int lo = std::max(a.first, hi - lead);
  synth.reset();
  PlayedTransition out;
  for (int f = lo; f < hi; ++f) {
    synth.push(f);
    append_pose(out.motion, synth.pose());
    out.frames.push_back(f);
  }
  out.jump = static_cast<int>(out.frames.size());
  for (int f = t; f < b.first + b.frames; ++f) {
    synth.push(f);
    append_pose(out.motion, synth.pose());
    out.frames.push_back(f);
    if (f == t) out.blend = synth.blending() + 1;
    if (f - t + 1 >= out.blend + lead) break;
  }
  return out;
}

PlayedTransition play_transition(const Database& db, const MotionGraph& graph, int edge, double lead_s,
                                 const SynthParams& params) {
  Synthesizer synth(db, params);
  return play_transition(synth, db, graph, edge, lead_s);
}

TransitionMeter::TransitionMeter(const Database& db) : db_(db), skeleton_(*skeletal_take(db).skeleton) {
  feet_ = foot_joints(skeleton_);
  planted_.assign(feet_.size(), std::vector<bool>(static_cast<std::size_t>(db.frames), false));
  for (const auto& take : db.takes) {
    if (!take.skeleton || !take.motion) continue;
    const std::vector<Eigen::Vector3d> p = world_positions(*take.skeleton, *take.motion);
    const auto J = static_cast<std::size_t>(take.skeleton->size());
    for (std::size_t k = 0; k < feet_.size(); ++k) {
      const auto j = static_cast<std::size_t>(feet_[k]);
      double floor = std::numeric_limits<double>::infinity();
      for (int f = 0; f < take.frames; ++f) floor = std::min(floor, p[ix(f) * J + j].y());
      for (int f = 0; f < take.frames; ++f) {
        const int g = f > 0 ? f - 1 : std::min(1, take.frames - 1);  // the first frame: its step to the next
        const Eigen::Vector3d& here = p[ix(f) * J + j];
        const Eigen::Vector3d& other = p[ix(g) * J + j];
        const double speed = std::hypot(here.x() - other.x(), here.z() - other.z()) * take.motion->rate_hz;
        planted_[k][ix(take.first + f)] = here.y() - floor <= kPlantedHeight && speed <= kPlantedSpeed;
      }
    }
  }
}

bool TransitionMeter::planted(int frame, int foot) const { return planted_.at(ix(foot)).at(ix(frame)); }

TransitionQuality TransitionMeter::measure(const PlayedTransition& played) const {
  TransitionQuality q;
  const Motion& m = played.motion;
  const int n = m.frames, first = played.jump, last = std::min(n, played.jump + played.blend + 1);
  if (n < 2 || first < 1) return q;
  const std::vector<Eigen::Vector3d> world = world_positions(skeleton_, m);
  const auto J = static_cast<std::size_t>(skeleton_.size());
  // The source clip's frame that would play at each blend frame: its continuation in its take.
  const int src = played.frames[ix(first - 1)];
  const DatabaseTake& a = db_.takes[ix(db_.take_of(src))];
  for (std::size_t k = 0; k < feet_.size(); ++k) {
    std::vector<bool> planted(static_cast<std::size_t>(n), false);
    std::vector<Eigen::Vector3d> foot(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) foot[ix(i)] = world[ix(i) * J + static_cast<std::size_t>(feet_[k])];
    planted[ix(first - 1)] = planted_[k][ix(src)];
    for (int i = first; i < first + played.blend && i < n; ++i) {
      const int continuation = std::min(src + (i - first + 1), a.first + a.frames - 1);
      planted[ix(i)] = planted_[k][ix(played.frames[ix(i)])] && planted_[k][ix(continuation)];
    }
    q.foot_skate_cm = std::max(q.foot_skate_cm, foot_skate_cm(foot, planted, first, first + played.blend));
  }
  q.max_angular_velocity_jump_dps = max_angular_velocity_jump_dps(skeleton_, m, first, last);
  q.root_speed_change_mps = root_speed_change_mps(m, first, last);
  return q;
}

std::vector<MeasuredTransition> measure_transitions(const Database& db, const MotionGraph& graph, unsigned threads,
                                                    const std::function<bool(std::size_t, std::size_t)>& progress,
                                                    bool removed_too) {
  std::vector<MeasuredTransition> out;
  for (int e = 0; e < static_cast<int>(graph.edges.size()); ++e)
    if ((removed_too || graph.edge(e).alive()) && graph.edge(e).kind == EdgeKind::transition) out.push_back({e, {}});
  const TransitionMeter meter(db);
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  std::exception_ptr failure;
  const auto work = [&]() {
    try {
      Synthesizer synth(db);
      for (std::size_t i = next++; i < out.size() && !stop; i = next++) {
        out[i].quality = meter.measure(play_transition(synth, db, graph, out[i].edge));
        const std::size_t d = ++done;
        if (progress) {
          const std::lock_guard<std::mutex> lock(progress_mutex);
          if (!progress(d, out.size())) stop = true;
        }
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      if (!failure) failure = std::current_exception();
      stop = true;
    }
  };
  unsigned n = threads ? threads : std::max(1u, std::thread::hardware_concurrency());
  n = static_cast<unsigned>(std::min<std::size_t>(n, std::max<std::size_t>(out.size(), 1)));
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < n; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
  if (stop) throw Cancelled();
  return out;
}

}  // namespace mg
