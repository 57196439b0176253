// How long the editor's GUI thread goes without handling an event while its background jobs
// run: the gaps between the ticks of a 1 ms timer on the GUI thread, as percentiles, for the
// window idle and while the viewport redraws at every turn (the baselines, measured in the same
// run), and while a project's takes are imported, a graph is built, a take is played through
// the graph and an evaluation runs, all on the demo performer as a project. Run under Xvfb:
//   xvfb-run -a -s "-screen 0 2048x1300x24" build/dev/tests/bench/bench_gui_latency [--quick] [--json]
// --quick measures the idle window, the imports and the redraws only (the test suite's smoke run).
// --project P.mgproj opens that project instead (a large one, with its graph) and measures the
// opening until its graph and distances are ready, then the graph view, the distance view and the
// transition inspector each showing 40 elements in turn, one per turn of the event loop.
#include <QApplication>
#include <QElapsedTimer>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTest>
#include <QTimer>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <QDockWidget>
#include "app/mgtool/bench_common.h"
#include "core/database/project.h"
#include "core/demo/demo.h"
#include "core/devices/fake_backend.h"
#include "editor/controllers/live_controller.h"
#include "editor/controllers/review_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/build_graph_job.h"
#include "editor/jobs/evaluation_job.h"
#include "editor/jobs/playback_job.h"
#include "editor/main_window.h"
#include "editor/viewport/gl_setup.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/build_dialog.h"
#include "editor/views/evaluation_view.h"
#include "editor/views/graph_view.h"
#include "editor/views/transition_inspector.h"

