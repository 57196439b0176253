// The motion-graph side of the editor under Xvfb: building on a worker with progress and
// cancel while the window keeps responding, the distance matrix (zoom to full resolution,
// threshold slider, a click on a candidate shows both poses aligned), the graph view (clicks
// select and move the timeline) and the edits (delete, merge, default poses), all undoable and
// saved with the project.
#include <gtest/gtest.h>

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFormLayout>
#include <QImage>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QSlider>
#include <QTableWidget>
#include <QTest>
#include <QTimer>
#include <QUndoStack>
#include <numeric>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base/index.h"
#include "core/database/project.h"
#include "core/demo/demo.h"
#include "core/graph/graph_file.h"
#include "editor/document/document.h"
#include "editor/jobs/evaluation_job.h"
#include "editor/jobs/playback_job.h"
#include "editor/main_window.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/build_dialog.h"
#include "editor/views/distance_view.h"
#include "editor/views/evaluation_view.h"
#include "editor/views/graph_view.h"
#include "editor/views/playback_panel.h"
#include "editor/views/search_settings_edit.h"
#include "editor/views/trace_view.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/support.h"

namespace mg::editor {
namespace {

using test::expect_matches_baseline;
using test::settled;

// The demo performer with two repetitions per action, as a project in its own folder.
QString graph_demo_project(const std::string& name) {
  const auto dir = test::scratch_dir(name);
  demo::DemoOptions o;
  o.repetitions = 2;
  Project p = project_from_manifest(demo::write_demo(dir, o));
  save_project(p, dir / "demo.mgproj");
  return QString::fromStdString((dir / "demo.mgproj").string());
}

// The demo performer with three repetitions, one take per repetition, as a project at `rate_hz`.
QString split_demo_project(const std::string& name, double rate_hz = 60) {
  const auto dir = test::scratch_dir(name);
  demo::DemoOptions o;
  o.split_repetitions = true;
  o.repetitions = 3;
  Project project = project_from_manifest(demo::write_demo(dir, o));
  project.database.rate_hz = rate_hz;
  save_project(project, dir / "demo.mgproj");
  return QString::fromStdString((dir / "demo.mgproj").string());
}

struct Window {
  MainWindow w;
  explicit Window(const QString& project) {
    w.set_error_dialogs(false);
    w.resize(1300, 860);
    w.viewport()->setFixedSize(560, 420);
    w.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&w));
    w.open_file(project);
  }
  // Builds through the dialog and waits; returns how many times a timer of the GUI thread fired
  // while the job was running (what cannot depend on the machine's load: the event loop turned
  // during the build, however slowly). Checks that start() returned before the build was done.
  int build() {
    BuildDialog* dlg = w.open_build_dialog();
    EXPECT_NE(dlg, nullptr);
    QSignalSpy done(dlg->job(), &BuildGraphJob::finished);
    QTimer tick;
    int ticks = 0;
    QObject::connect(&tick, &QTimer::timeout, [&]() { ticks += dlg->job()->running(); });
    tick.start(5);
    dlg->start();
    EXPECT_TRUE(dlg->job()->running()) << "the build ran on the GUI thread";
    EXPECT_EQ(done.count(), 0);
    EXPECT_TRUE(done.wait(120000));
    tick.stop();
    return ticks;
  }
};

int first_alive(const MotionGraph& g, EdgeKind kind) {
  for (std::size_t e = 0; e < g.edges.size(); ++e)
    if (g.edges[e].alive() && g.edges[e].kind == kind && !g.edges[e].ring) return static_cast<int>(e);
  return -1;
}

TEST(GraphEditor, BuildRunsOnAWorkerWithProgressAndTheWindowKeepsResponding) {
  Window win(graph_demo_project("ge_build"));
  Document* doc = win.w.document();
  BuildDialog* dlg = win.w.open_build_dialog();
  ASSERT_NE(dlg, nullptr);
  QSignalSpy progress(dlg->job(), &BuildGraphJob::progress);
  // What the running stage's row said at each report (the dialog took the report first), and
  // every row once built (the dialog closes itself then, and is deleted).
  QStringList running_rows, final_rows;
  std::vector<double> final_seconds;
  int final_bar = -1;
  QObject::connect(dlg->job(), &BuildGraphJob::progress, dlg, [&]() {
    if (const int r = dlg->stages().running(); r >= 0) running_rows << dlg->stage_text(r);
  });
  QObject::connect(dlg, &BuildDialog::built, [&]() {
    for (int k = 0; k < static_cast<int>(dlg->stages().stages().size()); ++k) {
      final_rows << dlg->stage_text(k);
      final_seconds.push_back(dlg->stages().stages()[ix(k)].seconds);
    }
    final_bar = dlg->progress_bar()->value();
  });
  QElapsedTimer wall;
  wall.start();
  const int ticks = win.build();
  const double wall_s = static_cast<double>(wall.elapsed()) / 1000;
  EXPECT_GT(progress.count(), 5);
  // Every stage shown, each done with the time it took; together no longer than the build was
  // seen to take.
  ASSERT_EQ(final_rows.size(), 7);
  for (const QString& row : final_rows) EXPECT_TRUE(row.startsWith(QStringLiteral("done in "))) << row.toStdString();
  EXPECT_LE(std::accumulate(final_seconds.begin(), final_seconds.end(), 0.0), wall_s + 0.01);
  EXPECT_EQ(final_bar, 1000);
  ASSERT_FALSE(running_rows.isEmpty());
  EXPECT_FALSE(running_rows.filter(QStringLiteral(" %")).isEmpty())
      << running_rows.join(QLatin1Char('|')).toStdString();
  // The event loop kept turning while the build ran on its worker (how long it ever waited is
  // a latency, measured by a benchmark under controlled load, not here).
  EXPECT_GT(ticks, 0);
  ASSERT_NE(doc->graph(), nullptr);
  EXPECT_GT(doc->graph()->alive_nodes(), 50);
  EXPECT_EQ(doc->undo_stack()->count(), 1);
  EXPECT_EQ(win.w.graph_view()->graph(), doc->graph().get());
  EXPECT_GT(win.w.distance_view()->canvas()->candidate_count(), 50);
  // Undo takes the graph away again, redo brings the same one back.
  const std::string built = doc->serialised_graph();
  doc->undo_stack()->undo();
  EXPECT_EQ(doc->graph(), nullptr);
  doc->undo_stack()->redo();
  EXPECT_EQ(doc->serialised_graph(), built);
}

