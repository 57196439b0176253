// Annotating a project in the editor under Xvfb, through the window's own widgets and actions:
// action labels dragged on the label track (created, moved, resized, renamed, deleted), each
// undone and redone with the saved project compared byte for byte; the sensors of selected
// takes synchronised on a worker (the offsets those of core synchronise_project on the same
// takes, one undo step); a sensor file attached to a take by hand (a bad one refused and named);
// a sensor's site picked by clicking its joint in the viewport.
#include <gtest/gtest.h>

#include <QAction>
#include <QSignalSpy>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>
#include <fstream>

#include "core/database/project.h"
#include "core/database/take_sync.h"
#include "editor/controllers/labels_controller.h"
#include "editor/controllers/project_controller.h"
#include "editor/controllers/takes_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/sync_job.h"
#include "editor/main_window.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/label_track.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/session_support.h"
#include "tests/unit/support.h"

namespace mg::editor {
namespace {

// A window with a new project holding the session folder's takes, the first one shown.
struct Annotating {
  MainWindow w;
  test::Session session;
  std::filesystem::path file;
  explicit Annotating(const std::string& name) : session(test::make_session(name)) {
    file = session.dir.parent_path() / "annotated.mgproj";
    w.set_error_dialogs(false);
    w.set_unsaved_prompt([](const QString&) { return QMessageBox::Discard; });
    w.resize(1300, 860);
    w.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&w));
    EXPECT_TRUE(w.project_controller()->new_project(QString::fromStdString(file.string())));
    QSignalSpy imported(w.project_controller(), &ProjectController::imported);
    EXPECT_TRUE(w.project_controller()->import_paths({QString::fromStdString(session.dir.string())}));
    EXPECT_TRUE(imported.wait(60000));
    EXPECT_TRUE(test::settled(w));
    doc()->undo_stack()->clear();  // the edits under test start here
  }
  Document* doc() { return w.document(); }
  int take_index(const std::string& name) {
    const TakeEntry* e = doc()->project().find(name);
    return e ? static_cast<int>(e - doc()->project().takes.data()) : -1;
  }
  std::string saved() {
    QString error;
    EXPECT_TRUE(doc()->save(&error)) << error.toStdString();
    return test::file_text(file);
  }
};

// A press at `from`, moves to `to` and a release there, as the mouse does.
void drag(QWidget* widget, QPoint from, QPoint to) {
  QTest::mousePress(widget, Qt::LeftButton, {}, from);
  const QPoint step = (to - from) / 4;
  for (int i = 1; i <= 4; ++i) QTest::mouseMove(widget, i == 4 ? to : from + step * i);
  QTest::mouseRelease(widget, Qt::LeftButton, {}, to);
}

