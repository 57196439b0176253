// mgtool build (project -> motion graph file) and mgtool distance (one pair, with everything
// needed to check it by hand).
#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/mgtool/bench_common.h"
#include "app/mgtool/commands.h"
#include "core/base/error.h"
#include "core/base/output_guard.h"
#include "core/base/text.h"
#include "core/database/database.h"
#include "core/database/project.h"
#include "core/graph/graph_build.h"
#include "core/graph/graph_file.h"

namespace mgtool {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted = true; }

struct BuildArgs {
  std::string project, out, threshold, joints;
  std::vector<std::string> default_poses;
  int window = 10;
  int neighbours = 64;
  bool json = false, per_label = false, largest_only = false, keep_project = false, progress = false;
  bool approximate = false;
  int i = 0, j = 0;
};

void apply_joints(mg::Project& p, const std::string& list) {
  if (list.empty()) return;
  p.database.points.clear();
  p.database.point_weights.clear();
  for (const auto& name : mg::text::split_csv(list))
    if (!name.empty()) p.database.points.push_back(name);
}

// TAKE:FRAME (frame at the database rate, from the take's start) or TAKE:SECONDSs.
int default_pose_frame(const mg::Database& db, const std::string& spec) {
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw mg::InvalidArgument("--default-pose '" + spec + "': expected TAKE:FRAME or TAKE:SECONDSs");
  const std::string take = spec.substr(0, colon), at = spec.substr(colon + 1);
  for (const auto& t : db.takes) {
    if (t.name != take) continue;
    int f = 0;
    if (!at.empty() && at.back() == 's') {
      const auto s = mg::text::to_double(at.substr(0, at.size() - 1));
      if (!s) throw mg::InvalidArgument("--default-pose '" + spec + "': bad time");
      // Checked before rounding: a time past the take (1e308 s) would not fit a frame number.
      f = *s >= 0 && *s * db.rate_hz < t.frames ? static_cast<int>(std::lround(*s * db.rate_hz)) : -1;
    } else {
      const auto n = mg::text::to_int(at);
      if (!n) throw mg::InvalidArgument("--default-pose '" + spec + "': bad frame");
      f = static_cast<int>(std::clamp<std::int64_t>(*n, -1, 1 << 30));
    }
    if (f < 0 || f >= t.frames)
      throw mg::InvalidArgument(fmt::format("--default-pose '{}': take {} has frames 0 to {} at {} Hz", spec, take,
                                            t.frames - 1, db.rate_hz));
    return t.first + f;
  }
  throw mg::InvalidArgument("--default-pose '" + spec + "': no take named " + take);
}

