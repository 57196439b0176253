// Making a project in the editor under Xvfb, through the window's own actions: File > New
// project, then an import of a session folder of real recordings on a worker (sensors paired
// by name, a truncated C3D among good files, what did not come in listed), undone and redone
// with the saved project compared byte for byte; a cancelled import adds nothing; files dropped
// on the window are imported.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QDropEvent>
#include <QElapsedTimer>
#include <QMenu>
#include <QMimeData>
#include <QSettings>
#include <QSignalSpy>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>
#include <QUrl>
#include <fstream>

#include "core/database/project.h"
#include "editor/controllers/project_controller.h"
#include "editor/controllers/takes_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/import_job.h"
#include "editor/main_window.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/session_support.h"
#include "tests/unit/support.h"

namespace mg::editor {
namespace {

struct Window {
  MainWindow w;
  Window() {
    w.set_error_dialogs(false);
    w.set_unsaved_prompt([](const QString&) { return QMessageBox::Discard; });
    w.resize(1300, 860);
    w.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&w));
  }
  ProjectController* pc() { return w.project_controller(); }
  // Imports through the controller and waits; checks the call returned before the takes were in.
  int import(const QStringList& paths) {
    QSignalSpy imported(pc(), &ProjectController::imported);
    const auto before = w.document()->project().takes.size();
    EXPECT_TRUE(pc()->import_paths(paths));
    EXPECT_TRUE(pc()->job()->running()) << "the import runs on a worker";
    EXPECT_EQ(w.document()->project().takes.size(), before);
    EXPECT_TRUE(imported.wait(60000));
    return imported.isEmpty() ? -1 : imported.front().front().toInt();
  }
};

TEST(Authoring, NewProjectAndAnImportOfASessionFolderUndoneAndRedone) {
  MG_REQUIRE_SHARED_DATA();
  const test::Session s = test::make_session("gui_import");
  const auto project_file = s.dir.parent_path() / "new.mgproj";
  Window win;
  EXPECT_FALSE(win.pc()->import_files_action()->isEnabled()) << "no project yet";
  EXPECT_FALSE(win.pc()->import_paths({QString::fromStdString(s.dir.string())}));
  EXPECT_TRUE(win.pc()->new_project_action()->isEnabled());
  ASSERT_TRUE(win.pc()->new_project(QString::fromStdString(project_file.string())));
  ASSERT_TRUE(std::filesystem::exists(project_file)) << "a new project is written at once";
  EXPECT_TRUE(win.w.document()->is_open());
  EXPECT_TRUE(win.pc()->import_files_action()->isEnabled());
  const std::string empty = test::file_text(project_file);

  EXPECT_EQ(win.import({QString::fromStdString(s.dir.string())}), 5);
  Document* doc = win.w.document();
  ASSERT_EQ(doc->project().takes.size(), 5u);
  EXPECT_EQ(win.w.take_browser()->topLevelItemCount(), 5);
  EXPECT_EQ(doc->project().takes[0].name, "a01_s1_t1");
  EXPECT_EQ(doc->project().takes[0].sensor.filename(), "a01_s1_t1.accel.csv");
  ASSERT_EQ(doc->project().takes[0].sensors.size(), 1u);
  EXPECT_EQ(win.w.take_browser()->topLevelItem(0)->childCount(), 1) << "its sensor under it";
  EXPECT_EQ(doc->undo_stack()->undoText(), QStringLiteral("Import 5 takes"));
  // The truncated C3D named, the sensor without a motion listed, the note and the link skipped.
  const QStringList report = win.pc()->last_report();
  ASSERT_EQ(report.size(), 4) << report.join(QLatin1Char('\n')).toStdString();
  EXPECT_TRUE(report[0].contains(QStringLiteral("iron_cut.c3d: did not import"))) << report[0].toStdString();
  EXPECT_TRUE(report[1].contains(QStringLiteral("a99_s9_t9.accel.csv: no motion file"))) << report[1].toStdString();
  EXPECT_TRUE(report.join(QLatin1Char('\n')).contains(QStringLiteral("planted.bvh: skipped: a link")));
  // The first take imported is shown, from the data the import read.
  EXPECT_TRUE(test::settled(win.w));
  ASSERT_NE(win.w.take(), nullptr);
  EXPECT_EQ(win.w.take()->frames(), 48);

  // The sensor is placed through its right-click menu: the take's joints, none chosen yet.
  QMenu* menu = win.w.takes_controller()->site_menu(0, 0);
  ASSERT_NE(menu, nullptr);
  QAction* wrist = nullptr;
  for (QAction* a : menu->actions())
    if (a->text() == QStringLiteral("right_wrist")) wrist = a;
  ASSERT_NE(wrist, nullptr) << "the take's joints are offered";
  EXPECT_FALSE(wrist->isChecked());
  wrist->trigger();
  delete menu;
  EXPECT_EQ(doc->project().takes[0].sensors[0].site, "right_wrist");
  EXPECT_EQ(win.w.take_browser()->topLevelItem(0)->child(0)->text(0), QStringLiteral("a01_s1_t1 @ right_wrist"));
  EXPECT_NE(doc->virtual_sensor(0, 0), nullptr) << "a virtual signal at the site now";
  doc->undo_stack()->undo();
  EXPECT_EQ(doc->project().takes[0].sensors[0].site, "");
  EXPECT_EQ(win.w.take_browser()->topLevelItem(0)->child(0)->text(0),
            QStringLiteral("a01_s1_t1 (no site: right-click to set)"));

  QString error;
  ASSERT_TRUE(doc->save(&error)) << error.toStdString();
  const std::string with_takes = test::file_text(project_file);
  EXPECT_EQ(with_takes, doc->serialised());
  doc->undo_stack()->undo();
  EXPECT_TRUE(doc->project().takes.empty());
  EXPECT_EQ(win.w.take_browser()->topLevelItemCount(), 0);
  EXPECT_EQ(win.w.take(), nullptr) << "the take shown went with its import";
  ASSERT_TRUE(doc->save(&error));
  EXPECT_EQ(test::file_text(project_file), empty) << "undone: the project as it was, byte for byte";
  doc->undo_stack()->redo();
  ASSERT_TRUE(doc->save(&error));
  EXPECT_EQ(test::file_text(project_file), with_takes) << "redone: byte for byte";
  EXPECT_EQ(win.w.take_browser()->topLevelItemCount(), 5);

  // Reopened, the project is the same.
  Document reopened;
  ASSERT_TRUE(reopened.open(QString::fromStdString(project_file.string()), &error)) << error.toStdString();
  EXPECT_EQ(reopened.serialised(), doc->serialised());

  // Imported again, nothing is new: every take is in the project already.
  EXPECT_EQ(win.import({QString::fromStdString(s.dir.string())}), 0);
  EXPECT_EQ(doc->project().takes.size(), 5u);
  EXPECT_EQ(doc->undo_stack()->undoText(), QStringLiteral("Import 5 takes")) << "an empty import pushes no step";
}