TEST(GraphEditor, CancelStopsTheBuildAndKeepsTheGraph) {
  Window win(graph_demo_project("ge_cancel"));
  BuildDialog* dlg = win.w.open_build_dialog();
  QSignalSpy cancelled(dlg->job(), &BuildGraphJob::cancelled);
  QSignalSpy finished(dlg->job(), &BuildGraphJob::finished);
  QObject::connect(dlg->job(), &BuildGraphJob::progress, dlg, [dlg](const QString& stage, double) {
    if (stage == QStringLiteral("distance")) QTest::mouseClick(dlg->cancel_button(), Qt::LeftButton);
  });
  dlg->start();
  ASSERT_TRUE(cancelled.wait(120000));
  EXPECT_EQ(finished.count(), 0);
  EXPECT_EQ(win.w.document()->graph(), nullptr);
  EXPECT_EQ(win.w.document()->undo_stack()->count(), 0);
  EXPECT_EQ(dlg->progress_bar()->value(), 0);
}

TEST(GraphEditor, DistanceMatrixZoomsToFullResolutionAndACandidateShowsBothPosesAligned) {
  Window win(graph_demo_project("ge_distance"));
  win.build();
  DistanceView* view = win.w.distance_view();
  DistanceCanvas* canvas = view->canvas();
  const auto& scan = *win.w.document()->built().scan;
  EXPECT_FALSE(canvas->full_resolution());
  // The threshold slider: more pairs below it, more candidates, counted at once.
  int previous = -1;
  for (double q : {0.002, 0.01, 0.05, 0.15}) {
    view->set_quantile(q);
    EXPECT_GE(canvas->candidate_count(), previous);
    previous = canvas->candidate_count();
  }
  EXPECT_GT(previous, 0);
  view->set_quantile(0.05);
  // Zoom on one candidate: the visible block is computed at full resolution.
  const auto it = std::find_if(scan.minima.begin(), scan.minima.end(),
                               [&](const LocalMinimum& m) { return m.distance <= canvas->threshold(); });
  ASSERT_NE(it, scan.minima.end());
  canvas->set_view(QRectF(it->j - 150, it->i - 150, 300, 300));
  EXPECT_TRUE(canvas->full_resolution());
  const QImage shot = canvas->grab().toImage();
  std::set<QRgb> colours;
  for (int y = 0; y < shot.height(); y += 7)
    for (int x = 0; x < shot.width(); x += 7) colours.insert(shot.pixel(x, y));
  EXPECT_GT(colours.size(), 20u) << "the heat map is drawn";
  // Click the candidate marker: the viewport shows both windows' poses, j aligned onto i.
  QSignalSpy activated(canvas, &DistanceCanvas::candidate_activated);
  QTest::mouseClick(canvas, Qt::LeftButton, Qt::NoModifier, canvas->to_widget(it->i, it->j).toPoint());
  ASSERT_EQ(activated.count(), 1);
  ASSERT_TRUE(settled(win.w));  // the take of frame i is imported first if need be
  EXPECT_TRUE(win.w.scene()->has_overlay());
  EXPECT_EQ(win.w.global_frame(), it->i);
  // Overlay pixels: the aligned pose is drawn in its colour where the first one's hips project.
  const auto& db = *win.w.document()->built().database;
  const Alignment t = win.w.document()->built().engine->pair(it->i, it->j);
  const QImage img = win.w.viewport()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  int coloured = 0;
  for (int p = 0; p < db.point_count(); ++p) {
    const Eigen::Vector3d q = apply_alignment(t, db.point(it->j, p).cast<double>());
    const QPointF px = win.w.viewport()->project(q.x(), q.y(), q.z());
    const QColor c = img.pixelColor(std::clamp(static_cast<int>(px.x()), 0, img.width() - 1),
                                    std::clamp(static_cast<int>(px.y()), 0, img.height() - 1));
    coloured += c.red() > 120 && c.blue() > 120 && c.green() < c.red();  // magenta or cyan-over-magenta mix
  }
  EXPECT_GT(coloured, db.point_count() / 3);
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  VtkViewport::grab_with_viewport(&win.w, win.w.viewport())
      .save(QStringLiteral(MG_ACTUAL_DIR "/graph_editor_candidate.png"));
}