int build(const BuildArgs& a) {
  const mg::FileStamp project_stamp = mg::file_stamp(a.project);
  mg::Project p = mg::load_project(a.project);
  apply_joints(p, a.joints);
  // The graph the project records now is what this build replaces, so it is no input.
  std::vector<std::filesystem::path> inputs = mg::input_files(p);
  if (!p.graph.empty()) inputs.pop_back();
  mg::check_outputs({{a.out, "-o", mg::FileKind::graph}}, inputs);
  const bool tty = isatty(fileno(stderr)) != 0;
  g_interrupted = false;
  auto previous = std::signal(SIGINT, on_sigint);
  struct Restore {
    decltype(previous) h;
    ~Restore() { std::signal(SIGINT, h); }
  } restore{previous};

  if (tty) fmt::print(stderr, "loading {} takes\n", p.takes.size());
  const mg::Database db = mg::build_database(p, [&](std::size_t, std::size_t) { return !g_interrupted; });
  if (g_interrupted) throw mg::Cancelled();

  mg::GraphParams gp;
  gp.window = a.window;
  gp.prune_per_label = !a.largest_only || a.per_label;
  if (!a.threshold.empty()) {
    const bool quantile = a.threshold.back() == '%';
    const auto v = mg::text::to_double(quantile ? a.threshold.substr(0, a.threshold.size() - 1) : a.threshold);
    if (!v || !(*v > 0) || (quantile && *v >= 100))
      throw mg::InvalidArgument("--threshold '" + a.threshold + "': expected D > 0 or P% (0 < P < 100)");
    if (quantile)
      gp.threshold_quantile = *v / 100;
    else
      gp.threshold = *v;
  }
  for (const auto& s : a.default_poses) gp.default_poses.push_back(default_pose_frame(db, s));
  gp.approximate = a.approximate;
  gp.approximate_neighbours = a.neighbours;

  std::string last_stage;
  int last_percent = -1;
  const auto result = mg::build_motion_graph(db, gp, [&](std::string_view stage, double f) {
    if (g_interrupted) return false;
    const int percent = static_cast<int>(f * 100);
    if ((tty || a.progress) && (stage != last_stage || percent != last_percent)) {
      if (a.progress)
        fmt::print(stderr, "{} {}%\n", stage, percent);  // a line each, for scripts
      else
        fmt::print(stderr, "\r{:<12} {:3d}%", stage, percent);
      std::fflush(stderr);
      last_stage = stage;
      last_percent = percent;
    }
    return true;
  });
  if (tty && !a.progress) fmt::print(stderr, "\r{:<20}\r", "");
  if (!a.keep_project) mg::check_unchanged(a.project, project_stamp, "the graph (and its entry in the project)");
  mg::save_graph(result.graph, a.out);
  if (!a.keep_project) {
    p.graph = std::filesystem::absolute(a.out);
    mg::check_unchanged(a.project, project_stamp, "the graph's entry in the project");
    mg::save_project(p, a.project);
  }

  const auto& s = result.stats;
  nlohmann::json j{{"graph", a.out},
                   {"frames", s.frames},
                   {"joints", s.joints},
                   {"window", s.window},
                   {"pairs", s.pairs},
                   {"threshold", s.threshold},
                   {"candidates", s.candidates},
                   {"transitions", s.transitions},
                   {"nodes", s.nodes},
                   {"edges", s.edges},
                   {"dead_ends_removed", s.dead_ends_removed},
                   {"scc_nodes", s.scc_nodes},
                   {"merged_nodes", s.merged_nodes},
                   {"default_nodes", s.default_nodes},
                   {"default_poses", result.graph.params.default_poses},
                   {"merge",
                    {{"nodes_before", s.merge.nodes_before},
                     {"nodes_after", s.merge.nodes_after},
                     {"edges_before", s.merge.edges_before},
                     {"edges_after", s.merge.edges_after}}},
                   {"seconds",
                    {{"distance", s.seconds.distance},
                     {"candidates", s.seconds.candidates},
                     {"graph", s.seconds.graph},
                     {"prune", s.seconds.prune},
                     {"merge", s.seconds.merge},
                     {"default", s.seconds.default_},
                     {"total", s.seconds.total}}},
                   {"peak_rss_mb", peak_rss_mb()}};
  if (a.approximate)
    j["approximate"] = {{"neighbours", a.neighbours},
                        {"dimensions", s.approximate.dimensions},
                        {"seeds", s.approximate.seeds},
                        {"pairs_measured", s.approximate.evaluated}};
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("{}: {} nodes, {} edges ({} transitions) from {} frames x {} points, window {}\n", a.out, s.nodes, s.edges,
             s.transitions, s.frames, s.joints, s.window);
  fmt::print("  threshold D <= {:.4g}: {} candidates of {} pairs\n", s.threshold, s.candidates, s.pairs);
  if (a.approximate)
    fmt::print(
        "  approximate search: {} pairs measured ({} neighbour pairs within reach), the threshold from a sample\n",
        s.approximate.evaluated, s.approximate.seeds);
  fmt::print("  pruning: {} transitions above threshold, {} dead-end nodes, {} nodes outside the kept part; {} kept\n",
             s.prune.above_threshold, s.dead_ends_removed, s.prune.outside_scc_nodes, s.scc_nodes);
  fmt::print("  merging: {} nodes folded; nodes {} -> {}, edges {} -> {}\n", s.merged_nodes, s.merge.nodes_before,
             s.merge.nodes_after, s.merge.edges_before, s.merge.edges_after);
  fmt::print("  default poses: {} ring nodes for {} pose(s)\n", s.default_nodes, result.graph.rings.size());
  fmt::print(
      "  seconds: distance {:.3f}, candidates {:.3f}, graph {:.3f}, prune {:.3f}, merge {:.3f}, default {:.3f}, total "
      "{:.3f}\n",
      s.seconds.distance, s.seconds.candidates, s.seconds.graph, s.seconds.prune, s.seconds.merge, s.seconds.default_,
      s.seconds.total);
  fmt::print("  peak memory {:.0f} MB\n", peak_rss_mb());
  return 0;
}

