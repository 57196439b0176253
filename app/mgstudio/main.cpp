// mgstudio: the Motion Graph Studio editor.
//   mgstudio [FILE] [--screenshot OUT.png] [--frame N] [--size WxH]
#include <QApplication>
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

#include "editor/document/document.h"
#include "editor/main_window.h"
#include "editor/viewport/gl_setup.h"
#include "editor/viewport/vtk_viewport.h"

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
  const QCommandLineOption dock(
      QStringLiteral("dock"),
      QStringLiteral("Dock to bring to the front, by name (takes, signal, graph, distance, playback, evaluation)."),
      QStringLiteral("name"));
  cli.addOptions({shot, frame, size, dock});
  cli.process(app);

  mg::editor::MainWindow window;
  const QStringList wh = cli.value(size).split(QLatin1Char('x'));
  window.resize(wh.size() == 2 ? wh[0].toInt() : 1280, wh.size() == 2 ? wh[1].toInt() : 800);
  window.show();

  const QString out = cli.value(shot);
  window.set_error_dialogs(out.isEmpty());
  const int first_frame = cli.value(frame).toInt();
  auto save_and_quit = [&]() {
    window.set_frame(first_frame);
    QTimer::singleShot(50, &window, [&]() {
      const QImage image = window.grab().toImage();
      if (!window.viewport()->gl_ok()) {
        std::fprintf(stderr, "mgstudio: OpenGL unavailable: %s\n", qPrintable(window.viewport()->gl_info()));
        QApplication::exit(2);
      } else if (const QFileInfo target(out); !target.absoluteDir().exists()) {
        std::fprintf(stderr, "mgstudio: cannot write %s: the folder %s does not exist\n", qPrintable(out),
                     qPrintable(target.absolutePath()));
        QApplication::exit(1);
      } else if (!image.save(out)) {
        std::fprintf(stderr, "mgstudio: cannot write %s\n", qPrintable(out));
        QApplication::exit(1);
      } else {
        QApplication::exit(0);
      }
    });
  };
  QObject::connect(&window, &mg::editor::MainWindow::load_failed, &app, [&](const QString& message) {
    std::fprintf(stderr, "%s\n", qPrintable(message));
    if (!out.isEmpty()) QApplication::exit(1);
  });
  // A project's graph is shown once its database is ready (the graph and distance views fill
  // then), so a screenshot waits for that too.
  auto when_ready = [&]() {
    for (const QString& name : cli.values(dock))
      if (auto* d = window.findChild<QDockWidget*>(name)) d->raise();
    mg::editor::Document* doc = window.document();
    if (doc->graph() && !doc->built().database)
      QObject::connect(doc, &mg::editor::Document::database_ready, &app, save_and_quit, Qt::SingleShotConnection);
    else
      save_and_quit();
  };
  if (!out.isEmpty())
    QObject::connect(&window, &mg::editor::MainWindow::take_loaded, &app, when_ready, Qt::SingleShotConnection);

  const QStringList files = cli.positionalArguments();
  if (!files.isEmpty())
    window.open_file(files.front());
  else if (!out.isEmpty())
    QTimer::singleShot(0, &app, save_and_quit);
  return QApplication::exec();
}
