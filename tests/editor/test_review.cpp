// The transition inspector under Xvfb on the demo performer: every transition of the graph is
// listed and measured on a worker; selecting one plays, looping in the viewport, exactly what a
// Synthesizer makes of its frames (poses to 1e-6), with the source, blend and destination on the
// label track; accepting and rejecting (which removes the transition, "rejected by review") are
// one undo step each, and the saved project and graph come back byte for byte on undo and redo
// and reopen the same.
#include <gtest/gtest.h>

#include <QComboBox>
#include <QFileInfo>
#include <QProcess>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableView>
#include <QTest>
#include <QUndoStack>
#include <QUrl>

#include <fmt/format.h>

#include "core/database/project.h"
#include "core/demo/demo.h"
#include "core/graph/graph_file.h"
#include "core/runtime/synthesizer.h"
#include "editor/controllers/graph_controller.h"
#include "editor/controllers/review_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/measure_job.h"
#include "editor/main_window.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/build_dialog.h"
#include "editor/views/graph_panel.h"
#include "editor/views/graph_view.h"
#include "editor/views/label_track.h"
#include "editor/views/transition_inspector.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/support.h"

namespace mg::editor {
namespace {

// The demo performer (two repetitions) as a project in `dir`, opened in `w`.
void open_demo(MainWindow& w, const std::filesystem::path& dir) {
  demo::DemoOptions o;
  o.repetitions = 2;
  Project p = project_from_manifest(demo::write_demo(dir, o));
  save_project(p, dir / "demo.mgproj");
  w.set_error_dialogs(false);
  w.set_unsaved_prompt([](const QString&) { return QMessageBox::Discard; });
  w.resize(1300, 860);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  w.open_file(QString::fromStdString((dir / "demo.mgproj").string()));
}

// Builds the open project's graph and waits until every transition is measured.
void build_and_measure(MainWindow& w) {
  QSignalSpy measured(w.review_controller(), &ReviewController::measured);
  BuildDialog* dlg = w.open_build_dialog();
  ASSERT_NE(dlg, nullptr);
  QSignalSpy built(dlg->job(), &BuildGraphJob::finished);
  dlg->start();
  ASSERT_TRUE(built.wait(120000));
  ASSERT_TRUE(measured.wait(120000));
}

// The Transitions table sorts in its model (one sort of row numbers): every column orders the
// rows as the header says, in both directions, and the row selected stays selected.
TEST(Review, TheTransitionTableSortsEveryColumnAndKeepsTheSelection) {
  const auto dir = test::scratch_dir("review_sort");
  MainWindow w;
  ASSERT_NO_FATAL_FAILURE(open_demo(w, dir));
  ASSERT_NO_FATAL_FAILURE(build_and_measure(w));
  TransitionInspector* inspector = w.review_controller()->inspector();
  TransitionTableModel* model = inspector->model();
  QTableView* table = inspector->table();
  const auto g = w.document()->graph();
  ASSERT_GT(model->rowCount(), 100);
  // A transition in the middle of the distance order, selected.
  const int chosen =
      table->model()->index(table->model()->rowCount() / 2, 0).data(TransitionTableModel::kEdgeRole).toInt();
  ASSERT_TRUE(inspector->select_edge(chosen));
  const auto shown = [&](int row, int column) {
    const QModelIndex i = table->model()->index(row, column);
    double x = 0;
    const int edge = i.data(TransitionTableModel::kEdgeRole).toInt();
    const bool numeric = model->sort_number(model->row_of(edge), column, &x);
    return std::pair<double, QString>{numeric ? x : 0.0, numeric ? QString() : i.data(Qt::DisplayRole).toString()};
  };
  for (int column : {TransitionTableModel::kDistance, TransitionTableModel::kTurn, TransitionTableModel::kSkate,
                     TransitionTableModel::kSource, TransitionTableModel::kStatus}) {
    for (const Qt::SortOrder order : {Qt::AscendingOrder, Qt::DescendingOrder}) {
      table->sortByColumn(column, order);
      const int rows = table->model()->rowCount();
      ASSERT_EQ(rows, model->rowCount());
      for (int r = 1; r < rows; ++r) {
        const auto a = shown(r - 1, column), b = shown(r, column);
        const bool in_order = order == Qt::AscendingOrder ? !(b < a) : !(a < b);
        ASSERT_TRUE(in_order) << "column " << column << " row " << r;
      }
      EXPECT_EQ(inspector->selected_edge(), chosen) << "column " << column;
      EXPECT_EQ(model->edge_at(model->row_of(chosen)), chosen);
    }
  }
  // Sorted by distance: the smallest first, as the graph says.
  table->sortByColumn(TransitionTableModel::kDistance, Qt::AscendingOrder);
  double least = 1e300;
  for (const auto& e : g->edges)
    if (e.kind == EdgeKind::transition) least = std::min(least, e.distance);
  EXPECT_EQ(g->edge(table->model()->index(0, 0).data(TransitionTableModel::kEdgeRole).toInt()).distance, least);
}

TEST(Review, TheInspectorPlaysEachTransitionAsTheSynthesizerDoesAndMarksUndo) {
  const auto dir = test::scratch_dir("review_inspector");
  MainWindow w;
  ASSERT_NO_FATAL_FAILURE(open_demo(w, dir));
  ASSERT_NO_FATAL_FAILURE(build_and_measure(w));
  ReviewController* rc = w.review_controller();
  Document* doc = w.document();
  const auto g = doc->graph();
  ASSERT_NE(g, nullptr);

  // Every transition is a row, each measured.
  TransitionInspector* inspector = rc->inspector();
  TransitionTableModel* model = inspector->model();
  int transitions = 0, kept = 0, chosen = -1;
  for (std::size_t e = 0; e < g->edges.size(); ++e) {
    if (g->edges[e].kind != EdgeKind::transition) continue;
    ++transitions;
    if (!g->edges[e].alive()) continue;
    ++kept;
    if (chosen < 0 && !g->edges[e].ring && g->node(g->edges[e].from).take != g->node(g->edges[e].to).take)
      chosen = static_cast<int>(e);
  }
  ASSERT_EQ(model->rowCount(), transitions);
  for (int r = 0; r < model->rowCount(); ++r) ASSERT_TRUE(model->measured(r)) << r;
  ASSERT_GE(chosen, 0);
  EXPECT_EQ(inspector->progress_text(), QStringLiteral("0 of %1 transitions reviewed, 0 rejected").arg(kept));

  // Selected: played in the viewport, looping at the inspector's speed.
  ASSERT_TRUE(inspector->select_edge(chosen));
  const auto played = rc->played();
  ASSERT_NE(played, nullptr);
  EXPECT_TRUE(w.showing_transition());
  EXPECT_TRUE(w.playing());
  EXPECT_DOUBLE_EQ(w.play_speed(), 0.5);
  EXPECT_EQ(w.scene()->frames(), played->motion.frames);
  const GraphEdge& e = g->edge(chosen);
  EXPECT_EQ(played->frames[ix(played->jump - 1)], g->node(e.from).frame - 1) << "the source clip up to the cut";
  EXPECT_EQ(played->frames[ix(played->jump)], g->node(e.to).frame) << "then the destination from its cut";
  EXPECT_GE(played->blend, 1);
  // The same frames pushed into a Synthesizer of our own give the same poses.
  Synthesizer synth(*doc->built().database);
  for (std::size_t i = 0; i < played->frames.size(); ++i) {
    synth.push(played->frames[i]);
    for (int j = 0; j < played->motion.joints; ++j) {
      ASSERT_LT(synth.pose().rotation(0, j).angularDistance(played->motion.rotation(static_cast<int>(i), j)), 1e-6);
      ASSERT_LT((synth.pose().translation(0, j) - played->motion.translation(static_cast<int>(i), j)).norm(), 1e-6);
    }
  }
  // The two windows D compared, as ghosts: the source's first frame (the cut) in the source
  // take's space, the destination's aligned onto it; the avatar plays the source's lead-in in
  // that same space (joint by joint at the last frame before the cut), so the ghosts stand
  // where the blend happens.
  ASSERT_TRUE(w.scene()->has_ghosts());
  const Database& db = *doc->built().database;
  ASSERT_EQ(w.scene()->ghost(0).size(), static_cast<std::size_t>(db.point_count()));
  for (int p = 0; p < db.point_count(); ++p) {
    EXPECT_LT((w.scene()->ghost(0)[ix(p)] - db.point(e.source, p).cast<double>()).norm(), 1e-6);
    EXPECT_LT((w.scene()->ghost(1)[ix(p)] - apply_alignment(e.alignment, db.point(e.target, p).cast<double>())).norm(),
              1e-6);
  }
  w.set_playing(false);
  w.set_frame(played->jump - 1);
  const auto avatar = w.scene()->visible_points();
  const Skeleton& skeleton = *rc->skeleton();
  for (int p = 0; p < db.point_count(); ++p) {
    int j = 0;
    while (j < skeleton.size() && skeleton.joints[ix(j)].name != db.points[ix(p)]) ++j;
    ASSERT_LT(j, skeleton.size()) << db.points[ix(p)];
    EXPECT_LT((avatar[ix(j)] - db.point(played->frames[ix(played->jump - 1)], p).cast<double>()).norm(), 0.01)
        << db.points[ix(p)];
  }
  w.set_playing(true);
  const auto& labels = w.label_track()->labels();
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[1].name, "blend");
  EXPECT_EQ(labels[1].begin, played->jump);
  EXPECT_EQ(labels[1].end, played->jump + played->blend);
  EXPECT_FALSE(w.label_track()->editable());
  inspector->speed_box()->setCurrentIndex(0);
  EXPECT_DOUBLE_EQ(w.play_speed(), 0.25);