TEST(GraphEditor, ClickingTheGraphMovesTheTimelineAndEveryEditUndoesAndSaves) {
  const QString project = graph_demo_project("ge_edit");
  Window win(project);
  win.build();
  Document* doc = win.w.document();
  GraphView* view = win.w.graph_view();
  const std::string built = doc->serialised_graph();
  const auto g = doc->graph();

  // A click on a node selects it and shows its take at its frame.
  // (the node of take 3 farthest from any other drawn node, so that the click is unambiguous)
  int node = -1;
  double room = 0;
  for (std::size_t v = 0; v < g->nodes.size(); ++v) {
    if (!g->nodes[v].alive() || g->nodes[v].ring >= 0 || g->nodes[v].take != 3) continue;
    double nearest = 1e9;
    for (std::size_t u = 0; u < g->nodes.size(); ++u)
      if (u != v && g->nodes[u].ring >= -1) {
        const QPointF d = view->node_position(static_cast<int>(u)) - view->node_position(static_cast<int>(v));
        nearest = std::min(nearest, std::hypot(d.x(), d.y()));
      }
    if (nearest > room) room = nearest, node = static_cast<int>(v);
  }
  ASSERT_GE(node, 0);
  ASSERT_GT(room, 3.0);
  QTest::mouseClick(view, Qt::LeftButton, Qt::NoModifier, view->node_position(node).toPoint());
  ASSERT_EQ(view->selected_nodes(), std::set<int>{node});
  ASSERT_TRUE(settled(win.w));
  EXPECT_EQ(win.w.take()->name, g->takes[3].name);
  EXPECT_NEAR(win.w.global_frame(), g->node(node).frame, 1);
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  view->grab().save(QStringLiteral(MG_ACTUAL_DIR "/graph_view.png"));

  // Delete a transition with the keyboard.
  const int t = first_alive(*g, EdgeKind::transition);
  view->select_edge(t);
  ASSERT_TRUE(settled(win.w));
  EXPECT_TRUE(win.w.scene()->has_overlay());
  const int transitions = g->alive_edges(EdgeKind::transition);
  view->setFocus();
  QTest::keyClick(view, Qt::Key_Delete);
  EXPECT_EQ(doc->graph()->alive_edges(EdgeKind::transition), transitions - 1);
  EXPECT_EQ(doc->graph()->edge(t).removed, Removal::user);

  // Merge two neighbouring interior nodes (Ctrl+click, then M).
  const auto cur = doc->graph();
  std::vector<int> lane;
  for (std::size_t v = 0; v < cur->nodes.size(); ++v)
    if (cur->nodes[v].alive() && cur->nodes[v].ring < 0 && cur->nodes[v].take == 2) lane.push_back(static_cast<int>(v));
  std::sort(lane.begin(), lane.end(), [&](int a, int b) { return cur->node(a).frame < cur->node(b).frame; });
  ASSERT_GE(lane.size(), 4u);
  view->select_node(lane[1]);
  view->select_node(lane[2], true);
  const int nodes = cur->alive_nodes();
  QTest::keyClick(view, Qt::Key_M);
  EXPECT_EQ(doc->graph()->alive_nodes(), nodes - 1);

  // A default pose at the frame shown: the rings are rebuilt with one more.
  const std::size_t rings = doc->graph()->rings.size();
  win.w.select(static_cast<int>(doc->project().takes.size()) - 1, 0);  // a still default-pose take
  ASSERT_TRUE(settled(win.w));
  win.w.set_frame(100);
  emit view->default_pose_requested();
  ASSERT_EQ(doc->graph()->rings.size(), rings + 1);
  const std::string edited = doc->serialised_graph();
  EXPECT_EQ(doc->undo_stack()->count(), 4);

  // Undo everything: the graph as built; redo: as edited. Byte for byte.
  for (int i = 0; i < 3; ++i) doc->undo_stack()->undo();
  EXPECT_EQ(doc->serialised_graph(), built);
  for (int i = 0; i < 3; ++i) doc->undo_stack()->redo();
  EXPECT_EQ(doc->serialised_graph(), edited);

  // Saved with the project and reopened: the same graph, editable once its takes are loaded.
  QString error;
  ASSERT_TRUE(doc->save(&error)) << error.toStdString();
  Document again;
  QSignalSpy ready(&again, &Document::database_ready);
  ASSERT_TRUE(again.open(project, &error)) << error.toStdString();
  EXPECT_TRUE(again.graph_loading()) << "the graph file is read on a worker";
  ASSERT_TRUE(test::graph_read(again));
  EXPECT_EQ(again.serialised_graph(), edited);
  ASSERT_TRUE(ready.wait(60000));
  // The distances were scanned again for the distance view: the same candidates as the build's.
  ASSERT_NE(again.built().scan, nullptr);
  EXPECT_EQ(again.built().scan->minima.size(), doc->built().scan->minima.size());
  EXPECT_EQ(again.built().scan->histogram.total, doc->built().scan->histogram.total);
  ASSERT_TRUE(again.delete_transition(first_alive(*again.graph(), EdgeKind::transition), &error))
      << error.toStdString();
  // An edit that does not apply says why and changes nothing.
  const std::string before_bad = again.serialised_graph();
  EXPECT_FALSE(again.merge_nodes({0}, &error));
  EXPECT_FALSE(error.isEmpty());
  EXPECT_EQ(again.serialised_graph(), before_bad);
}

}  // namespace
}  // namespace mg::editor