TEST(Annotating, LabelsAreDraggedOnTheTrackAndEveryEditUndoesByteForByte) {
  MG_REQUIRE_SHARED_DATA();
  Annotating a("annotate_labels");
  const int t = a.take_index("a01_s1_t1");
  ASSERT_GE(t, 0);
  a.w.select(t, 0);
  ASSERT_TRUE(test::settled(a.w));
  LabelTrack* track = a.w.label_track();
  ASSERT_TRUE(track->editable()) << "a project take's labels can be edited";
  ASSERT_TRUE(track->labels().empty());
  const int frames = a.w.take()->frames();
  ASSERT_GE(frames, 40);
  const std::string original = a.saved();

  // Named through the prompt, which is offered the project's label names to complete from.
  QStringList offered;
  QString answer = QStringLiteral("wave");
  a.w.labels_controller()->set_name_prompt([&](const QString&, const QStringList& names, const QString&) {
    offered = names;
    return answer;
  });
  const int y = track->height() / 2;
  const auto x = [&](int frame) { return static_cast<int>(std::lround(track->x_of(frame))); };
  drag(track, {x(5), y}, {x(20), y});
  ASSERT_EQ(a.doc()->project().takes[ix(t)].labels.size(), 1u);
  Label l = a.doc()->project().takes[ix(t)].labels[0];
  EXPECT_EQ(l.name, "wave");
  EXPECT_NEAR(l.begin, 5, 1);
  EXPECT_NEAR(l.end, 20, 1);
  EXPECT_TRUE(offered.isEmpty()) << "no label in the project yet";
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Add label wave"));
  ASSERT_EQ(track->labels().size(), 1u) << "the track shows the edit";
  EXPECT_EQ(a.w.take_browser()->topLevelItem(t)->text(1), QStringLiteral("wave")) << "and the take list";
  const std::string added = a.saved();
  EXPECT_EQ(added, a.doc()->serialised());

  // Moved by its middle, 8 frames later; its length stays.
  const QRect bar = track->bar(0);
  drag(track, bar.center(), bar.center() + QPoint(x(l.begin + 8) - x(l.begin), 0));
  const Label moved = a.doc()->project().takes[ix(t)].labels[0];
  EXPECT_EQ(moved.end - moved.begin, l.end - l.begin);
  EXPECT_NEAR(moved.begin, l.begin + 8, 1);
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Move label wave"));
  const std::string after_move = a.saved();

  // Its end dragged out to frame 38: resized.
  drag(track, {track->bar(0).right(), y}, {x(38), y});
  const Label resized = a.doc()->project().takes[ix(t)].labels[0];
  EXPECT_EQ(resized.begin, moved.begin);
  EXPECT_NEAR(resized.end, 38, 1);
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Resize label wave"));
  const std::string after_resize = a.saved();

  // A second label, overlapping: the prompt now offers "wave"; the track stacks them in lanes.
  answer = QStringLiteral("clap");
  drag(track, {x(frames - 3), y}, {x(30), y});  // from free track back over the first
  EXPECT_EQ(offered, QStringList{QStringLiteral("wave")});
  ASSERT_EQ(a.doc()->project().takes[ix(t)].labels.size(), 2u);
  EXPECT_GT(track->bar(1).top(), track->bar(0).top()) << "overlapping labels lie in two lanes";
  const std::string two = a.saved();

  // A drag the user leaves unnamed makes nothing.
  answer.clear();
  const int steps = a.doc()->undo_stack()->count();
  drag(track, {x(0), track->bar(0).center().y()}, {x(3), track->bar(0).center().y()});
  EXPECT_EQ(a.doc()->undo_stack()->count(), steps);

  // Renamed by a double click, then the other deleted with the Delete key.
  answer = QStringLiteral("hello");
  QTest::mouseDClick(track, Qt::LeftButton, {}, track->bar(0).center());
  EXPECT_EQ(a.doc()->project().takes[ix(t)].labels[0].name, "hello");
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Rename label wave to hello"));
  const std::string renamed = a.saved();
  QTest::mouseClick(track, Qt::LeftButton, {}, track->bar(1).center());
  ASSERT_EQ(track->selected(), 1);
  QTest::keyClick(track, Qt::Key_Delete);
  ASSERT_EQ(a.doc()->project().takes[ix(t)].labels.size(), 1u);
  EXPECT_EQ(a.doc()->project().takes[ix(t)].labels[0].name, "hello");
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Delete label clap"));
  const std::string deleted = a.saved();

  // A label past the take's end is refused with a message, and nothing changes.
  QString error;
  EXPECT_FALSE(a.doc()->set_labels(t, {{"long", 0, frames + 1}}, QStringLiteral("x"), &error));
  EXPECT_TRUE(error.contains(QString::number(frames))) << error.toStdString();
  EXPECT_FALSE(a.doc()->set_labels(t, {{" ", 0, 5}}, QStringLiteral("x"), &error));

  // Undone step by step, each saved state is the one before, byte for byte; then redone.
  const std::vector<std::string> states{original, added, after_move, after_resize, two, renamed, deleted};
  for (std::size_t i = states.size() - 1; i > 0; --i) {
    a.doc()->undo_stack()->undo();
    EXPECT_EQ(a.saved(), states[i - 1]) << "undo to state " << i - 1;
  }
  EXPECT_TRUE(track->labels().empty());
  for (std::size_t i = 1; i < states.size(); ++i) {
    a.doc()->undo_stack()->redo();
    EXPECT_EQ(a.saved(), states[i]) << "redo to state " << i;
  }
  EXPECT_EQ(track->labels().size(), 1u);

  // Reopened, the labels are there.
  Document reopened;
  ASSERT_TRUE(reopened.open(QString::fromStdString(a.file.string()), &error)) << error.toStdString();
  ASSERT_EQ(reopened.project().takes[ix(t)].labels.size(), 1u);
  EXPECT_EQ(reopened.project().takes[ix(t)].labels[0].name, "hello");
  EXPECT_EQ(reopened.project().takes[ix(t)].labels[0].end, resized.end);
}

