// mgtool live: the online search driven by worn controllers (through the device manager) or by
// controller captures replayed through their drivers; prints the walk as it goes and a summary.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <deque>
#include <map>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/bench_common.h"
#include "app/mgtool/commands.h"
#include "app/mgtool/graph_project.h"
#include "app/mgtool/search_options.h"
#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/limits.h"
#include "core/database/project.h"
#include "core/devices/driver.h"
#include "core/devices/fake_backend.h"
#include "core/devices/hidapi_transport.h"
#include "core/graph/graph_file.h"
#include "core/live/live_session.h"
#include "core/runtime/live_runner.h"
#include "core/runtime/search_settings.h"

namespace mgtool {
namespace {

using clock = std::chrono::steady_clock;

struct LiveArgs {
  std::string graph, project;
  std::vector<std::string> devices, replays, settings;
  std::string preset;  ///< --preset (match mode), "" for none
  std::string mode{mg::search_mode_name(mg::kDefaultSearchMode)};
  double seconds = 0;  // 0: until the replays end (devices: 60 s)
  bool realtime = false, json = false;
};

std::atomic<bool> interrupted{false};

// "X=SITE" -> (X, SITE), the site one of the database's.
std::pair<std::string, int> source_and_site(const std::string& arg, const std::string& option, const mg::Database& db) {
  const auto eq = arg.rfind('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw mg::InvalidArgument(fmt::format("{} {}: expected SOURCE=SITE", option, arg));
  const std::string site = arg.substr(eq + 1);
  const auto it = std::find(db.sensor_sites.begin(), db.sensor_sites.end(), site);
  if (it == db.sensor_sites.end())
    throw mg::InvalidArgument(fmt::format("{} {}: '{}' is not a sensor site of the graph's database ({})", option, arg,
                                          site, fmt::join(db.sensor_sites, ", ")));
  return {arg.substr(0, eq), static_cast<int>(it - db.sensor_sites.begin())};
}

std::string label_text(const std::vector<std::string>* labels) {
  if (!labels || labels->empty()) return "-";
  return fmt::format("{}", fmt::join(*labels, "+"));
}

// What every run of the loop collects: the walk (clips entered), label spans, latencies.
struct Report {
  nlohmann::ordered_json walk = nlohmann::ordered_json::array();
  std::vector<std::tuple<std::string, double, double>> spans;  // label, start, end
  std::vector<double> latency_ms;
  int frames = 0, clip = -1, held = 0;
  int caught_up = 0;  // frames of the rate probe's time, made at once when the search started
  double first_time = NAN, last_time = NAN;
  bool json = false;

  void take(const mg::LiveStep& s, const mg::MotionGraph& graph, const mg::Database& db, double latency) {
    ++frames;
    held += s.held;
    if (std::isfinite(latency))
      latency_ms.push_back(latency);
    else
      ++caught_up;
    if (std::isnan(first_time)) first_time = s.time_s;
    last_time = s.time_s;
    const std::string label = label_text(s.labels);
    const double t = s.time_s - first_time;
    if (spans.empty() || std::get<0>(spans.back()) != label) spans.emplace_back(label, t, t);
    std::get<2>(spans.back()) = t + 1.0 / db.rate_hz;
    if (s.search.clip == clip || s.search.clip < 0) return;
    clip = s.search.clip;
    const auto& e = graph.edge(clip);
    nlohmann::ordered_json row{
        {"time_s", t},  {"label", label},          {"clip", clip},
        {"node", e.to}, {"frame", s.search.frame}, {"take", db.takes[mg::ix(db.take_of(s.search.frame))].name}};
    row["d_min"] = std::isfinite(s.search.d_min) ? nlohmann::ordered_json(s.search.d_min) : nlohmann::ordered_json();
    row["threshold"] = s.search.threshold;
    if (!json)
      fmt::print("{:9.3f} s  {:<20} clip {:>5}  node {:>4}  d_min {}\n", t, label, clip, e.to,
                 std::isfinite(s.search.d_min) ? fmt::format("{:.4f}", s.search.d_min) : "-");
    walk.push_back(row);
  }
};

int live(const LiveArgs& a) {
  if (a.devices.empty() == a.replays.empty())
    throw mg::InvalidArgument(
        "give the controllers with --device ID=SITE or the captures with --replay CAPTURE=SITE "
        "(one per sensor site), not both and not neither");
  const mg::SearchSettings settings = search_settings_from(a.mode, a.preset, a.settings);
  const mg::MotionGraph graph = mg::load_graph(a.graph);
  const mg::Project project = mg::load_project(project_of_graph(a.graph, a.project));
  const mg::Database db = mg::build_database(project);

  const std::string option = a.devices.empty() ? "--replay" : "--device";
  std::vector<std::pair<std::string, int>> sources;
  for (const auto& arg : a.devices.empty() ? a.replays : a.devices) sources.push_back(source_and_site(arg, option, db));
  std::vector<int> site_source(db.sensor_sites.size(), -1);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    int& taken = site_source[mg::ix(sources[i].second)];
    if (taken >= 0)
      throw mg::InvalidArgument(
          fmt::format("{}: two sources for the site '{}'", option, db.sensor_sites[mg::ix(sources[i].second)]));
    taken = static_cast<int>(i);
  }
  for (std::size_t s = 0; s < site_source.size(); ++s)
    if (site_source[s] < 0)
      throw mg::InvalidArgument(fmt::format("no source for the site '{}' (the graph's database has {}: {})",
                                            db.sensor_sites[s], db.sensor_sites.size(),
                                            fmt::join(db.sensor_sites, ", ")));

  Report report;
  report.json = a.json;
  nlohmann::ordered_json device_rows = nlohmann::ordered_json::array();
  std::int64_t dropped = 0;
  const double limit_s = a.seconds > 0 ? a.seconds : (a.devices.empty() ? INFINITY : 60.0);

  if (!a.replays.empty() && !a.realtime) {
    // As fast as it can: one thread, the earliest pending sample of any capture next.
    std::vector<mg::HidCapture> captures;
    std::vector<std::unique_ptr<mg::ReplayTransport>> transports;
    std::vector<std::unique_ptr<mg::ControllerDriver>> drivers;
    std::vector<double> rates(db.sensor_sites.size());
    std::vector<std::deque<mg::ImuSample>> pending(sources.size());  // read, not yet pushed
    bool gyro = true;
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const std::string& file = sources[i].first;
      captures.push_back(mg::read_hid_capture(file));
      const mg::HidCapture& capture = captures.back();
      const auto kind = mg::controller_kind(capture.vendor_id, capture.product_id);
      if (!kind)
        throw mg::InvalidArgument(fmt::format("{}: vendor {:04x} product {:04x} is not a supported controller", file,
                                              capture.vendor_id, capture.product_id));
      transports.push_back(std::make_unique<mg::ReplayTransport>(capture));
      drivers.push_back(mg::make_driver(*kind, capture.bus, *transports.back()));
      const std::string why = drivers.back()->start(static_cast<int>(i) + 1);
      if (!why.empty()) throw mg::InvalidArgument(fmt::format("{}: the driver did not start: {}", file, why));
      while (pending[i].size() < mg::kRateProbeSamples)
        if (auto s = drivers.back()->next(std::chrono::milliseconds(1000)))
          pending[i].push_back(std::move(*s));
        else
          break;
      rates[mg::ix(sources[i].second)] = mg::measured_rate(pending[i], mg::nominal_rate_hz(*kind), file);
      gyro = gyro && !pending[i].empty() && pending[i].front().gyro_dps.has_value();
    }
    mg::LiveRunner runner(graph, db, settings, rates, {}, gyro && db.gyro_everywhere(), false);
    std::vector<std::optional<mg::ImuSample>> head(drivers.size());
    std::vector<std::int64_t> samples(drivers.size(), 0);
    const auto advance = [&](std::size_t i) {
      if (!pending[i].empty()) {
        head[i] = std::move(pending[i].front());
        pending[i].pop_front();
      } else {
        head[i] = drivers[i]->next(std::chrono::milliseconds(1000));
      }
    };
    for (std::size_t i = 0; i < drivers.size(); ++i) advance(i);
    while (!interrupted) {
      std::size_t pick = drivers.size();
      for (std::size_t i = 0; i < drivers.size(); ++i)
        if (head[i] && (pick == drivers.size() || head[i]->time_s < head[pick]->time_s)) pick = i;
      if (pick == drivers.size()) break;
      if (head[pick]->time_s > limit_s) break;
      const auto started = clock::now();
      runner.push(sources[pick].second, *head[pick]);
      ++samples[pick];
      for (const auto& step : runner.run_ready())
        report.take(step, graph, db, std::chrono::duration<double, std::milli>(clock::now() - started).count());
      advance(pick);
    }
    for (std::size_t i = 0; i < sources.size(); ++i)
      device_rows.push_back(
          {{"source", sources[i].first},
           {"site", db.sensor_sites[mg::ix(sources[i].second)]},
           {"kind", mg::controller_id(*mg::controller_kind(captures[i].vendor_id, captures[i].product_id))},
           {"reports", captures[i].input.size()},
           {"samples", samples[i]},
           {"rate_hz", rates[mg::ix(sources[i].second)]},
           {"calibrated", drivers[i]->calibrated()}});
  } else {
    // Devices (or captures on the wall clock) through the device manager.
    const auto origin = clock::now();
    std::unique_ptr<mg::DeviceBackend> backend;
    if (!a.replays.empty()) {
      std::vector<std::pair<std::string, mg::HidCapture>> captures;
      captures.reserve(sources.size());
      for (const auto& [file, site] : sources) captures.emplace_back(file, mg::read_hid_capture(file));
      backend = std::make_unique<mg::ReplayBackend>(captures, origin);
    } else {
      backend = std::make_unique<mg::HidapiBackend>(origin);
    }
    mg::DeviceManager manager(*backend, {});
    manager.start();
    // Which slot feeds which site: wait (up to 5 s) until every source has come up.
    std::map<int, int> slot_site;
    const auto wait_until = clock::now() + std::chrono::seconds(5);
    while (slot_site.size() < sources.size() && clock::now() < wait_until && !interrupted) {
      for (const auto& d : manager.devices())
        for (const auto& [id, site] : sources)
          if ((d.identity == id || d.info.path == id) && d.connected && !slot_site.count(d.device))
            slot_site[d.device] = site;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (const auto& e : manager.events())
      if (e.kind == mg::DeviceEvent::Kind::failed) fmt::print(stderr, "{}\n", e.text);
    if (slot_site.size() < sources.size()) {
      manager.stop();
      throw mg::InvalidArgument(
          fmt::format("{} of the {} controllers given came up within 5 s (see `mgtool devices` for their ids)",
                      slot_site.size(), sources.size()));
    }
    mg::LiveSession session(graph, db, settings, manager, slot_site, {});
    while (!interrupted) {
      const double now_s = std::chrono::duration<double>(clock::now() - origin).count();
      if (session.started() && now_s - session.started_s() > limit_s) break;
      for (const auto& step : session.poll(now_s)) {
        const double done = std::chrono::duration<double>(clock::now() - origin).count();
        report.take(step, graph, db, session.latency_ms(step, done));
      }
      if (!session.any_connected()) break;  // every controller (or replay) is gone
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    manager.stop();
    for (const auto& d : manager.devices()) {
      if (!slot_site.count(d.device)) continue;
      dropped += d.dropped;
      device_rows.push_back({{"source", d.identity},
                             {"site", db.sensor_sites[mg::ix(slot_site[d.device])]},
                             {"kind", mg::controller_id(d.info.kind)},
                             {"samples", d.samples},
                             {"dropped", d.dropped},
                             {"calibrated", d.calibrated}});
    }
  }

  nlohmann::ordered_json labels = nlohmann::ordered_json::array();
  for (const auto& [label, start, end] : report.spans)
    labels.push_back({{"label", label}, {"start_s", start}, {"end_s", end}});
  nlohmann::ordered_json summary{{"frames", report.frames},
                                 {"rate_hz", db.rate_hz},
                                 {"mode", a.mode},
                                 {"held_frames", report.held},
                                 {"caught_up_frames", report.caught_up},
                                 {"devices", device_rows},
                                 {"labels", labels},
                                 {"latency_ms",
                                  {{"median", quantile(report.latency_ms, 0.5)},
                                   {"p99", quantile(report.latency_ms, 0.99)},
                                   {"max", quantile(report.latency_ms, 1.0)}}},
                                 {"dropped", dropped}};
  if (a.json) {
    summary["walk"] = report.walk;
    fmt::print("{}\n", summary.dump(1));
    return 0;
  }
  fmt::print("{} frames at {} Hz, mode {}{}\n", report.frames, db.rate_hz, a.mode,
             report.held ? fmt::format(", {} frames held for a lagging controller", report.held) : "");
  fmt::print("labels shown:\n");
  for (const auto& [label, start, end] : report.spans) fmt::print("  {:8.3f} - {:8.3f} s  {}\n", start, end, label);
  for (const auto& d : device_rows)
    fmt::print("{} ({}) at {}: {} samples{}\n", d["source"].get<std::string>(), d["kind"].get<std::string>(),
               d["site"].get<std::string>(), d["samples"].get<std::int64_t>(),
               d["calibrated"].get<bool>() ? "" : ", nominal calibration");
  fmt::print("latency per frame: median {:.3f} ms, p99 {:.3f} ms, max {:.3f} ms{}\n", quantile(report.latency_ms, 0.5),
             quantile(report.latency_ms, 0.99), quantile(report.latency_ms, 1.0),
             a.devices.empty() && !a.realtime ? " (processing; replay as fast as it can)" : " (arrival to pose)");
  if (report.caught_up > 0)
    fmt::print(
        "{} frames of the first 0.5 s (while each controller's rate was measured) were made at the start, "
        "not counted in the latency\n",
        report.caught_up);
  return 0;
}

}  // namespace

Action add_live_command(CLI::App& app) {
  auto a = std::make_shared<LiveArgs>();
  CLI::App* c = app.add_subcommand(
      "live", "Run the online search from worn controllers or replayed captures; print the walk as it goes");
  c->add_option("GRAPH", a->graph, "motion graph (.mggraph)")->required()->check(CLI::ExistingFile);
  c->add_option("--device", a->devices, "controller ID=SITE (ID: its serial or path, as `mgtool devices` lists them)");
  c->add_option("--replay", a->replays, "capture CAPTURE=SITE, replayed through its controller's driver");
  c->add_option("--mode", a->mode, "search: match (default) or paper")->check(CLI::IsMember({"match", "paper"}));
  c->add_option("--set", a->settings, "search setting KEY=VALUE (mgtool settings lists them)");
  add_preset_option(c, a->preset);
  c->add_option("--seconds", a->seconds, "stop after this long (default: the end of the replays; 60 s live)")
      ->check(CLI::Range(0.001, mg::kMaxRecordingSeconds));
  c->add_flag("--realtime", a->realtime, "replay at the recorded pace (through the device manager)");
  c->add_option("--project", a->project, "the project the graph was built from (default: the one beside it)")
      ->check(CLI::ExistingFile);
  c->add_flag("--json", a->json, "print JSON (the walk and the summary) at the end");
  return [a]() {
    std::signal(SIGINT, [](int) { interrupted = true; });
    return live(*a);
  };
}

}  // namespace mgtool
