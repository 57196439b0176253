// The editor under hostile projects (issue 16): a graph file that does not load is reported in
// the window, and a project that reads files outside its folder opens only once the user agreed.
#include <gtest/gtest.h>

#include <QDir>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTest>
#include <filesystem>
#include <fstream>

#include "core/database/project.h"
#include "core/demo/demo.h"
#include "editor/document/document.h"
#include "editor/main_window.h"
#include "editor/views/graph_view.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/support.h"

namespace mg::editor {
namespace {

// The demo with one repetition as a project in a folder of its own.
std::filesystem::path small_demo_project(const std::string& name) {
  const auto dir = test::scratch_dir(name);
  demo::DemoOptions o;
  o.repetitions = 1;
  Project p = project_from_manifest(demo::write_demo(dir / "takes", o));
  save_project(p, dir / "demo.mgproj");
  return dir / "demo.mgproj";
}

// Issue 16, class 6: the graph the project names is not a graph. The project opens, the graph
// view says why it shows no graph (in the window, not only on stderr), and load_failed names it.
TEST(EditorHostile, AGraphThatFailsToLoadIsReportedInTheWindow) {
  const auto path = small_demo_project("editor_bad_graph");
  const auto notes = path.parent_path() / "notes.mggraph";
  std::ofstream(notes) << "these are notes, not a graph\n";
  Project p = load_project(path);
  p.graph = notes;
  save_project(p, path);

  MainWindow w;
  w.set_error_dialogs(false);
  w.resize(1100, 700);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QSignalSpy failed(&w, &MainWindow::load_failed);
  w.open_file(QString::fromStdString(path.string()));
  ASSERT_TRUE(w.document()->is_open());
  ASSERT_TRUE(test::settled(w));
  ASSERT_GE(failed.count(), 1);
  EXPECT_TRUE(failed.front().front().toString().contains(QStringLiteral("notes.mggraph")));
  auto* view = w.findChild<GraphView*>();
  ASSERT_NE(view, nullptr);
  EXPECT_TRUE(view->problem().contains(QStringLiteral("notes.mggraph"))) << view->problem().toStdString();
  EXPECT_TRUE(view->problem().contains(QStringLiteral("not valid JSON"))) << view->problem().toStdString();
  // Drawn: the message's warm colour is on screen where the graph would be.
  view->resize(700, 300);
  const QImage shot = view->grab().toImage();
  int warm = 0;
  for (int y = 0; y < shot.height(); ++y)
    for (int x = 0; x < shot.width(); ++x) {
      const QColor c = shot.pixelColor(x, y);
      warm += c.red() > 200 && c.green() > 130 && c.green() < 200 && c.blue() < 120;
    }
  EXPECT_GT(warm, 200) << "the reason is not drawn in the graph view";
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  shot.save(QStringLiteral(MG_ACTUAL_DIR "/graph_view_unreadable_graph.png"));
  // Opening a project whose graph is fine clears the message.
  w.open_file(QString::fromStdString(small_demo_project("editor_good_graph").string()));
  EXPECT_TRUE(view->problem().isEmpty());
}

// Issue 16, class 7: a project whose take lies outside its folder is opened only when the user
// says so, seeing each such file; once allowed it opens without asking, until its list changes.
TEST(EditorHostile, AProjectReadingFilesOutsideItsFolderAsksFirst) {
  QStandardPaths::setTestModeEnabled(true);  // remembered answers go to a test settings file
  const auto path = small_demo_project("editor_outside_files");
  const auto elsewhere = test::scratch_dir("editor_outside_files_elsewhere");
  Project p = load_project(path);
  std::filesystem::copy_file(p.takes[0].motion, elsewhere / "moved.bvh");
  p.takes[0].motion = elsewhere / "moved.bvh";
  save_project(p, path);
  // A second project at the same place (its answer remembered from a previous run is cleared).
  QSettings().remove(QStringLiteral("trusted_projects"));

  MainWindow w;
  w.set_error_dialogs(false);
  w.resize(1100, 700);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QStringList asked;
  bool answer = false;
  w.set_outside_prompt([&](const QString&, const QStringList& files) {
    asked = files;
    return answer;
  });
  const QString project = QString::fromStdString(path.string());
  w.open_file(project);
  ASSERT_EQ(asked.size(), 1);
  EXPECT_TRUE(asked.front().contains(QStringLiteral("moved.bvh"))) << asked.front().toStdString();
  EXPECT_TRUE(asked.front().contains(QStringLiteral("motion"))) << asked.front().toStdString();
  EXPECT_FALSE(w.document()->is_open()) << "declined, yet opened";

  answer = true;
  asked.clear();
  w.open_file(project);
  EXPECT_EQ(asked.size(), 1);
  EXPECT_TRUE(w.document()->is_open());
  ASSERT_TRUE(test::settled(w));

  asked.clear();
  w.open_file(project);
  EXPECT_TRUE(asked.isEmpty()) << "asked again for the same files";
  EXPECT_TRUE(w.document()->is_open());

  // Another file outside: asked again, with both.
  std::filesystem::copy_file(p.takes[1].motion, elsewhere / "moved2.bvh");
  p.takes[1].motion = elsewhere / "moved2.bvh";
  save_project(p, path);
  answer = false;
  w.open_file(project);
  EXPECT_EQ(asked.size(), 2);
}

}  // namespace
}  // namespace mg::editor
