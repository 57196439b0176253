// mgstudio: the Motion Graph Studio editor.
//   mgstudio [FILE] [--screenshot OUT.png] [--frame N] [--size WxH] [--sensor S] [--dock NAME]
//            [--transition EDGE] [--replay CAPTURE=SITE] [--play TAKE] [--export-review OUT.html]
#include <QApplication>
#include <QBuffer>
#include <QCommandLineParser>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QIcon>
#include <QImage>
#include <QLocale>
#include <QTimer>
#include <QTranslator>
#include <clocale>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/base/file.h"
#include "core/base/output_guard.h"
#include "core/base/text.h"
#include "core/database/project.h"

#include "editor/controllers/live_controller.h"
#include "editor/controllers/review_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/measure_job.h"
#include "editor/jobs/playback_job.h"
#include "editor/main_window.h"
#include "editor/viewport/gl_setup.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/transition_inspector.h"

namespace {

// Encoded in memory, then saved like every other file (atomically, never through a link).
QString save_png(const QImage& image, const QString& path) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  if (!image.save(&buffer, "PNG")) return QStringLiteral("cannot encode the PNG for %1").arg(path);
  try {
    mg::write_file_atomic(path.toStdString(),
                          std::string_view(bytes.constData(), static_cast<std::size_t>(bytes.size())));
  } catch (const std::exception& e) {
    return QString::fromStdString(mg::text::sanitize_utf8(e.what()));
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  mg::editor::prepare_gl_environment();
  QApplication app(argc, argv);
  // QApplication takes the user's locale for the C library too; numbers in files and settings
  // are read with '.' whatever the desktop's language (our readers are locale-free; this keeps
  // VTK's and any other library's number formatting the same).
  std::setlocale(LC_NUMERIC, "C");
  QApplication::setApplicationName(QStringLiteral("Motion Graph Studio"));
  QApplication::setOrganizationName(QStringLiteral("Motion Graph Studio"));
  QApplication::setApplicationVersion(QStringLiteral(MG_VERSION));
  QApplication::setWindowIcon(QIcon(QStringLiteral(":/mgstudio/icon.svg")));
  QTranslator translator;  // compiled from translations/mgstudio_<lang>.ts into :/i18n
  if (translator.load(QLocale(), QStringLiteral("mgstudio"), QStringLiteral("_"), QStringLiteral(":/i18n")))
    QApplication::installTranslator(&translator);

  QCommandLineParser cli;
  cli.setApplicationDescription(QStringLiteral("Build, inspect and test motion graphs from studio recordings."));
  cli.addHelpOption();
  cli.addVersionOption();
  cli.addPositionalArgument(QStringLiteral("file"),
                            QStringLiteral("A take: BVH, AMC (ASF beside it), ASF, C3D, Nexus CSV"));
  const QCommandLineOption shot(QStringLiteral("screenshot"),
                                QStringLiteral("Render one frame, save the window to PNG, exit."),
                                QStringLiteral("out.png"));
  const QCommandLineOption frame(QStringLiteral("frame"), QStringLiteral("Frame to show first (default 0)."),
                                 QStringLiteral("n"), QStringLiteral("0"));
  const QCommandLineOption size(QStringLiteral("size"), QStringLiteral("Window size (default 1280x800)."),
                                QStringLiteral("WxH"), QStringLiteral("1280x800"));
  const QCommandLineOption sensor(
      QStringLiteral("sensor"),
      QStringLiteral("Sensor of the project's first take to plot in the Sensor signal dock (default 0)."),
      QStringLiteral("s"), QStringLiteral("0"));
  const QCommandLineOption transition(
      QStringLiteral("transition"),
      QStringLiteral("Select transition EDGE of the project's graph in the Transitions dock once every transition is "
                     "measured (with --screenshot: shown paused in the middle of its blend, unless --frame)."),
      QStringLiteral("edge"));
  const QCommandLineOption dock(
      QStringLiteral("dock"),
      QStringLiteral(
          "Dock to bring to the front, by name (takes, signal, graph, transitions, trace, distance, playback, "
          "evaluation, live)."),
      QStringLiteral("name"));
  const QCommandLineOption replay(
      QStringLiteral("replay"),
      QStringLiteral("Replay a controller capture worn at SITE through the Live dock once the project's graph is "
                     "ready, as if live (once per sensor site)."),
      QStringLiteral("CAPTURE=SITE"));
  const QCommandLineOption live_seconds(
      QStringLiteral("live-seconds"),
      QStringLiteral("With --screenshot and --replay: seconds of the replay before the picture (default 3)."),
      QStringLiteral("s"), QStringLiteral("3"));
  const QCommandLineOption play(
      QStringLiteral("play"),
      QStringLiteral("Play the project take TAKE's sensors through its graph once ready, with the project's search "
                     "settings, the Search trace dock in front (with --screenshot: paused at --frame, else at the "
                     "first frame where the search started a motion)."),
      QStringLiteral("take"));
  const QCommandLineOption export_review(
      QStringLiteral("export-review"),
      QStringLiteral("Once every transition of the project's graph is measured, write the review report (HTML, "
                     "and the table as CSV beside it) and exit (with --screenshot, take it then)."),
      QStringLiteral("out.html"));
  cli.addOptions({shot, frame, size, sensor, transition, dock, replay, live_seconds, play, export_review});
  cli.process(app);

  // --replay CAPTURE=SITE: the captures and their sites, checked before anything opens.
  std::vector<std::pair<QString, QString>> replays;
  for (const QString& r : cli.values(replay)) {
    const auto eq = r.lastIndexOf(QLatin1Char('='));
    if (eq <= 0 || eq + 1 == r.size()) {
      std::fprintf(stderr, "mgstudio: --replay %s: expected CAPTURE=SITE\n", qPrintable(r));
      return 1;
    }
    if (!QFileInfo(r.left(eq)).isFile()) {
      std::fprintf(stderr, "mgstudio: --replay %s: no such file\n", qPrintable(r.left(eq)));
      return 1;
    }
    replays.emplace_back(r.left(eq), r.mid(eq + 1));
  }
  bool seconds_ok = false;
  const double replay_s = cli.value(live_seconds).toDouble(&seconds_ok);
  if (!seconds_ok || !(replay_s >= 0.1 && replay_s <= 600)) {
    std::fprintf(stderr, "mgstudio: --live-seconds %s: expected 0.1 to 600\n", qPrintable(cli.value(live_seconds)));
    return 1;
  }
  if (!replays.empty() &&
      (cli.positionalArguments().isEmpty() ||
       !cli.positionalArguments().front().endsWith(QStringLiteral(".mgproj"), Qt::CaseInsensitive))) {
    std::fprintf(stderr, "mgstudio: --replay needs a project (.mgproj) with its motion graph\n");
    return 1;
  }

  const QString report = cli.value(export_review);
  if ((!report.isEmpty() || cli.isSet(play)) &&
      (cli.positionalArguments().isEmpty() ||
       !cli.positionalArguments().front().endsWith(QStringLiteral(".mgproj"), Qt::CaseInsensitive))) {
    std::fprintf(stderr, "mgstudio: --%s needs a project (.mgproj) with its motion graph\n",
                 report.isEmpty() ? "play" : "export-review");
    return 1;
  }
  // A screenshot or report never replaces one of the files it shows, nor a file of another kind.
  const QString out = cli.value(shot);
  if (!out.isEmpty() || !report.isEmpty()) {
    std::vector<std::filesystem::path> inputs;
    inputs.reserve(replays.size() + static_cast<std::size_t>(cli.positionalArguments().size()));
    for (const auto& r : replays) inputs.emplace_back(r.first.toStdString());
    for (const QString& f : cli.positionalArguments()) {
      inputs.emplace_back(f.toStdString());
      if (f.endsWith(QStringLiteral(".mgproj"), Qt::CaseInsensitive)) try {
          const auto more = mg::input_files(mg::load_project(f.toStdString()));
          inputs.insert(inputs.end(), more.begin(), more.end());
        } catch (const std::exception&) {
          // the window reports it when it opens the project
        }
    }
    std::vector<mg::PlannedOutput> outputs;
    if (!out.isEmpty()) outputs.push_back({out.toStdString(), "--screenshot", mg::FileKind::png});
    if (!report.isEmpty()) {
      std::filesystem::path table = report.toStdString();
      table.replace_extension(".csv");
      outputs.push_back({report.toStdString(), "--export-review", mg::FileKind::text});
      outputs.push_back({table, "--export-review (its table)", mg::FileKind::csv});
    }
    try {
      mg::check_outputs(outputs, inputs);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mgstudio: %s\n", mg::text::sanitize_utf8(e.what()).c_str());
      return 1;
    }
  }

  mg::editor::MainWindow window;
  const QStringList wh = cli.value(size).split(QLatin1Char('x'));
  window.resize(wh.size() == 2 ? wh[0].toInt() : 1280, wh.size() == 2 ? wh[1].toInt() : 800);
  if (out.isEmpty() && !cli.isSet(size)) window.restore_layout();
  window.show();

  window.set_error_dialogs(out.isEmpty());
  int first_frame = cli.value(frame).toInt();
  bool failed = false;  // screenshot mode: something did not load, so no image is saved
  auto save_and_quit = [&]() {
    if (failed) return;
    window.set_frame(first_frame);
    QTimer::singleShot(50, &window, [&]() {
      if (failed) return;
      const QImage image = mg::editor::VtkViewport::grab_with_viewport(&window, window.viewport());
      if (!window.viewport()->gl_ok()) {
        std::fprintf(stderr, "mgstudio: OpenGL unavailable: %s\n", qPrintable(window.viewport()->gl_info()));
        QApplication::exit(2);
      } else if (const QFileInfo target(out); !target.absoluteDir().exists()) {
        std::fprintf(stderr, "mgstudio: cannot write %s: the folder %s does not exist\n", qPrintable(out),
                     qPrintable(target.absolutePath()));
        QApplication::exit(1);
      } else if (const QString error = save_png(image, out); !error.isEmpty()) {
        std::fprintf(stderr, "mgstudio: %s\n", qPrintable(error));
        QApplication::exit(1);
      } else {
        QApplication::exit(0);
      }
    });
  };
  // In screenshot mode any failure (a project, take or graph that does not load) ends the run
  // with status 1 and no image. The exit is queued: a project that fails as it is opened does so
  // before the event loop runs, and an exit asked for then would be forgotten.
  QObject::connect(&window, &mg::editor::MainWindow::load_failed, &app, [&](const QString& message) {
    std::fprintf(stderr, "%s\n", mg::text::sanitize_utf8(message.toStdString()).c_str());
    if (out.isEmpty() || failed) return;
    failed = true;
    QMetaObject::invokeMethod(
        &app, []() { QApplication::exit(1); }, Qt::QueuedConnection);
  });
  // The replays start once the graph's database is ready; a screenshot is then taken after
  // --live-seconds of it.
  auto start_replay = [&]() {
    QString why;
    window.live_dock()->show();
    window.live_dock()->raise();
    if (!window.live_controller()->start_replay(replays, &why)) {
      std::fprintf(stderr, "mgstudio: --replay: %s\n", mg::text::sanitize_utf8(why.toStdString()).c_str());
      if (!out.isEmpty()) failed = true;
      QMetaObject::invokeMethod(
          &app, []() { QApplication::exit(1); }, Qt::QueuedConnection);
      return;
    }
    if (!out.isEmpty()) QTimer::singleShot(static_cast<int>(replay_s * 1000), &app, save_and_quit);
  };
  // A project's graph is shown once its database is ready (the graph and distance views fill
  // then), so a screenshot waits for that too.
  auto when_ready = [&]() {
    if (cli.isSet(sensor) && window.document()->is_open() && window.take())
      window.select(0, cli.value(sensor).toInt());  // the first take is loaded: shown at once
    for (const QString& name : cli.values(dock))
      if (auto* d = window.findChild<QDockWidget*>(name)) d->raise();
    mg::editor::Document* doc = window.document();
    const auto show_transition = [&]() {
      mg::editor::ReviewController* rc = window.review_controller();
      const int edge = cli.value(transition).toInt();
      window.transitions_dock()->raise();
      if (!rc->inspector()->select_edge(edge) || !rc->played()) {
        std::fprintf(stderr, "mgstudio: the graph has no transition %d\n", edge);
        failed = true;
        QApplication::exit(1);
        return;
      }
      if (out.isEmpty()) return;
      window.set_playing(false);
      if (!cli.isSet(frame)) first_frame = rc->played()->jump + rc->played()->blend / 2;
      save_and_quit();
    };
    // --export-review: once measured, the report; then the screenshot, or the end.
    const auto write_report = [&]() {
      QString error;
      if (!window.export_review(report, &error)) {
        std::fprintf(stderr, "mgstudio: --export-review: %s\n", mg::text::sanitize_utf8(error.toStdString()).c_str());
        failed = true;
        QApplication::exit(1);
        return;
      }
      if (out.isEmpty())
        QApplication::exit(0);
      else
        save_and_quit();
    };
    // --play: a playback of the take named, the trace in front.
    const auto start_play = [&]() {
      mg::editor::Document* document = window.document();  // (`doc` is gone when this runs later)
      const auto& takes = document->project().takes;
      int take = -1;
      for (std::size_t t = 0; t < takes.size(); ++t)
        if (QString::fromStdString(takes[t].name) == cli.value(play)) take = static_cast<int>(t);
      auto* job = window.findChild<mg::editor::PlaybackJob*>();
      if (take < 0 || !job || !window.start_playback(take, document->project().search)) {
        std::fprintf(stderr, "mgstudio: --play %s: %s\n", qPrintable(cli.value(play)),
                     take < 0 ? "the project has no take of that name" : "the playback could not start");
        failed = true;
        QApplication::exit(1);
        return;
      }
      QObject::connect(job, &mg::editor::PlaybackJob::failed, &app, [&](const QString& why) {
        std::fprintf(stderr, "mgstudio: --play: %s\n", mg::text::sanitize_utf8(why.toStdString()).c_str());
        failed = true;
        QApplication::exit(1);
      });
      QObject::connect(
          job, &mg::editor::PlaybackJob::finished, &app,
          [&]() {
            if (auto* d = window.findChild<QDockWidget*>(QStringLiteral("trace"))) d->raise();
            if (out.isEmpty()) return;
            window.set_playing(false);
            if (!cli.isSet(frame) && window.playback()) {
              const auto& walk = window.playback()->walk;
              for (std::size_t t = 0; t < walk.size(); ++t)
                if (walk[t].why.rule == mg::SearchRule::started) {
                  first_frame = static_cast<int>(t);
                  break;
                }
            }
            save_and_quit();
          },
          Qt::SingleShotConnection);
    };
    // `run` once every transition is measured: now, or when the measuring ends.
    const auto when_measured = [&](const std::function<void()>& run) {
      const auto* model = window.review_controller()->inspector()->model();
      if (window.review_controller()->job()->running() || model->rowCount() == 0 || !model->measured(0))
        QObject::connect(window.review_controller(), &mg::editor::ReviewController::measured, &app, run,
                         Qt::SingleShotConnection);
      else
        run();
    };
    const auto then = [&, show_transition, write_report, start_play, when_measured]() {
      if (!report.isEmpty())
        when_measured(write_report);
      else if (cli.isSet(play))
        start_play();
      else if (cli.isSet(transition))
        when_measured(show_transition);
      else if (!replays.empty())
        start_replay();
      else if (!out.isEmpty())
        save_and_quit();
    };
    if (doc->graph() && !doc->built().database)
      QObject::connect(doc, &mg::editor::Document::database_ready, &app, then, Qt::SingleShotConnection);
    else
      then();
  };
  if (!out.isEmpty() || !replays.empty() || cli.isSet(sensor) || cli.isSet(transition) || !report.isEmpty() ||
      cli.isSet(play))
    QObject::connect(&window, &mg::editor::MainWindow::take_loaded, &app, when_ready, Qt::SingleShotConnection);

  const QStringList files = cli.positionalArguments();
  if (!files.isEmpty())
    window.open_file(files.front());
  else if (!out.isEmpty())
    QTimer::singleShot(0, &app, save_and_quit);
  return QApplication::exec();
}