namespace {

using mg::editor::MainWindow;

struct Figures {
  std::string scenario;
  double seconds = 0;
  std::vector<double> gaps_ms;  ///< between consecutive ticks of the probe
};

// Runs `start` (which starts the work) and turns the event loop until `done()` (or `limit_s`),
// recording the gaps between the ticks of a 1 ms timer on this (the GUI) thread.
Figures measure(const std::string& name, const std::function<void()>& start, const std::function<bool()>& done,
                double limit_s = 300) {
  Figures f;
  f.scenario = name;
  QElapsedTimer clock, since;
  QTimer probe;
  probe.setTimerType(Qt::PreciseTimer);
  QObject::connect(&probe, &QTimer::timeout, [&]() {
    f.gaps_ms.push_back(static_cast<double>(since.nsecsElapsed()) / 1e6);
    since.restart();
  });
  clock.start();
  since.start();
  probe.start(1);
  start();
  while (!done() && clock.elapsed() < limit_s * 1000) QCoreApplication::processEvents(QEventLoop::WaitForMoreEvents, 5);
  probe.stop();
  f.seconds = static_cast<double>(clock.nsecsElapsed()) / 1e9;
  return f;
}

// Live mode's own figures: the viewport's frame rate and the search frames' latency.
struct LiveFigures {
  QSize window, viewport;
  double fps = 0;
  std::vector<double> latency;
  std::int64_t dropped = 0;
  int frames = 0;
};

std::filesystem::path demo_project() {
  const auto dir = std::filesystem::temp_directory_path() / ("mg_bench_gui_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  mg::demo::DemoOptions o;
  o.split_repetitions = true;
  o.repetitions = 3;
  mg::Project p = mg::project_from_manifest(mg::demo::write_demo(dir, o));
  mg::save_project(p, dir / "demo.mgproj");
  return dir / "demo.mgproj";
}

// A large project with its graph: opening it until the graph and the distances are ready, then
// 40 elements shown in turn in each of the views a supervisor goes through.
void measure_large_project(MainWindow& w, const std::filesystem::path& project, std::vector<Figures>& runs,
                           QString& failure) {
  mg::editor::Document* doc = w.document();
  bool ready = false;
  QObject::connect(doc, &mg::editor::Document::database_ready, [&]() { ready = true; });
  QObject::connect(doc, &mg::editor::Document::graph_error, [&](const QString& m) { failure = m; });
  runs.push_back(measure(
      "open the project and its graph", [&]() { w.open_file(QString::fromStdString(project.string())); },
      [&]() { return (ready && !w.loading()) || !failure.isEmpty(); }));
  if (!failure.isEmpty() || !doc->graph()) {
    if (failure.isEmpty()) failure = QStringLiteral("the project has no graph");
    return;
  }
  const mg::MotionGraph& g = *doc->graph();
  std::vector<int> nodes, edges;
  for (std::size_t v = 0; v < g.nodes.size(); ++v)
    if (g.nodes[v].alive() && g.nodes[v].ring < 0) nodes.push_back(static_cast<int>(v));
  for (std::size_t e = 0; e < g.edges.size(); ++e)
    if (g.edges[e].alive() && g.edges[e].kind == mg::EdgeKind::transition && !g.edges[e].ring)
      edges.push_back(static_cast<int>(e));
  if (nodes.empty() || edges.empty()) {
    failure = QStringLiteral("the graph has no nodes or transitions to show");
    return;
  }
  constexpr int kShown = 40;
  const auto spread = [](const std::vector<int>& v, int i) {
    return v[v.size() * static_cast<std::size_t>(i) / kShown];
  };
  int i = 0;
  runs.push_back(measure(
      "graph view: select 40 nodes in turn", [] {},
      [&]() {
        w.graph_view()->select_node(spread(nodes, i));
        return ++i >= kShown;
      }));
  i = 0;
  runs.push_back(measure(
      "distance view: show 40 transition pairs", [] {},
      [&]() {
        const auto& e = g.edge(spread(edges, i));
        w.show_pair(e.source, e.target);
        return ++i >= kShown;
      }));
  i = 0;
  runs.push_back(measure(
      "inspector: select 40 transitions in turn", [] {},
      [&]() {
        w.review_controller()->inspector()->select_edge(spread(edges, i));
        return ++i >= kShown;
      }));
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, json = false;
  std::string given;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[i], "--json") == 0)
      json = true;
    else if (std::strcmp(argv[i], "--project") == 0 && i + 1 < argc)
      given = argv[++i];
    else {
      std::fprintf(stderr, "usage: bench_gui_latency [--quick] [--json] [--project P.mgproj]\n");
      return 2;
    }
  }
  mg::editor::prepare_gl_environment();
  QApplication app(argc, argv);
  const auto project = given.empty() ? demo_project() : std::filesystem::path(given);
  MainWindow w;
  w.set_error_dialogs(false);
  w.resize(1500, 900);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) {
    std::fprintf(stderr, "bench_gui_latency: the window was never shown (no X server? run under xvfb-run)\n");
    return 1;
  }
  mg::editor::Document* doc = w.document();
  std::vector<Figures> runs;
  QString failure;
  std::vector<LiveFigures> lives;
  QObject::connect(&w, &MainWindow::load_failed, [&](const QString& m) { failure = m; });

  const int idle_ms = quick ? 300 : 2000, redraws = quick ? 20 : 120;
  runs.push_back(measure(
      "idle window (baseline)", [] {},
      [&, t = QElapsedTimer()]() mutable {
        if (!t.isValid()) t.start();
        return t.elapsed() >= idle_ms;
      }));
  if (!given.empty()) {
    measure_large_project(w, project, runs, failure);
  } else {
    int next = 0;
    runs.push_back(measure(
        "open the project, import every take", [&]() { w.open_file(QString::fromStdString(project.string())); },
        [&]() {
          if (w.loading()) return false;
          if (next >= static_cast<int>(doc->project().takes.size())) return true;
          w.select(next++, 0);
          return false;
        }));
    // What a redraw of the window costs by itself (software GL here): the frame shown moves on
    // by one at every turn of the event loop.
    int frame = 0;
    runs.push_back(measure(
        fmt::format("redraw: step the take shown {} frames", redraws), [] {},
        [&]() {
          w.set_frame(frame++);
          return frame > redraws;
        }));
    if (!quick) {
      mg::editor::BuildDialog* dialog = w.open_build_dialog();
      bool built = false;
      QObject::connect(dialog->job(), &mg::editor::BuildGraphJob::finished, [&]() { built = true; });
      runs.push_back(measure(
          "build the motion graph", [&]() { dialog->start(); }, [&]() { return built; }));
      bool played = false;
      auto* playback = w.findChild<mg::editor::PlaybackJob*>();
      QObject::connect(playback, &mg::editor::PlaybackJob::finished, [&]() { played = true; });
      runs.push_back(measure(
          "play a take through the graph", [&]() { w.start_playback(0); }, [&]() { return played; }));
      w.set_playing(false);
      bool evaluated = false;
      mg::editor::EvaluationView* view = w.evaluation_view();
      view->actions_edit()->setText(QStringLiteral("curl_right,curl_left,tennis_serve,basketball_shot"));
      view->unknown_edit()->setText(QStringLiteral("golf_swing"));
      view->train_edit()->setText(QStringLiteral("repetition=1,2"));
      view->test_edit()->setText(QStringLiteral("repetition=3"));
      QObject::connect(w.evaluation_job(), &mg::editor::EvaluationJob::finished, [&]() { evaluated = true; });
      QObject::connect(w.evaluation_job(), &mg::editor::EvaluationJob::failed, [&](const QString& m) { failure = m; });
      runs.push_back(measure(
          "evaluate (train repetitions 1-2, test 3)", [&]() { emit view->run_requested(); },
          [&]() { return evaluated || !failure.isEmpty(); }));

      // Live mode with four scripted controllers at their full rates through the real drivers and
      // device manager: two DualShock 4 (250 Hz) worn at the forearms, two Joy-Con (200 Hz) read
      // but worn nowhere; the avatar follows in the viewport at the display rate. Twice: the
      // window at 1280 x 800, then the viewport itself at 1280 x 800 (a larger window).
      auto backend = std::make_unique<mg::FakeBackend>();
      backend->plug(mg::ControllerKind::dualshock4, "ds4-left");
      backend->plug(mg::ControllerKind::dualshock4, "ds4-right");
      backend->plug(mg::ControllerKind::joycon_left, "joycon-l");
      backend->plug(mg::ControllerKind::joycon_right, "joycon-r");
      mg::editor::LiveController* live = w.live_controller();
      live->set_backend(std::move(backend));
      w.live_dock()->show();
      w.live_dock()->raise();
      QElapsedTimer up;
      up.start();
      const auto connected = [&]() {
        int n = 0;
        for (const auto& d : live->devices()) n += d.connected;
        return n;
      };
      while (connected() < 4 && up.elapsed() < 10000) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
      live->set_site(QStringLiteral("ds4-left"), QStringLiteral("left_forearm"));
      live->set_site(QStringLiteral("ds4-right"), QStringLiteral("right_forearm"));
      for (const bool big : {false, true}) {
        if (big) {
          w.resize(2000, 1250);
          w.viewport()->setFixedSize(1280, 800);
        } else {
          w.resize(1280, 800);
        }
        for (int i = 0; i < 20; ++i) QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
        LiveFigures lv;
        lv.window = w.size();
        lv.viewport = w.viewport()->size();
        QString why;
        const long paints_before = w.viewport()->paints();
        Figures lf = measure(
            fmt::format("live, window {}x{}: 4 fake controllers, 5 s", lv.window.width(), lv.window.height()),
            [&]() {
              if (!live->start_live(&why)) failure = why;
            },
            [&, t = QElapsedTimer()]() mutable {
              if (!t.isValid()) t.start();
              return !failure.isEmpty() || t.elapsed() >= 5000;
            });
        live->stop();
        lv.fps = static_cast<double>(w.viewport()->paints() - paints_before) / lf.seconds;
        lv.latency = live->latencies_ms();
        for (const auto& d : live->devices()) lv.dropped += d.dropped;
        lv.frames = live->frames();
        lives.push_back(lv);
        runs.push_back(std::move(lf));
      }
    }
    std::filesystem::remove_all(project.parent_path());
  }
  if (!failure.isEmpty()) {
    std::fprintf(stderr, "bench_gui_latency: %s\n", qPrintable(failure));
    return 1;
  }

  nlohmann::json out = {
      {"machine", mgtool::machine_json()}, {"probe_interval_ms", 1}, {"runs", nlohmann::json::array()}};
  if (!json) {
    fmt::print("machine: {}, {} hardware threads; display: {}\n", mgtool::cpu_model(),
               out["machine"]["hardware_threads"].get<unsigned>(), qPrintable(QGuiApplication::platformName()));
    fmt::print("gaps between the ticks of a 1 ms timer on the GUI thread, ms\n");
    fmt::print("{:<42} {:>7} {:>8} {:>7} {:>7} {:>7} {:>7}\n", "while", "s", "ticks", "p50", "p90", "p99", "max");
  }
  for (const auto& r : runs) {
    if (r.gaps_ms.empty()) {
      std::fprintf(stderr, "bench_gui_latency: no tick during '%s'\n", r.scenario.c_str());
      return 1;
    }
    const double p50 = mgtool::quantile(r.gaps_ms, 0.5), p90 = mgtool::quantile(r.gaps_ms, 0.9),
                 p99 = mgtool::quantile(r.gaps_ms, 0.99), max = mgtool::quantile(r.gaps_ms, 1.0);
    out["runs"].push_back({{"scenario", r.scenario},
                           {"seconds", r.seconds},
                           {"ticks", r.gaps_ms.size()},
                           {"p50_ms", p50},
                           {"p90_ms", p90},
                           {"p99_ms", p99},
                           {"max_ms", max}});
    if (!json)
      fmt::print("{:<42} {:>7.2f} {:>8} {:>7.2f} {:>7.2f} {:>7.2f} {:>7.1f}\n", r.scenario, r.seconds, r.gaps_ms.size(),
                 p50, p90, p99, max);
  }
  out["live"] = nlohmann::json::array();
  for (const auto& lv : lives) {
    out["live"].push_back({{"window", fmt::format("{}x{}", lv.window.width(), lv.window.height())},
                           {"viewport", fmt::format("{}x{}", lv.viewport.width(), lv.viewport.height())},
                           {"fps", lv.fps},
                           {"frames", lv.frames},
                           {"dropped", lv.dropped},
                           {"latency_ms",
                            {{"median", mgtool::quantile(lv.latency, 0.5)},
                             {"p99", mgtool::quantile(lv.latency, 0.99)},
                             {"max", mgtool::quantile(lv.latency, 1.0)}}}});
    if (!json)
      fmt::print(
          "live, window {}x{}: viewport {}x{} at {:.1f} frames/s; {} search frames, {} reports dropped; a frame's last "
          "sample to its pose: median {:.2f} ms, p99 {:.2f} ms, max {:.2f} ms\n",
          lv.window.width(), lv.window.height(), lv.viewport.width(), lv.viewport.height(), lv.fps, lv.frames,
          lv.dropped, mgtool::quantile(lv.latency, 0.5), mgtool::quantile(lv.latency, 0.99),
          mgtool::quantile(lv.latency, 1.0));
  }
  if (json) fmt::print("{}\n", out.dump(2));
  return 0;
}
