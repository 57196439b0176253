// mgtool project create | info, and mgtool sync.
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "app/mgtool/commands.h"
#include "core/base/error.h"
#include "core/base/output_guard.h"
#include "core/base/text.h"
#include "core/database/database.h"
#include "core/database/project.h"
#include "core/database/take_sync.h"

namespace mgtool {
namespace {

struct ProjectArgs {
  std::string out, manifest, project;
  double rate = 60;
  bool json = false, override_manual = false, no_drift = false, force = false;
  unsigned threads = 0;
};

int create(const ProjectArgs& a) {
  mg::Project p = mg::project_from_manifest(a.manifest);
  p.database.rate_hz = a.rate;
  std::vector<std::filesystem::path> inputs = mg::input_files(p);
  inputs.push_back(a.manifest);
  mg::check_outputs({{a.out, "OUT", mg::FileKind::project}}, inputs);
  if (mg::sniff_file_kind(a.out) == mg::FileKind::project && !a.force) {
    std::vector<std::string> lost;
    try {
      lost = mg::edits_lost(mg::load_project(a.out), p);
    } catch (const mg::ParseError& e) {
      lost.push_back(fmt::format("a project that does not load ({})", e.what()));
    }
    if (!lost.empty())
      throw mg::InvalidArgument(
          fmt::format("{}: already holds a project, and replacing it would lose {}; give --force to replace it anyway",
                      a.out, fmt::join(lost, ", ")));
  }
  mg::save_project(p, a.out);
  if (a.json)
    fmt::print("{}\n", nlohmann::json{{"project", a.out}, {"takes", p.takes.size()}}.dump(2));
  else
    fmt::print("{}: {} takes from {}\n", a.out, p.takes.size(), a.manifest);
  return 0;
}

int info(const ProjectArgs& a) {
  const mg::Project p = mg::load_project(a.project);
  // Frames as the graph will see them: the database at its common rate.
  const mg::Database db = mg::build_database(p);
  int sensors = 0, synced = 0;
  std::set<std::string> labels;
  for (const auto& e : p.takes) {
    sensors += static_cast<int>(e.sensors.size());
    for (const auto& s : e.sensors) synced += s.sync.source != mg::SensorSync::Source::none;
    for (const auto& l : e.labels) labels.insert(l.name);
  }
  const auto outside = mg::files_outside_folder(p);
  nlohmann::json outside_json = nlohmann::json::array();
  for (const auto& f : outside) outside_json.push_back({{"path", f.path.string()}, {"role", f.role}});
  const nlohmann::json j{
      {"takes", p.takes.size()},        {"frames", db.frames},   {"files_outside_folder", outside_json},
      {"rate_hz", p.database.rate_hz},  {"sensors", sensors},    {"synchronised_sensors", synced},
      {"labels", labels.size()},        {"label_names", labels}, {"points", db.points},
      {"sensor_sites", db.sensor_sites}};
  if (a.json) {
    fmt::print("{}\n", j.dump(2));
  } else {
    fmt::print(
        "{}\n  takes    {}\n  frames   {} at {} Hz ({:.1f} s)\n  points   {}\n  sensors  {} ({} synchronised) at {}\n  "
        "labels   {}\n",
        a.project, p.takes.size(), db.frames, p.database.rate_hz, db.frames / p.database.rate_hz, db.points.size(),
        sensors, synced, fmt::join(db.sensor_sites, ", "), labels.size());
    if (!outside.empty()) {
      fmt::print("  outside the project's folder ({} files; check that you expect them):\n", outside.size());
      for (const auto& f : outside) fmt::print("    {}  ({})\n", mg::text::sanitize_utf8(f.path.string()), f.role);
    }
  }
  return 0;
}

int sync(const ProjectArgs& a) {
  const mg::FileStamp stamp = mg::file_stamp(a.project);
  mg::Project p = mg::load_project(a.project);
  mg::SyncOptions o;
  o.estimate_drift = !a.no_drift;
  const bool tty = isatty(fileno(stderr)) != 0;
  const auto reports =
      mg::synchronise_project(p, o, a.override_manual, a.threads, [&](std::size_t done, std::size_t total) {
        if (tty) fmt::print(stderr, "\rsynchronising {}/{}", done, total);
        return true;
      });
  if (tty) fmt::print(stderr, "\n");
  mg::check_unchanged(a.project, stamp, "the synchronisation");
  mg::save_project(p, a.project);
  nlohmann::json takes = nlohmann::json::array();
  int failed = 0;
  for (const auto& r : reports) {
    nlohmann::json e{{"take", r.take},
                     {"sensor", r.sensor},
                     {"offset_s", r.result.offset_s},
                     {"rate_ratio", r.result.rate_ratio},
                     {"confidence", r.result.confidence},
                     {"correlation", r.result.correlation},
                     {"drift_estimated", r.result.drift_estimated},
                     {"kept_manual", r.kept_manual},
                     {"low_confidence", r.low_confidence}};
    if (!r.error.empty()) {
      e["error"] = r.error;
      ++failed;
    }
    takes.push_back(e);
  }
  if (a.json) {
    fmt::print("{}\n", nlohmann::json{{"takes", takes}}.dump(2));
  } else {
    for (const auto& r : reports) {
      if (!r.error.empty())
        fmt::print("{:<16} {:<16} error: {}\n", r.take, r.sensor, r.error);
      else
        fmt::print("{:<16} {:<16} offset {:+.3f} s  ratio {:.5f}  confidence {:.2f}{}\n", r.take, r.sensor,
                   r.result.offset_s, r.result.rate_ratio, r.result.confidence,
                   r.kept_manual      ? "  (manual, kept)"
                   : r.low_confidence ? "  (unsure: session offset used)"
                                      : "");
    }
  }
  return failed > 0 ? 1 : 0;
}

}  // namespace

Action add_project_commands(CLI::App& app) {
  auto a = std::make_shared<ProjectArgs>();
  CLI::App* project = app.add_subcommand("project", "Create or inspect a project (.mgproj)");
  project->require_subcommand(1);
  CLI::App* c = project->add_subcommand("create", "Create a project from a manifest CSV");
  c->add_option("OUT", a->out, "project file to write (.mgproj)")->required();
  c->add_option("--manifest", a->manifest, "manifest CSV: take, action, motion, sensor, sensor_site, ...")->required();
  c->add_option("--rate", a->rate, "database frame rate in Hz (default 60)")->check(CLI::Range(1.0, 1000.0));
  c->add_flag("--json", a->json, "print JSON");
  c->add_flag("--force", a->force,
              "replace an existing project even when its edits (sync, labels, graph) would be lost");
  CLI::App* i = project->add_subcommand("info", "Summarise a project");  // chosen when create is not
  i->add_option("PROJECT", a->project, "project file")->required()->check(CLI::ExistingFile);
  i->add_flag("--json", a->json, "print JSON");
  return [a, c]() { return c->parsed() ? create(*a) : info(*a); };  // else `info` was chosen
}

Action add_sync_command(CLI::App& app) {
  auto a = std::make_shared<ProjectArgs>();
  CLI::App* s = app.add_subcommand(
      "sync", "Estimate sensor clock offsets (and drift) against the motion; store them in the project");
  s->add_option("PROJECT", a->project, "project file")->required()->check(CLI::ExistingFile);
  s->add_flag("--json", a->json, "print JSON");
  s->add_flag("--override-manual", a->override_manual, "re-estimate sensors the user synchronised by hand");
  s->add_flag("--no-drift", a->no_drift, "keep every rate ratio at 1");
  s->add_option("--threads", a->threads, "worker threads (default: all cores)")->check(CLI::Range(0u, 256u));
  return [a]() { return sync(*a); };
}

}  // namespace mgtool