  QString error;
  ASSERT_TRUE(doc->save(&error)) << error.toStdString();
  const std::string project0 = test::file_text(dir / "demo.mgproj"), graph0 = doc->serialised_graph();

  // Accepted: one step, and the selection moves on.
  ASSERT_TRUE(rc->accept(chosen));
  ASSERT_NE(doc->review_of(chosen), nullptr);
  EXPECT_EQ(doc->review_of(chosen)->mark, TransitionReview::Mark::accepted);
  EXPECT_NE(inspector->selected_edge(), chosen);
  EXPECT_EQ(inspector->progress_text(), QStringLiteral("1 of %1 transitions reviewed, 0 rejected").arg(kept));
  doc->undo_stack()->undo();
  EXPECT_EQ(doc->review_of(chosen), nullptr);

  // Rejected with a note: removed from the graph by review, in one step.
  ASSERT_TRUE(rc->set_note(chosen, QStringLiteral("the feet slide")));
  ASSERT_TRUE(rc->reject(chosen));
  EXPECT_EQ(doc->graph()->edge(chosen).removed, Removal::rejected);
  EXPECT_EQ(doc->review_of(chosen)->mark, TransitionReview::Mark::rejected);
  EXPECT_EQ(doc->review_of(chosen)->note, "the feet slide");
  EXPECT_EQ(model->data(model->index(model->row_of(chosen), TransitionTableModel::kStatus), Qt::DisplayRole).toString(),
            QStringLiteral("rejected by review"));
  EXPECT_EQ(inspector->progress_text(), QStringLiteral("1 of %1 transitions reviewed, 1 rejected").arg(kept));
  ASSERT_TRUE(doc->save(&error));
  const std::string project1 = test::file_text(dir / "demo.mgproj"), graph1 = doc->serialised_graph();
  EXPECT_TRUE(graph_to_json(load_graph(doc->graph_path())) == graph1) << "the saved graph is the one shown";