TEST(Annotating, SelectedTakesAreSynchronisedOnAWorkerInOneUndoStep) {
  MG_REQUIRE_SHARED_DATA();
  Annotating a("annotate_sync");
  const int t1 = a.take_index("a01_s1_t1"), t2 = a.take_index("a01_s1_t2"), bvh = a.take_index("131_01");
  ASSERT_GE(t1, 0);
  ASSERT_GE(t2, 0);
  ASSERT_GE(bvh, 0);
  for (const int t : {t1, t2}) a.doc()->set_sensor_site(t, 0, "right_wrist");
  a.doc()->undo_stack()->clear();
  const std::string before = a.saved();
  const Project placed = a.doc()->project();

  // Both UTD takes selected in the list (their sensor lines count for them).
  QTreeWidget* browser = a.w.take_browser();
  browser->clearSelection();
  browser->topLevelItem(t1)->setSelected(true);
  browser->topLevelItem(t2)->child(0)->setSelected(true);
  TakesController* tc = a.w.takes_controller();
  EXPECT_EQ(tc->selected_takes(), (std::vector<int>{t1, t2}));
  ASSERT_TRUE(tc->sync_selected_action()->isEnabled());
  QSignalSpy done(tc, &TakesController::synchronised);
  tc->sync_selected_action()->trigger();
  EXPECT_TRUE(tc->sync_job()->running()) << "it runs on a worker";
  EXPECT_FALSE(tc->sync_all_action()->isEnabled()) << "one synchronisation at a time";
  EXPECT_EQ(a.doc()->project().takes[ix(t1)].sensors[0].sync.source, SensorSync::Source::none);
  ASSERT_TRUE(done.wait(60000));
  EXPECT_EQ(a.doc()->undo_stack()->count(), 1);
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Synchronise 2 takes"));

  // The offsets are core's on the same takes.
  Project reference;
  reference.path = placed.path;
  reference.database = placed.database;
  reference.takes = {placed.takes[ix(t1)], placed.takes[ix(t2)]};
  SyncRun run;
  run.takes = {t1, t2};
  run.reports = synchronise_project(reference);
  ASSERT_EQ(run.reports.size(), 2u);
  EXPECT_EQ(done.front().front().toString(), sync_summary(run));
  EXPECT_TRUE(done.front().front().toString().startsWith(QStringLiteral("Synchronised "))) << "said to the user";
  for (int i = 0; i < 2; ++i) {
    const SensorSync& got = a.doc()->project().takes[ix(i == 0 ? t1 : t2)].sensors[0].sync;
    EXPECT_EQ(got.source, SensorSync::Source::automatic);
    EXPECT_DOUBLE_EQ(got.offset_s, reference.takes[ix(i)].sensors[0].sync.offset_s);
    EXPECT_DOUBLE_EQ(got.confidence, reference.takes[ix(i)].sensors[0].sync.confidence);
  }
  EXPECT_EQ(a.doc()->project().takes[ix(bvh)].sensors[0].sync.source, SensorSync::Source::none) << "not selected";
  EXPECT_TRUE(browser->topLevelItem(t1)->child(0)->text(1).contains(QStringLiteral("auto")));
  const std::string synced = a.saved();
  a.doc()->undo_stack()->undo();
  EXPECT_EQ(a.saved(), before) << "one undo: every offset as it was";
  a.doc()->undo_stack()->redo();
  EXPECT_EQ(a.saved(), synced);

  // All takes: the BVH's sensor has no site, so it fails and says so; the others still apply.
  QSignalSpy all(tc, &TakesController::synchronised);
  ASSERT_TRUE(tc->synchronise({t1, t2, bvh}));
  ASSERT_TRUE(all.wait(60000));
  EXPECT_TRUE(all.front().front().toString().contains(QStringLiteral("1 failed")))
      << all.front().front().toString().toStdString();

  // Cancelled at once: nothing changes.
  const std::string kept = a.saved();
  QSignalSpy ended(tc, &TakesController::sync_ended);
  ASSERT_TRUE(tc->synchronise({t1, t2}));
  tc->sync_job()->cancel();
  if (ended.isEmpty()) {
    QSignalSpy finished(tc, &TakesController::synchronised);
    QElapsedTimer clock;
    clock.start();
    while (ended.isEmpty() && finished.isEmpty() && clock.elapsed() < 60000) QTest::qWait(5);
    if (!finished.isEmpty()) GTEST_SKIP() << "the run ended before the cancel reached it";
  }
  ASSERT_FALSE(ended.isEmpty());
  EXPECT_EQ(ended.front().front().toString(), QStringLiteral("cancelled"));
  EXPECT_EQ(a.saved(), kept);
}

