// mgtool review: every transition of a motion graph played as the Synthesizer plays it and
// measured (foot skate, angular velocity jump, root speed change), as a table and a summary.
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/commands.h"
#include "app/mgtool/graph_project.h"
#include "core/base/index.h"
#include "core/database/database.h"
#include "core/database/project.h"
#include "core/graph/graph_file.h"
#include "core/review/pruning_summary.h"
#include "core/review/transition_quality.h"

namespace mgtool {

using mg::ix;
namespace {

struct ReviewArgs {
  std::string graph, project;
  int worst = 10;
  unsigned threads = 0;
  bool json = false;
};

int review(const ReviewArgs& a) {
  const mg::MotionGraph graph = mg::load_graph(a.graph);
  const mg::Project project = mg::load_project(project_of_graph(a.graph, a.project));
  const mg::Database db = mg::build_database(project);
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto measured = mg::measure_transitions(db, graph, a.threads, [&](std::size_t done, std::size_t total) {
    if (tty && (done % 50 == 0 || done == total)) fmt::print(stderr, "\rmeasuring {}/{}", done, total);
    return true;
  });
  if (tty) fmt::print(stderr, "\n");
  // The feet the measures used: the skeleton's (every take of the database shares it).
  std::vector<std::string> feet;
  for (const auto& t : db.takes)
    if (t.skeleton) {
      for (const int j : mg::foot_joints(*t.skeleton)) feet.push_back(t.skeleton->joints[ix(j)].name);
      break;
    }
  const auto labels = mg::labels_into(graph);
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& m : measured) {
    const mg::GraphEdge& e = graph.edge(m.edge);
    const mg::TransitionReview cuts = mg::review_key(graph, m.edge);
    rows.push_back({{"edge", m.edge},
                    {"from_node", e.from},
                    {"to_node", e.to},
                    {"source_take", cuts.from_take},
                    {"source_frame", cuts.from_frame},
                    {"destination_take", cuts.to_take},
                    {"destination_frame", cuts.to_frame},
                    {"labels", labels[ix(e.to)]},
                    {"distance", e.distance},
                    {"turn_deg", e.alignment.theta * 180 / M_PI},
                    {"foot_skate_cm", m.quality.foot_skate_cm},
                    {"max_angular_velocity_jump_dps", m.quality.max_angular_velocity_jump_dps},
                    {"root_speed_change_mps", m.quality.root_speed_change_mps},
                    {"review", "unreviewed"}});
  }
  // Every element by kind and reason, kept ones as "kept" (a count of none is left out), and
  // the labels whose clips pruning (or an edit) took out, with how many of how many.
  const mg::PruningSummary pruning = mg::pruning_summary(graph);
  nlohmann::ordered_json removed = nlohmann::ordered_json::object(), nodes = nlohmann::ordered_json::object();
  for (const char* kind : {"clip", "transition", "self_loop"}) removed[kind] = nlohmann::ordered_json::object();
  const auto put = [](nlohmann::ordered_json& counts, const char* key, std::size_t n) {
    if (n > 0) counts[key] = n;
  };
  put(nodes, "kept", ix(pruning.kept_nodes));
  put(removed["clip"], "kept", ix(pruning.kept_clips));
  put(removed["transition"], "kept", ix(pruning.kept_transitions));
  put(removed["self_loop"], "kept", ix(pruning.kept_self_loops));
  for (const mg::PruningGroup& g : pruning.reasons) {
    const char* reason = mg::to_string(g.reason);
    put(nodes, reason, g.nodes.size());
    put(removed["clip"], reason, g.clips.size());
    put(removed["transition"], reason, g.transitions.size());
    put(removed["self_loop"], reason, g.self_loops.size());
  }
  nlohmann::ordered_json lost = nlohmann::ordered_json::array();
  for (const mg::LabelLoss* l : pruning.labels_that_lost_clips())
    lost.push_back({{"label", l->label}, {"clips", l->clips}, {"removed_clips", l->removed_clips.size()}});
  nlohmann::ordered_json worst = nlohmann::ordered_json::object();
  for (const char* key : {"foot_skate_cm", "max_angular_velocity_jump_dps", "root_speed_change_mps"}) {
    std::vector<std::size_t> order(rows.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return rows[x][key].get<double>() > rows[y][key].get<double>();
    });
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < order.size() && static_cast<int>(i) < a.worst; ++i)
      list.push_back({{"edge", rows[order[i]]["edge"]}, {key, rows[order[i]][key]}});
    worst[key] = list;
  }
  const nlohmann::ordered_json summary{{"graph", a.graph},
                                       {"transitions", rows.size()},
                                       {"feet", feet},
                                       {"edges", removed},
                                       {"nodes", nodes},
                                       {"labels_that_lost_clips", lost},
                                       {"marks", {{"unreviewed", rows.size()}, {"accepted", 0}, {"rejected", 0}}},
                                       {"worst", worst}};
  if (a.json) {
    fmt::print("{}\n", nlohmann::ordered_json{{"transitions", rows}, {"summary", summary}}.dump(2));
    return 0;
  }
  fmt::print("{:>6}  {:<28} {:<28} {:>10} {:>8} {:>10} {:>9}\n", "edge", "from (take:frame)", "to (take:frame)",
             "distance", "skate cm", "jump deg/s", "root m/s");
  for (const auto& r : rows)
    fmt::print("{:>6}  {:<28} {:<28} {:>10.4g} {:>8.2f} {:>10.1f} {:>9.3f}\n", r["edge"].get<int>(),
               fmt::format("{}:{}", r["source_take"].get<std::string>(), r["source_frame"].get<int>()),
               fmt::format("{}:{}", r["destination_take"].get<std::string>(), r["destination_frame"].get<int>()),
               r["distance"].get<double>(), r["foot_skate_cm"].get<double>(),
               r["max_angular_velocity_jump_dps"].get<double>(), r["root_speed_change_mps"].get<double>());
  fmt::print("\n{}: {} transitions kept, measured on feet {}\n", a.graph, rows.size(), fmt::join(feet, ", "));
  for (const auto& [kind, reasons] : removed.items()) {
    std::vector<std::string> parts;
    for (const auto& [reason, n] : reasons.items()) parts.push_back(fmt::format("{} {}", n.get<int>(), reason));
    fmt::print("  {:<11} {}\n", kind, parts.empty() ? std::string("none") : fmt::format("{}", fmt::join(parts, ", ")));
  }
  std::vector<std::string> losses;
  for (const auto& l : lost)
    losses.push_back(fmt::format("{} {} of {}", l["label"].get<std::string>(), l["removed_clips"].get<std::size_t>(),
                                 l["clips"].get<int>()));
  fmt::print("  clips lost  {}\n",
             losses.empty() ? std::string("no label lost a clip") : fmt::format("{}", fmt::join(losses, ", ")));
  fmt::print("  marks       {} unreviewed, 0 accepted, 0 rejected\n", rows.size());
  for (const auto& [key, list] : worst.items()) {
    std::vector<std::string> parts;
    for (const auto& w : list) parts.push_back(fmt::format("{} ({:.3g})", w["edge"].get<int>(), w[key].get<double>()));
    fmt::print("  worst by {}: {}\n", key, fmt::join(parts, ", "));
  }
  return 0;
}

}  // namespace

Action add_review_command(CLI::App& app) {
  auto a = std::make_shared<ReviewArgs>();
  CLI::App* r =
      app.add_subcommand("review",
                         "Play every transition of a motion graph as the synthesizer does and measure it: foot skate, "
                         "angular velocity jump, root speed change");
  r->add_option("GRAPH", a->graph, "motion graph (.mggraph)")->required()->check(CLI::ExistingFile);
  r->add_option("--project", a->project,
                "the project the graph was built from (default: the one beside the graph that records it)")
      ->check(CLI::ExistingFile);
  r->add_option("--worst", a->worst, "how many of the worst transitions to list per measure (default 10)")
      ->check(CLI::Range(0, 1000));
  r->add_option("--threads", a->threads, "worker threads (default: the machine's cores)")->check(CLI::Range(0, 256));
  r->add_flag("--json", a->json, "print JSON: `transitions` (one entry per kept transition) and `summary`");
  return [a]() { return review(*a); };
}

}  // namespace mgtool