  doc->undo_stack()->undo();  // the rejection: the transition is back, the note-only accept stays
  EXPECT_TRUE(doc->graph()->edge(chosen).alive());
  EXPECT_EQ(doc->review_of(chosen)->mark, TransitionReview::Mark::accepted);
  doc->undo_stack()->undo();  // the note
  ASSERT_TRUE(doc->save(&error));
  EXPECT_EQ(test::file_text(dir / "demo.mgproj"), project0) << "undone: byte for byte";
  EXPECT_EQ(doc->serialised_graph(), graph0);
  doc->undo_stack()->redo();
  doc->undo_stack()->redo();
  ASSERT_TRUE(doc->save(&error));
  EXPECT_EQ(test::file_text(dir / "demo.mgproj"), project1) << "redone: byte for byte";
  EXPECT_EQ(doc->serialised_graph(), graph1);

  // Reopened: the marks and the rejected transition are there.
  Document reopened;
  ASSERT_TRUE(reopened.open(QString::fromStdString((dir / "demo.mgproj").string()), &error)) << error.toStdString();
  ASSERT_TRUE(test::graph_read(reopened));
  EXPECT_EQ(reopened.serialised(), doc->serialised());
  EXPECT_EQ(reopened.serialised_graph(), graph1);
  ASSERT_NE(reopened.review_of(chosen), nullptr);
  EXPECT_EQ(reopened.review_of(chosen)->note, "the feet slide");
}

// Runs Debian's Chromium headless on `url` with `args`; its standard output.
QString chromium(const QStringList& args, const QString& url, const QString& profile) {
  QProcess p;
  QStringList all{QStringLiteral("--headless"),
                  QStringLiteral("--no-sandbox"),
                  QStringLiteral("--disable-gpu"),
                  QStringLiteral("--disable-quic"),
                  QStringLiteral("--no-first-run"),
                  QStringLiteral("--disable-background-networking"),
                  QStringLiteral("--disable-component-update"),
                  QStringLiteral("--disable-sync"),
                  QStringLiteral("--user-data-dir=") + profile,
                  QStringLiteral("--virtual-time-budget=5000")};
  all << args << url;
  p.start(QStringLiteral("/usr/bin/chromium"), all);
  EXPECT_TRUE(p.waitForFinished(120000)) << "chromium did not finish";
  return QString::fromUtf8(p.readAllStandardOutput());
}

// File > Export review on the demo performer once measured: the graph view colours by a measure
// then, the report is written with the table beside it (never over the project), opens in a
// headless Chromium whose script finds every strip of stills loaded, and a screenshot of the
// page shows each strip (a band of the viewport's background colour per strip).
TEST(Review, TheReviewReportOpensInChromiumAndShowsEveryStrip) {
  if (!QFileInfo::exists(QStringLiteral("/usr/bin/chromium"))) {
    if (qEnvironmentVariable("CI") == QStringLiteral("true"))
      FAIL() << "CI installs chromium (packaging/debian-packages.txt)";
    GTEST_SKIP() << "no /usr/bin/chromium (packaging/install-deps.sh installs it)";
  }
  const auto dir = test::scratch_dir("review_report");
  MainWindow w;
  ASSERT_NO_FATAL_FAILURE(open_demo(w, dir));
  QString error;
  EXPECT_FALSE(w.export_review(QString::fromStdString((dir / "early.html").string()), &error)) << "no graph yet";
  EXPECT_FALSE(w.export_review_action()->isEnabled());
  ASSERT_NO_FATAL_FAILURE(build_and_measure(w));
  ReviewController* rc = w.review_controller();
  EXPECT_TRUE(w.export_review_action()->isEnabled());

  // The graph view colours by foot skate now that it is measured.
  GraphPanel* panel = w.graph_controller()->graph_panel();
  panel->set_colouring(GraphPanel::Colouring::foot_skate);
  EXPECT_EQ(panel->view()->colour_caption(), QStringLiteral("foot skate (cm)"));
  EXPECT_GT(panel->view()->colour_hi(), panel->view()->colour_lo());

  const auto g = w.document()->graph();
  int transitions = 0, first = -1;
  for (std::size_t e = 0; e < g->edges.size(); ++e)
    if (g->edges[e].kind == EdgeKind::transition) {
      ++transitions;
      if (first < 0 && g->edges[e].alive()) first = static_cast<int>(e);
    }
  ASSERT_TRUE(rc->accept(first));
  ASSERT_TRUE(w.document()->save(&error)) << error.toStdString();
  const std::string project = test::file_text(dir / "demo.mgproj");

  // Never over the project (nor anything it reads).
  EXPECT_FALSE(w.export_review(QString::fromStdString((dir / "demo.mgproj").string()), &error));
  EXPECT_NE(error.indexOf(QStringLiteral("input")), -1) << error.toStdString();
  EXPECT_EQ(test::file_text(dir / "demo.mgproj"), project);

  const auto html = dir / "demo.review.html", csv = dir / "demo.review.csv";
  ASSERT_TRUE(w.export_review(QString::fromStdString(html.string()), &error)) << error.toStdString();
  const std::string table = test::file_text(csv);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), transitions + 1);
  EXPECT_NE(table.find(fmt::format("\n{},", first)), std::string::npos);
  const std::string page = test::file_text(html);
  std::size_t strips = 0;
  for (std::size_t at = page.find("<img class=\"strip\""); at != std::string::npos;
       at = page.find("<img class=\"strip\"", at + 1))
    ++strips;
  EXPECT_GE(strips, 8u);
  EXPECT_EQ(page.find("No stills"), std::string::npos) << "every worst transition has its strip";

  // Opened in Chromium: its script finds every strip decoded.
  const QString url = QUrl::fromLocalFile(QString::fromStdString(html.string())).toString();
  const QString profile = QString::fromStdString((dir / "chromium").string());
  const QString dom = chromium({QStringLiteral("--dump-dom")}, url, profile);
  EXPECT_NE(dom.indexOf(QStringLiteral("data-shown=\"%1\" data-total=\"%1\"").arg(strips)), -1)
      << dom.right(600).toStdString();
  // A screenshot of the whole page: a band of the stills' background per strip shown.
  const QString shot = QString::fromStdString((dir / "report.png").string());
  chromium({QStringLiteral("--screenshot=") + shot, QStringLiteral("--window-size=1200,%1").arg(400 + 330 * strips),
            QStringLiteral("--hide-scrollbars")},
           url, profile);
  const QImage image(shot);
  ASSERT_FALSE(image.isNull()) << shot.toStdString();
  const QColor bg =
      QColor::fromRgbF(static_cast<float>(TakeScene::kBackground[0]), static_cast<float>(TakeScene::kBackground[1]),
                       static_cast<float>(TakeScene::kBackground[2]));
  std::size_t bands = 0;
  bool in_band = false;
  for (int y = 0; y < image.height(); ++y) {
    int run = 0, best = 0;
    for (int x = 0; x < image.width(); ++x) {
      const QColor c = image.pixelColor(x, y);
      run = std::abs(c.red() - bg.red()) + std::abs(c.green() - bg.green()) + std::abs(c.blue() - bg.blue()) < 12
                ? run + 1
                : 0;
      best = std::max(best, run);
    }
    const bool row = best >= 60;
    bands += row && !in_band;
    in_band = row;
  }
  EXPECT_EQ(bands, strips) << "a band of stills per strip in " << shot.toStdString();
  image.save(QStringLiteral(MG_ACTUAL_DIR "/review_report.png"));  // for a look
}

}  // namespace
}  // namespace mg::editor