TEST(Authoring, ACancelledImportAddsNothingAndDroppedFilesAreImported) {
  MG_REQUIRE_SHARED_DATA();
  const test::Session s = test::make_session("gui_import_cancel");
  Window win;
  ASSERT_TRUE(win.pc()->new_project(QString::fromStdString((s.dir.parent_path() / "p.mgproj").string())));
  QSignalSpy ended(win.pc(), &ProjectController::import_ended);
  ASSERT_TRUE(win.pc()->import_paths({QString::fromStdString(s.dir.string())}));
  EXPECT_FALSE(win.pc()->import_paths({QString::fromStdString(s.dir.string())})) << "one import at a time";
  win.pc()->job()->cancel();
  ASSERT_TRUE(ended.wait(60000));
  EXPECT_EQ(ended.front().front().toString(), QStringLiteral("cancelled"));
  EXPECT_TRUE(win.w.document()->project().takes.empty());
  EXPECT_EQ(win.w.document()->undo_stack()->count(), 0);

  // Two files dropped on the window: a motion file and its sensor, paired.
  QMimeData mime;
  mime.setUrls({QUrl::fromLocalFile(QString::fromStdString((s.dir / "a01_s1_t2.trajectories.csv").string())),
                QUrl::fromLocalFile(QString::fromStdString((s.dir / "a01_s1_t2.accel.csv").string()))});
  QSignalSpy imported(win.pc(), &ProjectController::imported);
  const QPoint at = win.w.rect().center();
  QDragEnterEvent enter(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&win.w, &enter);
  EXPECT_TRUE(enter.isAccepted());
  QDropEvent drop(at, Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
  QApplication::sendEvent(&win.w, &drop);
  ASSERT_TRUE(imported.wait(60000));
  ASSERT_EQ(win.w.document()->project().takes.size(), 1u);
  EXPECT_EQ(win.w.document()->project().takes[0].name, "a01_s1_t2");
  EXPECT_EQ(win.w.document()->project().takes[0].sensor.filename(), "a01_s1_t2.accel.csv");
  EXPECT_EQ(win.w.document()->undo_stack()->undoText(), QStringLiteral("Import take a01_s1_t2"));
}

// File > Open recent lists the projects made or opened, the latest first, and opens them; the
// window's layout as it was closed comes back with restore_layout.
TEST(Authoring, RecentProjectsAndTheLayoutAreKeptBetweenRuns) {
  const auto dir = test::scratch_dir("authoring_recent");
  const QString first = QString::fromStdString((dir / "first.mgproj").string());
  const QString second = QString::fromStdString((dir / "second.mgproj").string());
  {
    Window win;
    ASSERT_TRUE(win.pc()->new_project(first));
    ASSERT_TRUE(win.pc()->new_project(second));
    ASSERT_GE(MainWindow::recent_projects().size(), 2);
    EXPECT_EQ(MainWindow::recent_projects()[0], second);
    EXPECT_EQ(MainWindow::recent_projects()[1], first);
    emit win.w.recent_menu()->aboutToShow();
    QAction* open_first = nullptr;
    for (QAction* a : win.w.recent_menu()->actions())
      if (a->text() == QStringLiteral("first.mgproj")) open_first = a;
    ASSERT_NE(open_first, nullptr);
    open_first->trigger();
    EXPECT_EQ(QString::fromStdString(win.w.document()->project().path.string()), first);
    EXPECT_EQ(MainWindow::recent_projects()[0], first) << "opened again: first in the list";
    // A layout changed and the window closed: the next window has it back.
    win.w.resize(1111, 777);
    auto* live = win.w.live_dock();
    live->setFloating(true);
    ASSERT_TRUE(win.w.close());
  }
  Window again;
  again.w.restore_layout();
  EXPECT_EQ(again.w.size(), QSize(1111, 777));
  EXPECT_TRUE(again.w.live_dock()->isFloating());
  EXPECT_FALSE(again.w.live_dock()->isVisible()) << "project docks wait for a project";
  // A project that has gone is shown as such, not opened.
  std::filesystem::remove(dir / "second.mgproj");
  emit again.w.recent_menu()->aboutToShow();
  bool gone_disabled = false;
  for (QAction* a : again.w.recent_menu()->actions())
    if (a->text().startsWith(QStringLiteral("second.mgproj"))) gone_disabled = !a->isEnabled();
  EXPECT_TRUE(gone_disabled);
  QSettings().remove(QStringLiteral("window"));
}

}  // namespace
}  // namespace mg::editor