int distance(const BuildArgs& a) {
  mg::Project p = mg::load_project(a.project);
  apply_joints(p, a.joints);
  const mg::Database db = mg::build_database(p);
  const mg::DistanceEngine engine(db, a.window);
  for (int f : {a.i, a.j})
    if (!engine.valid(f))
      throw mg::InvalidArgument(
          fmt::format("frame {} does not start a window of {} frames inside one take (database: {} frames)", f,
                      a.window, db.frames));
  const mg::Alignment t = engine.pair(a.i, a.j);
  std::vector<Eigen::Vector3f> pi, pj;
  engine.window_points(a.i, pi);
  engine.window_points(a.j, pj);
  auto points = [](const std::vector<Eigen::Vector3f>& v) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& q : v) out.push_back({q.x(), q.y(), q.z()});
    return out;
  };
  const auto take_i = static_cast<std::size_t>(db.take_of(a.i)), take_j = static_cast<std::size_t>(db.take_of(a.j));
  const nlohmann::json j{{"i", a.i},
                         {"j", a.j},
                         {"take_i", db.takes[take_i].name},
                         {"frame_in_take_i", a.i - db.takes[take_i].first},
                         {"take_j", db.takes[take_j].name},
                         {"frame_in_take_j", a.j - db.takes[take_j].first},
                         {"k", a.window},
                         {"distance", t.distance},
                         {"theta", t.theta},
                         {"dx", t.dx},
                         {"dz", t.dz},
                         {"point_names", db.points},
                         {"points_i", points(pi)},
                         {"points_j", points(pj)},
                         {"weights", engine.window_weights()}};
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
    return 0;
  }
  fmt::print("D({}, {}) = {:.6g} over {} frames x {} points\n", a.i, a.j, t.distance, a.window, db.point_count());
  fmt::print("  {} frame {} against {} frame {}\n", db.takes[take_i].name, a.i - db.takes[take_i].first,
             db.takes[take_j].name, a.j - db.takes[take_j].first);
  fmt::print("  window j moved by theta {:.4f} rad, dx {:.4f} m, dz {:.4f} m (--json lists the points and weights)\n",
             t.theta, t.dx, t.dz);
  return 0;
}

}  // namespace

Action add_build_commands(CLI::App& app) {
  auto a = std::make_shared<BuildArgs>();
  CLI::App* b = app.add_subcommand("build", "Build the motion graph of a project and write it (.mggraph)");
  b->add_option("PROJECT", a->project, "project file")->required()->check(CLI::ExistingFile);
  b->add_option("-o,--output", a->out, "graph file to write (.mggraph)")->required();
  b->add_option("--window", a->window, "window k in frames at the database rate (default 10)")
      ->check(CLI::Range(1, 600));
  b->add_option("--threshold", a->threshold,
                "candidate threshold: a distance D, or P% for the P % quantile of all pairs (default 5%)");
  b->add_option("--joints", a->joints,
                "comma-separated joints or markers of the distance (default: all the takes share)");
  b->add_option("--default-pose", a->default_poses,
                "TAKE:FRAME or TAKE:SECONDSs (repeatable; default: picked from still frames)");
  b->add_flag("--per-label", a->per_label,
              "also keep the largest strongly connected part holding each label (the default)");
  b->add_flag("--largest-only", a->largest_only, "keep only the largest strongly connected part (Kovar's rule)");
  CLI::Option* approximate =
      b->add_flag("--approximate", a->approximate,
                  "find candidates among each window's nearest windows by pose features, the exact distance on those "
                  "only, instead of every pair (for databases too large for the exact scan; performance.md)");
  b->add_option("--neighbours", a->neighbours,
                "with --approximate: at most this many neighbours per window start a search (default 64)")
      ->check(CLI::Range(1, 4096))
      ->needs(approximate);
  b->add_flag("--keep-project", a->keep_project, "do not record the graph in the project");
  b->add_flag("--json", a->json, "print JSON");
  b->add_flag("--progress", a->progress,
              "print each stage's progress on stderr as lines ('distance 42%'), also when it is no terminal");
  CLI::App* d = app.add_subcommand("distance",
                                   "Distance of two global frames' windows, with the alignment and both point clouds");
  d->add_option("PROJECT", a->project, "project file")->required()->check(CLI::ExistingFile);
  d->add_option("I", a->i, "global frame at the database rate")->required();
  d->add_option("J", a->j, "global frame at the database rate")->required();
  d->add_option("--window", a->window, "window k in frames (default 10)")->check(CLI::Range(1, 600));
  d->add_option("--joints", a->joints, "comma-separated joints or markers (default: all the takes share)");
  d->add_flag("--json", a->json, "print JSON");
  return [a, b]() { return b->parsed() ? build(*a) : distance(*a); };
}

}  // namespace mgtool