TEST(Annotating, ASensorFileIsAttachedByHandAndItsSiteClickedInTheViewport) {
  MG_REQUIRE_SHARED_DATA();
  Annotating a("annotate_attach");
  const int t = a.take_index("HDM_dg_06-03_03_120");
  ASSERT_GE(t, 0) << "the AMC take";
  ASSERT_TRUE(a.doc()->project().takes[ix(t)].sensors.empty());
  a.w.select(t, 0);
  ASSERT_TRUE(test::settled(a.w));
  const std::string before = a.saved();
  TakesController* tc = a.w.takes_controller();

  // A file that is no accelerometer CSV: refused, named, nothing changes.
  QSignalSpy failed(a.doc(), &Document::attach_failed);
  tc->attach_sensor(t, QString::fromStdString((a.session.dir / "notes.txt").string()));
  ASSERT_TRUE(failed.wait(30000));
  EXPECT_TRUE(failed.front().at(1).toString().contains(QStringLiteral("notes.txt")))
      << failed.front().at(1).toString().toStdString();
  EXPECT_EQ(a.doc()->undo_stack()->count(), 0);

  // The unpaired sensor of the session, attached to the AMC take.
  QSignalSpy attached(a.doc(), &Document::sensor_attached);
  tc->attach_sensor(t, QString::fromStdString((a.session.dir / "a99_s9_t9.accel.csv").string()));
  ASSERT_TRUE(attached.wait(30000));
  const TakeEntry& e = a.doc()->project().takes[ix(t)];
  ASSERT_EQ(e.sensors.size(), 1u);
  EXPECT_EQ(e.sensor.filename(), "a99_s9_t9.accel.csv");
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Attach a99_s9_t9.accel.csv to HDM_dg_06-03_03_120"));
  EXPECT_EQ(a.w.take_browser()->topLevelItem(t)->childCount(), 1);
  ASSERT_TRUE(test::settled(a.w));
  ASSERT_NE(a.w.take(), nullptr);
  EXPECT_EQ(a.w.take()->sensors.size(), 1u) << "the take shown has its new sensor";

  // Its site picked in the viewport: a click on the right wrist's joint as drawn.
  const Skeleton& sk = *a.w.take()->skeleton;
  const int wrist = sk.find("rwrist");
  ASSERT_GE(wrist, 0);
  const auto points = a.w.scene()->visible_points();
  const Eigen::Vector3d& p = points[ix(wrist)];
  const QPointF at = a.w.viewport()->project(p.x(), p.y(), p.z());
  EXPECT_EQ(a.w.joint_at(at), "rwrist");
  EXPECT_EQ(a.w.joint_at(at + QPointF(200, 200)), "") << "nowhere near a joint";
  a.w.start_site_pick(t, 0);
  ASSERT_TRUE(a.w.picking_site());
  QTest::mouseClick(a.w.viewport(), Qt::LeftButton, {}, at.toPoint());
  EXPECT_FALSE(a.w.picking_site());
  EXPECT_EQ(a.doc()->project().takes[ix(t)].sensors[0].site, "rwrist");
  EXPECT_EQ(a.doc()->undo_stack()->undoText(), QStringLiteral("Set sensor site to rwrist"));
  const std::string placed = a.saved();

  // Undone twice: no site, then no sensor file; the take shown loses its sensor again.
  a.doc()->undo_stack()->undo();
  EXPECT_EQ(a.doc()->project().takes[ix(t)].sensors[0].site, "");
  a.doc()->undo_stack()->undo();
  EXPECT_EQ(a.saved(), before);
  EXPECT_EQ(a.w.take_browser()->topLevelItem(t)->childCount(), 0);
  ASSERT_TRUE(test::settled(a.w));
  ASSERT_NE(a.w.take(), nullptr);
  EXPECT_TRUE(a.w.take()->sensors.empty());
  a.doc()->undo_stack()->redo();
  a.doc()->undo_stack()->redo();
  EXPECT_EQ(a.saved(), placed);
}

}  // namespace
}  // namespace mg::editor
