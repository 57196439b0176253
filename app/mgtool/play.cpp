// mgtool play: drive a motion graph with a recorded sensor stream, write the synthesized motion
// as BVH, the walk as JSON and, on request, the search trace (why each frame went as it did).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/commands.h"
#include "app/mgtool/graph_project.h"
#include "app/mgtool/search_options.h"
#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/output_guard.h"
#include "core/database/database.h"
#include "core/database/project.h"
#include "core/graph/graph_file.h"
#include "core/mocap/bvh.h"
#include "core/runtime/playback.h"
#include "core/runtime/search_settings.h"
#include "core/runtime/search_trace.h"
#include "core/sensors/accel_csv.h"
#include "core/sensors/live_input.h"

namespace mgtool {

using mg::ix;
namespace {

namespace fs = std::filesystem;

struct PlayArgs {
  std::string graph, project, sensor, site, out, walk, trace;
  std::string mode{mg::search_mode_name(mg::kDefaultSearchMode)};
  std::vector<std::string> settings;
  std::string preset;  ///< --preset (match mode), "" for none
  bool json = false;
};

int play(const PlayArgs& a) {
  const mg::SearchSettings settings = search_settings_from(a.mode, a.preset, a.settings);
  const mg::MotionGraph graph = mg::load_graph(a.graph);
  const mg::Project project = mg::load_project(project_of_graph(a.graph, a.project));
  std::vector<std::filesystem::path> inputs = mg::input_files(project);
  inputs.insert(inputs.end(), {a.graph, a.sensor});
  if (a.out.empty() && a.walk.empty() && a.trace.empty())
    throw mg::InvalidArgument(
        "nothing to write: give -o for the motion (BVH), --walk for the walk, --trace for the search trace");
  std::vector<mg::PlannedOutput> outputs;
  if (!a.out.empty()) outputs.push_back({a.out, "-o", mg::FileKind::bvh});
  if (!a.walk.empty()) outputs.push_back({a.walk, "--walk", mg::FileKind::walk});
  if (!a.trace.empty()) outputs.push_back({a.trace, "--trace", mg::FileKind::trace});
  mg::check_outputs(outputs, inputs);
  const mg::Database db = mg::build_database(project);

  // The recorded stream: one sensor per database site.
  mg::LiveFrames input;
  try {
    input =
        mg::to_live_frames(mg::streams_for_sites(mg::read_accel_csv(a.sensor), db.sensor_sites, a.site), db.rate_hz);
  } catch (const mg::InvalidArgument& e) {
    throw mg::InvalidArgument(a.sensor + ": " + e.what());
  } catch (const std::bad_alloc&) {
    mg::throw_out_of_memory(a.sensor);
  }
  const mg::Playback played = mg::play_stream(graph, db, input, settings, !a.out.empty());

  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  int clip = -1, transitions = 0;
  for (std::size_t t = 0; t < played.walk.size(); ++t) {
    const mg::PlayedFrame& s = played.walk[t];
    if (s.clip != clip) {
      const auto& e = graph.edge(s.clip);
      nlohmann::ordered_json row{{"time_s", static_cast<double>(t) / db.rate_hz},
                                 {"clip", s.clip},
                                 {"from_node", e.from},
                                 {"to_node", e.to},
                                 {"frame", s.frame},
                                 {"take", db.takes[ix(db.take_of(s.frame))].name},
                                 {"labels", e.labels},
                                 {"ring", e.ring}};
      row["d_min"] = std::isfinite(s.d_min) ? nlohmann::ordered_json(s.d_min) : nlohmann::ordered_json(nullptr);
      row["threshold"] = s.threshold;
      steps.push_back(row);
      clip = s.clip;
    }
    if (s.left_by >= 0) {
      ++transitions;
      steps.back()["left_by"] = s.left_by;
    }
  }
  if (!a.out.empty()) mg::write_bvh(a.out, *played.skeleton, *played.motion);
  nlohmann::ordered_json summary{{"frames", input.frames},
                                 {"rate_hz", db.rate_hz},
                                 {"mode", a.mode},
                                 {"clips_entered", steps.size()},
                                 {"transitions", transitions}};
  if (!a.out.empty()) summary["bvh"] = a.out;
  if (!a.walk.empty()) {
    nlohmann::ordered_json w{{"format", "motion-graph-studio.walk"}};
    w.update(summary);
    w["graph"] = a.graph;
    w["sensor"] = a.sensor;
    w["walk"] = steps;
    mg::write_file_atomic(a.walk, w.dump(1) + "\n");
    summary["walk"] = a.walk;
  }
  if (!a.trace.empty()) {
    mg::write_file_atomic(a.trace, mg::search_trace_json(graph, db, played, {a.graph, a.sensor, a.mode}));
    summary["trace"] = a.trace;
  }
  if (a.json)
    fmt::print("{}\n", summary.dump(2));
  else
    fmt::print("{}: {} frames at {} Hz through {} clips ({} transitions), mode {}\n",
               !a.out.empty()    ? a.out
               : !a.walk.empty() ? a.walk
                                 : a.trace,
               input.frames, db.rate_hz, steps.size(), transitions, a.mode);
  return 0;
}

}  // namespace

Action add_play_command(CLI::App& app) {
  auto a = std::make_shared<PlayArgs>();
  CLI::App* p = app.add_subcommand(
      "play", "Drive a motion graph with a recorded sensor stream; write the motion (BVH) and the walk");
  p->add_option("GRAPH", a->graph, "motion graph (.mggraph)")->required()->check(CLI::ExistingFile);
  p->add_option("--sensor", a->sensor, "accelerometer CSV (with gyroscope columns when there are)")
      ->required()
      ->check(CLI::ExistingFile);
  p->add_option("--site", a->site, "database site the file's single sensor is worn at (when its name does not say)");
  p->add_option("-o,--output", a->out, "BVH file to write (takes with skeletons); without it only the walk is written");
  p->add_option("--walk", a->walk, "JSON file for the walk: each clip entered with its time, d_min and threshold");
  p->add_option("--trace", a->trace,
                "JSON file for the search trace: per frame the rule that decided and the best candidates");
  p->add_option("--project", a->project,
                "the project the graph was built from (default: the one beside the graph that records it)")
      ->check(CLI::ExistingFile);
  p->add_option("--mode", a->mode, "search mode: match (ours, default) or paper")
      ->check(CLI::IsMember(mg::search_modes()));
  p->add_option("--set", a->settings, "KEY=VALUE setting of the mode (repeatable; `mgtool settings` lists the keys)");
  add_preset_option(p, a->preset);
  p->add_flag("--json", a->json, "print a JSON summary");
  return [a]() { return play(*a); };
}

}  // namespace mgtool