namespace mg::editor {
namespace {

// A build and everything derived from it is one undo state: after a rebuild with another window
// is undone, a merge uses the first build's engine and gives exactly the merge made on the first
// build; redoing the rebuild brings its own database and engine back.
TEST(GraphEditor, UndoingARebuildBringsBackItsDatabaseAndEngine) {
  const QString project = graph_demo_project("ge_undo_build");
  Document doc;
  QString error;
  ASSERT_TRUE(doc.open(project, &error)) << error.toStdString();
  ASSERT_TRUE(test::graph_read(doc));
  auto build = [&](int window) {
    BuildGraphJob job;
    QSignalSpy done(&job, &BuildGraphJob::finished);
    std::shared_ptr<const BuiltGraph> result;
    QObject::connect(&job, &BuildGraphJob::finished,
                     [&](std::shared_ptr<const BuiltGraph> b) { result = std::move(b); });
    GraphParams params;
    params.window = window;
    job.start(doc.project(), params);
    EXPECT_TRUE(done.wait(120000));
    doc.take_build(result);
  };
  build(10);
  const auto first = doc.graph();
  const auto first_engine = doc.built().engine;
  ASSERT_NE(first, nullptr);
  ASSERT_EQ(first_engine->window(), 10);
  std::vector<int> lane;
  for (std::size_t v = 0; v < first->nodes.size(); ++v)
    if (first->nodes[v].alive() && first->nodes[v].ring < 0 && first->nodes[v].take == 2)
      lane.push_back(static_cast<int>(v));
  std::sort(lane.begin(), lane.end(), [&](int a, int b) { return first->node(a).frame < first->node(b).frame; });
  ASSERT_GE(lane.size(), 4u);
  ASSERT_TRUE(doc.merge_nodes({lane[1], lane[2]}, &error)) << error.toStdString();
  const std::string merged_on_first = doc.serialised_graph();
  doc.undo_stack()->undo();

  build(20);
  EXPECT_EQ(doc.built().engine->window(), 20);
  const std::string second = doc.serialised_graph();
  doc.undo_stack()->undo();  // back to the first build, with its own engine
  EXPECT_EQ(doc.graph(), first);
  EXPECT_EQ(doc.built().engine, first_engine);
  ASSERT_TRUE(doc.merge_nodes({lane[1], lane[2]}, &error)) << error.toStdString();
  EXPECT_EQ(doc.serialised_graph(), merged_on_first);
  doc.undo_stack()->undo();
  doc.undo_stack()->redo();  // the merge again
  doc.undo_stack()->undo();
  // Pushing the merge dropped the rebuild from the redo history; build again and undo/redo.
  build(20);
  EXPECT_EQ(doc.serialised_graph(), second);
  doc.undo_stack()->undo();
  EXPECT_EQ(doc.built().engine->window(), 10);
  doc.undo_stack()->redo();
  EXPECT_EQ(doc.built().engine->window(), 20);
  EXPECT_EQ(doc.serialised_graph(), second);
}

// Closing the window or opening another project over unsaved changes asks first: Cancel keeps
// everything as it is, Save writes the project before going on, Discard goes on without it.
TEST(GraphEditor, UnsavedChangesAreSavedDiscardedOrKeptBeforeTheProjectGoes) {
  const QString first = graph_demo_project("ge_unsaved_a"), second = graph_demo_project("ge_unsaved_b");
  Window win(first);
  Document* doc = win.w.document();
  ASSERT_TRUE(doc->is_open());
  const std::string saved = doc->serialised();
  QStringList asked;
  QMessageBox::StandardButton answer = QMessageBox::Cancel;
  win.w.set_unsaved_prompt([&](const QString& what) {
    asked << what;
    return answer;
  });
  // Nothing changed: no question.
  win.w.open_file(first);
  EXPECT_TRUE(asked.isEmpty());
  doc->set_sync_offset(0, 0, 0.25);
  const std::string edited = doc->serialised();
  ASSERT_NE(edited, saved);
  // Cancel: the edited project stays open, nothing is written.
  win.w.open_file(second);
  ASSERT_EQ(asked.size(), 1);
  EXPECT_TRUE(asked.back().contains(QStringLiteral("demo.mgproj")));
  EXPECT_EQ(doc->serialised(), edited);
  EXPECT_EQ(QString::fromStdString(doc->project().path.string()), first);
  QCloseEvent close;
  QApplication::sendEvent(&win.w, &close);
  EXPECT_FALSE(close.isAccepted());
  EXPECT_EQ(asked.size(), 2);
  // Save: written, then the other project opens.
  answer = QMessageBox::Save;
  win.w.open_file(second);
  EXPECT_EQ(QString::fromStdString(doc->project().path.string()), second);
  EXPECT_EQ(load_project(first.toStdString()).takes[0].sensors[0].sync.offset_s, 0.25);
  // Discard: the edit of the second is dropped, the file stays as it was.
  doc->set_sync_offset(0, 0, 0.5);
  answer = QMessageBox::Discard;
  win.w.open_file(first);
  EXPECT_EQ(QString::fromStdString(doc->project().path.string()), first);
  EXPECT_NE(load_project(second.toStdString()).takes[0].sensors[0].sync.offset_s, 0.5);
  QCloseEvent clean;
  QApplication::sendEvent(&win.w, &clean);
  EXPECT_TRUE(clean.isAccepted());
}

TEST(GraphEditor, PlaybackDrivesTheGraphWithARecordedTakeAndShowsTheWalk) {
  Window win(graph_demo_project("ge_playback"));
  PlaybackPanel* panel = win.w.playback_panel();
  ASSERT_NE(panel, nullptr);
  EXPECT_FALSE(panel->play()->isEnabled());  // no graph yet
  EXPECT_FALSE(win.w.start_playback(0));
  win.build();
  ASSERT_TRUE(panel->play()->isEnabled());
  // Every demo take has sensors; choose the right curls.
  const int row = panel->takes()->findText(QStringLiteral("demo_curl_right"));
  ASSERT_GE(row, 0);
  panel->takes()->setCurrentIndex(row);
  QSignalSpy done(win.w.findChild<PlaybackJob*>(), &PlaybackJob::finished);
  // Settings the mode does not take are refused in the panel before anything runs.
  panel->settings_edit()->setText(QStringLiteral("hold=soon"));
  QTest::mouseClick(panel->play(), Qt::LeftButton);
  EXPECT_TRUE(panel->step_text().contains(QStringLiteral("hold"))) << panel->step_text().toStdString();
  EXPECT_FALSE(win.w.findChild<PlaybackJob*>()->running());
  panel->settings_edit()->setText(QStringLiteral("margin=0.8;  hold=10"));  // the defaults, spelt out
  QTest::mouseClick(panel->play(), Qt::LeftButton);
  ASSERT_TRUE(done.wait(60000));
  const Playback* p = win.w.playback();
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(win.w.showing_playback());
  EXPECT_EQ(win.w.take(), nullptr);
  EXPECT_EQ(win.w.scene()->frames(), static_cast<int>(p->walk.size()));
  EXPECT_GT(p->walk.size(), 300u);  // the take's seconds at 60 Hz
  EXPECT_TRUE(win.w.playing());
  win.w.set_playing(false);
  // The frame on screen: its clip in the panel and highlighted in the graph view.
  bool curled = false;
  for (int k : {30, 200, 300}) {
    win.w.set_frame(k);
    const PlayedFrame& f = p->walk[ix(k)];
    EXPECT_EQ(win.w.graph_view()->walk_current(), f.clip);
    EXPECT_TRUE(panel->step_text().contains(QStringLiteral("clip %1").arg(f.clip))) << panel->step_text().toStdString();
    EXPECT_TRUE(panel->step_text().contains(QStringLiteral("threshold")));
    curled = curled || panel->step_text().contains(QStringLiteral("curl_right"));
  }
  EXPECT_TRUE(curled);
  EXPECT_GT(win.w.graph_view()->walk().size(), 2u);
  // The avatar moves: the drawn joints differ between two frames.
  win.w.set_frame(0);
  const auto a = win.w.scene()->visible_points();
  win.w.set_frame(120);
  const auto b = win.w.scene()->visible_points();
  ASSERT_EQ(a.size(), b.size());
  double moved = 0;
  for (std::size_t i = 0; i < a.size(); ++i) moved = std::max(moved, (a[i] - b[i]).norm());
  EXPECT_GT(moved, 0.05);
  // The settings reach the search: with a novelty gate nothing can pass, the avatar never
  // leaves the default pose.
  panel->settings_edit()->setText(QStringLiteral("fit=1e-9"));
  QTest::mouseClick(panel->play(), Qt::LeftButton);
  ASSERT_TRUE(done.wait(60000));
  const Playback* gated = win.w.playback();
  ASSERT_NE(gated, nullptr);
  win.w.set_playing(false);
  for (int k = 0; k < static_cast<int>(gated->walk.size()); k += 20) {
    win.w.set_frame(k);
    EXPECT_FALSE(panel->step_text().contains(QStringLiteral("curl_right")))
        << k << ": " << panel->step_text().toStdString();
  }
  // Another take of the project clears the walk.
  win.w.select(1, 0);
  ASSERT_TRUE(settled(win.w));
  EXPECT_FALSE(win.w.showing_playback());
  EXPECT_TRUE(win.w.graph_view()->walk().empty());
}

// The rewind view of a playback: for every frame, the trace view shows that frame's record (the
// rule in words, the candidates best first with their distances, each row coloured by its
// cost); where the search started a motion its top candidate is what the avatar shows next; a
// click on a candidate shows its pose beside the frame shown until the timeline moves; Export
// trace writes the same records as mgtool play --trace.
TEST(GraphEditor, TheSearchTraceRewindsEveryFrameOfAPlayback) {
  Window win(graph_demo_project("ge_trace"));
  win.build();
  PlaybackPanel* panel = win.w.playback_panel();
  panel->takes()->setCurrentIndex(panel->takes()->findText(QStringLiteral("demo_curl_right")));
  QSignalSpy done(win.w.findChild<PlaybackJob*>(), &PlaybackJob::finished);
  QTest::mouseClick(panel->play(), Qt::LeftButton);
  ASSERT_TRUE(done.wait(60000));
  win.w.set_playing(false);
  const Playback* p = win.w.playback();
  ASSERT_NE(p, nullptr);
  auto* trace = win.w.findChild<SearchTraceView*>();
  ASSERT_NE(trace, nullptr);
  QTableWidget* table = trace->candidates();
  int started = -1;
  for (int k = 0; k < static_cast<int>(p->walk.size()); ++k) {
    const PlayedFrame& f = p->walk[ix(k)];
    if (started < 0 && f.why.rule == SearchRule::started) started = k;
    if (k % 23 != 0 && f.why.rule != SearchRule::started) continue;
    win.w.set_frame(k);
    ASSERT_EQ(trace->frame(), k);
    EXPECT_TRUE(trace->header_text().contains(SearchTraceView::explain(f.why.rule).toHtmlEscaped()))
        << k << ": " << trace->header_text().toStdString();
    ASSERT_EQ(table->rowCount(), f.why.count) << k;
    for (int r = 0; r < f.why.count; ++r) {
      const TraceCandidate& c = f.why.top[ix(r)];
      EXPECT_EQ(table->item(r, 0)->data(Qt::UserRole).toInt(), c.frame);
      EXPECT_EQ(table->item(r, 4)->text(), QString::number(c.d, 'g', 3));
      EXPECT_EQ(table->item(r, 1)->background().color(), SearchTraceView::cost_colour(c.d, f.threshold));
      if (r > 0) {
        EXPECT_LE(f.why.top[ix(r - 1)].d, c.d);
      }
    }
  }
  ASSERT_GE(started, 0) << "the right curls start something";
  const PlayedFrame& s = p->walk[ix(started)];
  ASSERT_GT(s.why.count, 0);
  EXPECT_EQ(s.left_by, s.why.top[0].way) << "the top candidate is the way taken";
  const int next = p->walk[ix(started + 1)].frame;
  EXPECT_TRUE(next == s.why.top[0].frame || next == s.why.top[0].frame + 1) << next;

  // A candidate clicked: its pose beside the frame shown, until the timeline moves.
  win.w.set_frame(started);
  EXPECT_FALSE(win.w.scene()->has_overlay());
  const QRect cell = table->visualItemRect(table->item(0, 2));
  QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, cell.center());
  EXPECT_TRUE(win.w.scene()->has_overlay());
  win.w.set_frame(started + 1);
  EXPECT_FALSE(win.w.scene()->has_overlay());

  // Exported: mgtool play --trace's records.
  const QString out = QDir::temp().filePath(QStringLiteral("mg_ge_trace.json"));
  QString error;
  ASSERT_TRUE(trace->export_trace(out, &error)) << error.toStdString();
  const auto j = nlohmann::json::parse(test::file_text(out.toStdString()));
  EXPECT_EQ(j["format"], "motion-graph-studio.search-trace");
  ASSERT_EQ(j["records"].size(), p->walk.size());
  EXPECT_EQ(j["records"][ix(started)]["rule"], "started");
  EXPECT_EQ(j["records"][ix(started)]["candidates"][0]["frame"], s.why.top[0].frame);
  EXPECT_EQ(j["records"][ix(started)]["left_by"], s.left_by);
  win.w.set_frame(started);
  trace->resize(1100, 260);
  trace->grab().save(QStringLiteral(MG_ACTUAL_DIR "/search_trace.png"));
}

}  // namespace
}  // namespace mg::editor

namespace mg::editor {
namespace {

// What the Evaluation dock runs is stored in the project: Run records the setup and the search
// settings as one undo step (undo puts the fields back), the evaluation uses the project's own
// database rate, and the saved project reopens with the same fields.
TEST(GraphEditor, EvaluationSettingsAreTheProjectsUndoableAndSaved) {
  const QString path = split_demo_project("ge_eval_store", 30);  // not the protocol's default 60 Hz
  {
    Window win(path);
    Document* doc = win.w.document();
    EvaluationView* view = win.w.evaluation_view();
    view->actions_edit()->setText(QStringLiteral("curl_right,curl_left"));
    view->unknown_edit()->setText(QStringLiteral("golf_swing"));
    view->train_edit()->setText(QStringLiteral("repetition=1,2"));
    view->test_edit()->setText(QStringLiteral("repetition=3"));
    view->settings_edit()->setText(QStringLiteral("margin=0.7"));
    QSignalSpy done(win.w.evaluation_job(), &EvaluationJob::finished);
    QTest::mouseClick(view->run_button(), Qt::LeftButton);
    ASSERT_TRUE(done.wait(120000)) << view->summary().toStdString();
    EXPECT_EQ(view->result()->rate_hz, 30);  // the project's database, not a default one
    EXPECT_EQ(doc->project().evaluation.train, "repetition=1,2");
    EXPECT_EQ(doc->project().evaluation.actions, (std::vector<std::string>{"curl_right", "curl_left"}));
    EXPECT_DOUBLE_EQ(doc->project().search.match.margin, 0.7);
    EXPECT_EQ(doc->undo_stack()->count(), 1);
    // Run again unchanged: nothing new to undo.
    QTest::mouseClick(view->run_button(), Qt::LeftButton);
    ASSERT_TRUE(done.wait(120000));
    EXPECT_EQ(doc->undo_stack()->count(), 1);
    doc->undo_stack()->undo();
    EXPECT_TRUE(view->train_edit()->text().isEmpty());
    EXPECT_TRUE(view->settings_edit()->text().isEmpty());
    doc->undo_stack()->redo();
    EXPECT_EQ(view->train_edit()->text(), QStringLiteral("repetition=1,2"));
    EXPECT_EQ(view->settings_edit()->text(), QStringLiteral("margin=0.7"));
    QString error;
    ASSERT_TRUE(doc->save(&error)) << error.toStdString();
  }
  Window again(path);
  EvaluationView* view = again.w.evaluation_view();
  EXPECT_EQ(view->train_edit()->text(), QStringLiteral("repetition=1,2"));
  EXPECT_EQ(view->test_edit()->text(), QStringLiteral("repetition=3"));
  EXPECT_EQ(view->actions_edit()->text(), QStringLiteral("curl_right,curl_left"));
  EXPECT_EQ(view->settings_edit()->text(), QStringLiteral("margin=0.7"));
  EXPECT_EQ(again.w.playback_panel()->settings_edit()->text(),
            QStringLiteral("margin=0.7"));  // one setting for both docks
}

TEST(GraphEditor, EvaluationReportRunsInTheBackgroundAndExportsCsvAndPng) {
  Window win(split_demo_project("ge_eval"));
  EvaluationView* view = win.w.evaluation_view();
  ASSERT_NE(view, nullptr);
  // The actions are prefilled from the project's labels; keep the ones with repetitions.
  EXPECT_TRUE(view->actions_edit()->text().contains(QStringLiteral("curl_right")));
  view->actions_edit()->setText(QStringLiteral("curl_right,curl_left,tennis_serve,basketball_shot"));
  view->unknown_edit()->setText(QStringLiteral("golf_swing"));
  view->train_edit()->setText(QStringLiteral("repetition=1,2"));
  view->test_edit()->setText(QStringLiteral("repetition=3"));
  // The dock's first paint with the progress bar shown is slow under Xvfb's software GL (about
  // 150 ms here, three times that on a loaded machine) and is not the job's: paint it once first.
  view->set_busy(true, QStringLiteral("import"), 0);
  QCoreApplication::processEvents();
  view->set_busy(false);
  QCoreApplication::processEvents();
  QSignalSpy done(win.w.evaluation_job(), &EvaluationJob::finished);
  QSignalSpy progress(win.w.evaluation_job(), &EvaluationJob::progress);
  QTimer tick;
  int ticks = 0;  // while the job runs: the event loop turns (load cannot change that)
  QObject::connect(&tick, &QTimer::timeout, [&]() { ticks += win.w.evaluation_job()->running(); });
  tick.start(5);
  QTest::mouseClick(view->run_button(), Qt::LeftButton);
  // The click returns at once: the evaluation runs on a worker, its result is not there yet.
  EXPECT_TRUE(win.w.evaluation_job()->running());
  EXPECT_EQ(view->result(), nullptr);
  ASSERT_TRUE(done.wait(120000)) << view->summary().toStdString();
  tick.stop();
  EXPECT_GT(progress.count(), 2);
  EXPECT_GT(ticks, 0);
  ASSERT_NE(view->result(), nullptr);
  const EvalResult& r = *view->result();
  EXPECT_EQ(view->action_table()->rowCount(), 4);
  EXPECT_TRUE(view->summary().contains(QStringLiteral("accuracy %1").arg(r.accuracy, 0, 'f', 3)));
  // Confusion: one row per test label (4 actions + golf), cells adding up to the test takes.
  EXPECT_EQ(view->confusion_table()->rowCount(), 5);
  const auto confusion_total = [view]() {
    int total = 0;
    for (int i = 0; i < view->confusion_table()->rowCount(); ++i)
      for (int j = 0; j < view->confusion_table()->columnCount(); ++j)
        total += view->confusion_table()->item(i, j)->text().toInt();
    return total;
  };
  EXPECT_EQ(confusion_total(), 5);
  {  // The report as a reviewer sees it, at a fixed size, against its baseline.
    EvaluationView report;
    report.resize(560, 820);
    report.set_setup(win.w.document()->project().evaluation, win.w.document()->project().search);
    report.show_result(std::make_shared<const EvalResult>(r));
    expect_matches_baseline(report.grab().toImage(), QStringLiteral("evaluation_view_demo"));
  }
  // Exports.
  const QString csv = QString::fromStdString((test::scratch_dir("ge_eval_export") / "report.csv").string());
  const QString png =
      QString::fromStdString((std::filesystem::path(csv.toStdString()).parent_path() / "report.png").string());
  QString error;
  ASSERT_TRUE(view->export_csv(csv, &error)) << error.toStdString();
  ASSERT_TRUE(view->export_png(png, &error)) << error.toStdString();
  QFile f(csv);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QString text = QString::fromUtf8(f.readAll());
  EXPECT_TRUE(text.startsWith(QStringLiteral("action,n,cr,ir,nr\n")));
  EXPECT_TRUE(text.contains(QStringLiteral("curl_right,1,")));
  EXPECT_TRUE(text.contains(QStringLiteral("accuracy,")));
  EXPECT_TRUE(text.contains(QStringLiteral("confusion")));
  const QImage image(png);
  ASSERT_FALSE(image.isNull());
  EXPECT_GT(image.width(), 200);
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 7)
    for (int x = 0; x < image.width(); x += 7) colours.insert(image.pixel(x, y));
  EXPECT_GT(colours.size(), 5u);  // text and tables, not a blank grab
  // A bad filter is reported in the view, nothing else changes.
  view->train_edit()->setText(QStringLiteral("repetition"));
  QSignalSpy failed(win.w.evaluation_job(), &EvaluationJob::failed);
  QTest::mouseClick(view->run_button(), Qt::LeftButton);
  ASSERT_TRUE(failed.wait(20000));
  EXPECT_TRUE(view->summary().contains(QStringLiteral("repetition")));
  EXPECT_EQ(view->result(), &r);
  // So is a bad search setting, before anything runs.
  view->train_edit()->setText(QStringLiteral("repetition=1,2"));
  view->settings_edit()->setText(QStringLiteral("margin=wide"));
  QTest::mouseClick(view->run_button(), Qt::LeftButton);
  EXPECT_FALSE(win.w.evaluation_job()->running());
  EXPECT_TRUE(view->summary().contains(QStringLiteral("margin"))) << view->summary().toStdString();
  EXPECT_EQ(view->result(), &r);
  // Fillers: two other actions of the demo join the database; their test takes are not played.
  view->settings_edit()->setText(QString());
  view->fillers_edit()->setText(QStringLiteral("lift_right, lift_left"));
  view->settings_edit()->mode_box()->setCurrentIndex(
      view->settings_edit()->mode_box()->findData(QStringLiteral("match")));
  QSignalSpy again(win.w.evaluation_job(), &EvaluationJob::finished);
  QTest::mouseClick(view->run_button(), Qt::LeftButton);
  ASSERT_TRUE(again.wait(120000)) << view->summary().toStdString();
  ASSERT_NE(view->result(), nullptr);
  EXPECT_NE(view->result(), &r);
  EXPECT_EQ(confusion_total(), 5);
  EXPECT_EQ(view->result()->takes.size(), 5u);
  // A filler that no train take has fails with its name; in the paper mode fillers are refused
  // before anything runs.
  const EvalResult* kept = view->result();
  view->fillers_edit()->setText(QStringLiteral("no_such_action"));
  QTest::mouseClick(view->run_button(), Qt::LeftButton);
  ASSERT_TRUE(failed.wait(20000));
  EXPECT_TRUE(view->summary().contains(QStringLiteral("no_such_action"))) << view->summary().toStdString();
  EXPECT_EQ(view->result(), kept);
  // So does a bad filter of the filler takes (the Filler takes field, as --filler-train).
  view->fillers_edit()->setText(QStringLiteral("lift_right"));
  view->filler_train_edit()->setText(QStringLiteral("repetition"));
  QTest::mouseClick(view->run_button(), Qt::LeftButton);
  ASSERT_TRUE(failed.wait(20000));
  EXPECT_TRUE(view->summary().contains(QStringLiteral("filler train filter"))) << view->summary().toStdString();
  EXPECT_EQ(view->result(), kept);
  view->filler_train_edit()->clear();
  view->settings_edit()->mode_box()->setCurrentIndex(
      view->settings_edit()->mode_box()->findData(QStringLiteral("paper")));
  QTest::mouseClick(view->run_button(), Qt::LeftButton);
  EXPECT_FALSE(win.w.evaluation_job()->running());
  EXPECT_TRUE(view->summary().contains(QStringLiteral("fillers"))) << view->summary().toStdString();
}

// The settings field under a German desktop: QApplication has set the user's locale, whose
// decimal point is ','. "margin=0.7" is still 0.7, a duplicate or out-of-range value is named,
// and a project's settings shown in the field read back the same.
TEST(GraphEditor, SearchSettingsReadTheSameUnderAGermanLocale) {
  test::GermanNumericLocale german;
  ASSERT_TRUE(german.active()) << "no German locale: install Debian's locales package";
  QWidget host;
  auto* form = new QFormLayout(&host);
  SearchSettingsEdit edit(form, &host);
  EXPECT_EQ(edit.mode(), kDefaultSearchMode);
  SearchSettings s;
  QString error;
  edit.setText(QStringLiteral("margin=0.7  start_after_s=0.6"));
  ASSERT_TRUE(edit.settings(&s, &error)) << error.toStdString();
  EXPECT_DOUBLE_EQ(s.match.margin, 0.7);
  EXPECT_DOUBLE_EQ(s.match.start_after_s, 0.6);
  edit.setText(QStringLiteral("margin=0.7 margin=0.8"));
  EXPECT_FALSE(edit.settings(&s, &error));
  EXPECT_TRUE(error.contains(QStringLiteral("given twice"))) << error.toStdString();
  edit.setText(QStringLiteral("window_s=100000"));
  EXPECT_FALSE(edit.settings(&s, &error));
  EXPECT_TRUE(error.contains(QStringLiteral("(0, 5]"))) << error.toStdString();
  SearchSettings stored = parse_search_settings(SearchMode::match, {"evidence=2.5", "tempi=0.9,1.1"});
  edit.set_settings(stored);
  EXPECT_EQ(edit.text(), QStringLiteral("evidence=2.5 tempi=0.9,1.1"));
  ASSERT_TRUE(edit.settings(&s, &error)) << error.toStdString();
  EXPECT_TRUE(s == stored);
  EXPECT_TRUE(edit.toolTip().contains(QStringLiteral("margin")));
}

}  // namespace
}  // namespace mg::editor
