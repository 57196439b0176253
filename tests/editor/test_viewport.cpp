// Rendering tests of the 3-D viewport under Xvfb + Mesa: the frame shows the skeleton where the
// camera projects its joints, matches a reviewed baseline image, and playback moves it.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QImage>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>
#include <QTimer>
#include <fstream>

#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <QTreeWidget>
#include <QUndoStack>

#include "core/base/index.h"
#include "core/database/project.h"
#include "core/demo/demo.h"
#include "editor/document/document.h"
#include "editor/main_window.h"
#include "editor/viewport/gl_setup.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/signal_plot.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/support.h"

namespace mg::editor {
namespace {

const QString kFixture = QStringLiteral(MG_FIXTURES_DIR "/t_pose.bvh");

struct Loaded {
  std::unique_ptr<MainWindow> window;
  QImage image;
};

Loaded load_and_render(const QString& path, int frame) {
  Loaded l;
  l.window = std::make_unique<MainWindow>();
  l.window->resize(800, 600);
  l.window->viewport()->setFixedSize(640, 480);
  l.window->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(l.window.get()));
  QSignalSpy loaded(l.window.get(), &MainWindow::take_loaded);
  l.window->open_file(path);
  EXPECT_TRUE(loaded.wait(20000)) << "take did not load: " << path.toStdString();
  l.window->set_frame(frame);
  l.image = l.window->viewport()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  return l;
}

bool differs_from_background(const QImage& img, QPointF p) {
  const QColor bg =
      QColor::fromRgbF(static_cast<float>(TakeScene::kBackground[0]), static_cast<float>(TakeScene::kBackground[1]),
                       static_cast<float>(TakeScene::kBackground[2]));
  // Any pixel within 2 px of the projected point: the joint sphere covers it.
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = static_cast<int>(std::lround(p.x())) + dx, y = static_cast<int>(std::lround(p.y())) + dy;
      if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) continue;
      const QColor c = img.pixelColor(x, y);
      if (std::abs(c.red() - bg.red()) + std::abs(c.green() - bg.green()) + std::abs(c.blue() - bg.blue()) > 60)
        return true;
    }
  return false;
}

using test::expect_matches_baseline;
using test::settled;

void expect_joints_drawn(const Loaded& l) {
  ASSERT_TRUE(l.window->viewport()->gl_ok()) << l.window->viewport()->gl_info().toStdString();
  const auto points = l.window->scene()->visible_points();
  ASSERT_FALSE(points.empty());
  int inside = 0, drawn = 0;
  for (const auto& p : points) {
    const QPointF px = l.window->viewport()->project(p.x(), p.y(), p.z());
    if (px.x() < 0 || px.y() < 0 || px.x() >= l.image.width() || px.y() >= l.image.height()) continue;
    ++inside;
    drawn += differs_from_background(l.image, px) ? 1 : 0;
  }
  EXPECT_EQ(inside, static_cast<int>(points.size())) << "the camera frames the whole figure";
  EXPECT_EQ(drawn, inside) << "every projected joint is drawn";
}

TEST(Viewport, DrawsEveryJointOfTheFixture) {
  const Loaded l = load_and_render(kFixture, 0);
  EXPECT_EQ(l.window->scene()->frames(), 3);
  EXPECT_EQ(l.image.size(), QSize(640, 480));
  expect_joints_drawn(l);
  // The background is there too, away from the figure (top-left corner).
  const QColor corner = l.image.pixelColor(5, 5);
  EXPECT_NEAR(corner.redF(), TakeScene::kBackground[0], 0.02);
  expect_matches_baseline(l.image, QStringLiteral("t_pose_frame0"));
}

TEST(Viewport, OtherFrameMovesTheFigure) {
  const Loaded a = load_and_render(kFixture, 0);
  const QImage first = a.image;
  a.window->set_frame(2);
  const QImage second = a.window->viewport()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  int changed = 0;
  for (int y = 0; y < first.height(); ++y)
    for (int x = 0; x < first.width(); ++x) changed += first.pixel(x, y) != second.pixel(x, y);
  EXPECT_GT(changed, 500) << "arms lowered and leg lifted must change the picture";
  expect_matches_baseline(second, QStringLiteral("t_pose_frame2"));
}

TEST(Viewport, RealCmuTake) {
  MG_REQUIRE_SHARED_DATA();
  const Loaded l = load_and_render(QString::fromStdString(test::data_file("cmu-bvh/131_01.bvh").string()), 200);
  EXPECT_EQ(l.window->scene()->frames(), 994);
  expect_joints_drawn(l);
  expect_matches_baseline(l.image, QStringLiteral("cmu_131_01_frame200"));
}

// The live mode's path: one pose at a time. The figure drawn is the pose given; a new pose of
// the same skeleton moves the joints without rebuilding the actors or moving the camera, and
// the frame rendered matches the same frame of the take shown whole.
TEST(Viewport, APoseAtATimeMovesTheFigureWithoutRebuildingIt) {
  MG_REQUIRE_SHARED_DATA();
  Loaded l = load_and_render(QString::fromStdString(test::data_file("cmu-bvh/131_01.bvh").string()), 200);
  const Take& take = *l.window->take();
  TakeScene& scene = *l.window->scene();
  vtkRenderer* renderer = l.window->viewport()->renderer();
  vtkNew<vtkCamera> whole_camera;  // framing the whole take
  whole_camera->DeepCopy(renderer->GetActiveCamera());
  scene.set_pose(*take.skeleton, forward_kinematics(*take.skeleton, *take.motion, 100));
  EXPECT_EQ(scene.frames(), 1);
  const int actors = renderer->GetActors()->GetNumberOfItems();
  double camera[3];
  renderer->GetActiveCamera()->GetPosition(camera);
  for (int f : {200, 600}) {
    const WorldPose pose = forward_kinematics(*take.skeleton, *take.motion, f);
    scene.set_pose(*take.skeleton, pose);
    const auto drawn = scene.visible_points();
    ASSERT_EQ(drawn.size(), pose.positions.size());
    for (std::size_t j = 0; j < drawn.size(); ++j)  // VTK keeps points in float
      EXPECT_LT((drawn[j] - pose.positions[j]).norm(), 1e-6) << f << " " << j;
    EXPECT_EQ(renderer->GetActors()->GetNumberOfItems(), actors) << "nothing rebuilt";
    double now[3];
    renderer->GetActiveCamera()->GetPosition(now);
    EXPECT_EQ(Eigen::Vector3d(now[0], now[1], now[2]), Eigen::Vector3d(camera[0], camera[1], camera[2]));
  }
  // A pose that does not fit the skeleton is ignored.
  WorldPose short_pose = forward_kinematics(*take.skeleton, *take.motion, 10);
  short_pose.positions.pop_back();
  scene.set_pose(*take.skeleton, short_pose);
  EXPECT_LT((scene.visible_points()[5] - forward_kinematics(*take.skeleton, *take.motion, 600).positions[5]).norm(),
            1e-6);
  // Frame 200 as a pose, with the camera of the whole take: the same picture as before.
  scene.set_pose(*take.skeleton, forward_kinematics(*take.skeleton, *take.motion, 200));
  renderer->GetActiveCamera()->DeepCopy(whole_camera);
  l.window->viewport()->update();
  const QImage posed = l.window->viewport()->grabFramebuffer();
  expect_matches_baseline(posed, QStringLiteral("cmu_131_01_frame200"));
}

TEST(Viewport, MarkersOfARealC3d) {
  MG_REQUIRE_SHARED_DATA();
  const Loaded l =
      load_and_render(QString::fromStdString(test::data_file("hdm05/HDM_dg_06-03_03_120.c3d").string()), 100);
  EXPECT_EQ(l.window->scene()->frames(), 202);
  expect_joints_drawn(l);
}

TEST(MainWindow, PlaybackAdvancesAndTheSliderFollows) {
  MG_REQUIRE_SHARED_DATA();
  Loaded l = load_and_render(QString::fromStdString(test::data_file("cmu-bvh/131_02.bvh").string()), 0);
  l.window->set_playing(true);
  QTest::qWait(400);
  l.window->set_playing(false);
  const int f = l.window->scene()->frame();
  // 120 Hz for 0.4 s: about 48 frames; a loaded CI machine may render fewer ticks, never none.
  EXPECT_GT(f, 5);
  EXPECT_LT(f, 120);
  EXPECT_EQ(l.window->frame_slider()->value(), f);
  l.window->frame_slider()->setValue(500);
  EXPECT_EQ(l.window->scene()->frame(), 500);
}

TEST(MainWindow, UnreadableFileReportsTheReadersError) {
  MainWindow w;
  QSignalSpy failed(&w, &MainWindow::load_failed);
  w.open_file(QStringLiteral("/nonexistent/take.bvh"));
  ASSERT_TRUE(failed.wait(10000));
  EXPECT_EQ(failed.takeFirst().at(0).toString().toStdString(),
            "/nonexistent/take.bvh: file not found or not a regular file");
  EXPECT_EQ(w.take(), nullptr);
}

TEST(MainWindow, AFailedLoadKeepsTheTakeAlreadyOpen) {
  Loaded l = load_and_render(kFixture, 1);
  QSignalSpy failed(l.window.get(), &MainWindow::load_failed);
  l.window->open_file(QStringLiteral("/nonexistent/other.c3d"));
  ASSERT_TRUE(failed.wait(10000));
  ASSERT_NE(l.window->take(), nullptr);
  EXPECT_EQ(l.window->take()->frames(), 3);
  EXPECT_EQ(l.window->scene()->frames(), 3);
}

// A synchronised project around the built-in demo, written once for the project tests.
QString demo_project() {
  static const QString path = [] {
    const auto dir = test::scratch_dir("editor_demo_project");
    demo::DemoOptions o;
    o.repetitions = 2;
    Project p = project_from_manifest(demo::write_demo(dir, o));
    for (auto& t : p.takes)
      for (auto& s : t.sensors) s.sync = {SensorSync::Source::automatic, 0.05, 1.0, 0.6};
    save_project(p, dir / "demo.mgproj");
    return QString::fromStdString((dir / "demo.mgproj").string());
  }();
  return path;
}

TEST(Document, UndoingEveryEditRestoresTheSavedStateAndRedoTheEdited) {
  Document doc;
  QString error;
  ASSERT_TRUE(doc.open(demo_project(), &error)) << error.toStdString();
  const std::string start = doc.serialised();
  doc.set_sync_offset(0, 0, 0.10);
  doc.set_sync_offset(0, 0, 0.12);  // a drag: merges with the previous step
  doc.set_sync_offset(0, 0, 0.13);
  doc.set_sync_offset(1, 1, -0.20);
  doc.set_sync_offset(2, 0, 0.30);
  doc.set_sync_offset(2, 0, 0.31);
  EXPECT_EQ(doc.undo_stack()->count(), 3);
  const std::string end = doc.serialised();
  EXPECT_NE(end, start);
  EXPECT_EQ(doc.project().takes[0].sensors[0].sync.source, SensorSync::Source::manual);
  while (doc.undo_stack()->canUndo()) doc.undo_stack()->undo();
  EXPECT_EQ(doc.serialised(), start);
  while (doc.undo_stack()->canRedo()) doc.undo_stack()->redo();
  EXPECT_EQ(doc.serialised(), end);
  // Saved and reopened, the edits are there.
  ASSERT_TRUE(doc.save(&error)) << error.toStdString();
  Document again;
  ASSERT_TRUE(again.open(demo_project(), &error));
  EXPECT_EQ(again.serialised(), end);
  EXPECT_DOUBLE_EQ(again.project().takes[2].sensors[0].sync.offset_s, 0.31);
}

TEST(Document, ACorruptProjectLeavesTheOpenOneAlone) {
  Document doc;
  QString error;
  ASSERT_TRUE(doc.open(demo_project(), &error));
  const std::string before = doc.serialised();
  const auto bad = test::scratch_dir("editor_bad_project") / "bad.mgproj";
  { std::ofstream(bad) << "{\"format_version\": 1, \"takes\": ["; }
  EXPECT_FALSE(doc.open(QString::fromStdString(bad.string()), &error));
  EXPECT_NE(error.toStdString().find("bad.mgproj:byte"), std::string::npos) << error.toStdString();
  EXPECT_EQ(doc.serialised(), before);
}

TEST(MainWindow, ProjectBrowserAndDraggingTheSignalChangesTheOffsetUndoably) {
  MainWindow w;
  w.resize(1100, 700);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QSignalSpy opened(&w, &MainWindow::project_opened);
  w.open_file(demo_project());
  ASSERT_EQ(opened.count(), 1);
  EXPECT_EQ(w.take_browser()->topLevelItemCount(), 12);
  EXPECT_EQ(w.take_browser()->topLevelItem(5)->childCount(), 2);
  w.select(5, 1);  // tennis serve, right forearm
  ASSERT_TRUE(settled(w));
  ASSERT_NE(w.take(), nullptr);
  EXPECT_EQ(w.take()->name, "demo_tennis_serve");
  SignalPlot* plot = w.signal_plot();
  const double before = w.document()->project().takes[5].sensors[1].sync.offset_s;
  EXPECT_DOUBLE_EQ(plot->offset(), before);
  const QPoint a(plot->width() / 2, plot->height() / 2), b = a + QPoint(60, 0);
  QTest::mousePress(plot, Qt::LeftButton, Qt::NoModifier, a);
  QTest::mouseMove(plot, a + QPoint(30, 0));
  QTest::mouseMove(plot, b);
  QTest::mouseRelease(plot, Qt::LeftButton, Qt::NoModifier, b);
  const double after = w.document()->project().takes[5].sensors[1].sync.offset_s;
  EXPECT_NEAR(after - before, 60 * plot->seconds_per_pixel(), 1e-9);
  EXPECT_EQ(w.document()->project().takes[5].sensors[1].sync.source, SensorSync::Source::manual);
  EXPECT_EQ(w.document()->undo_stack()->count(), 1) << "one drag is one undo step";
  EXPECT_NE(w.take_browser()->topLevelItem(5)->child(1)->text(1).indexOf(QStringLiteral("manual")), -1);
  w.document()->undo_stack()->undo();
  EXPECT_DOUBLE_EQ(w.document()->project().takes[5].sensors[1].sync.offset_s, before);
  EXPECT_DOUBLE_EQ(plot->offset(), before);
  EXPECT_EQ(w.document()->project().takes[5].sensors[1].sync.source, SensorSync::Source::automatic);
}

// A project take is imported on a worker: select() returns at once with the take not yet
// shown (it arrives through the event loop), and a take whose file has gone since the project
// was saved is reported by name while the take on screen stays.
TEST(MainWindow, ProjectTakesAreImportedOnAWorkerAndAFailedOneKeepsWhatIsShown) {
  const auto dir = test::scratch_dir("editor_async_takes");
  demo::DemoOptions o;
  o.repetitions = 1;
  Project p = project_from_manifest(demo::write_demo(dir, o));
  save_project(p, dir / "demo.mgproj");
  MainWindow w;
  w.set_error_dialogs(false);
  w.resize(1100, 700);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  QSignalSpy loaded(&w, &MainWindow::take_loaded);
  w.open_file(QString::fromStdString((dir / "demo.mgproj").string()));
  EXPECT_TRUE(w.loading()) << "take 0 is imported in the background, not by open_file";
  EXPECT_EQ(w.take(), nullptr);
  ASSERT_TRUE(settled(w));
  ASSERT_NE(w.take(), nullptr);
  EXPECT_EQ(w.take()->name, p.takes[0].name);
  EXPECT_EQ(loaded.count(), 1);
  // Shown once imported: selecting it again is immediate.
  w.select(0, 0);
  EXPECT_FALSE(w.loading());
  // The file of take 3 disappears: its import fails with the file's name, take 0 stays.
  std::filesystem::remove(p.takes[3].motion);
  QSignalSpy failed(&w, &MainWindow::load_failed);
  w.select(3, 0);
  ASSERT_TRUE(failed.wait(20000));
  EXPECT_FALSE(w.loading());
  EXPECT_TRUE(failed.front().front().toString().contains(QString::fromStdString(p.takes[3].motion.filename().string())))
      << failed.front().front().toString().toStdString();
  ASSERT_NE(w.take(), nullptr);
  EXPECT_EQ(w.take()->name, p.takes[0].name);
  // A later selection overtakes an earlier one still importing: only the last is shown.
  w.select(1, 0);
  w.select(2, 0);
  ASSERT_TRUE(settled(w));
  EXPECT_EQ(w.take()->name, p.takes[2].name);
  for (int k = 0; k < 20 && w.document()->take_loading(1); ++k) QTest::qWait(50);
  QCoreApplication::processEvents();
  EXPECT_EQ(w.take()->name, p.takes[2].name) << "take 1 arriving late does not replace take 2";
}

TEST(MainWindow, SensorsAreDrawnOnTheirSegmentsWithTheForceArrow) {
  MainWindow w;
  w.resize(1100, 700);
  w.viewport()->setFixedSize(640, 480);
  w.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w));
  w.open_file(demo_project());
  w.select(9, 0);  // default pose, arms down: still, so each sensor reads about 1 g up
  ASSERT_TRUE(settled(w));
  ASSERT_EQ(w.take()->name, "demo_default_arms_down");
  w.set_frame(120);
  const auto arrows = w.scene()->sensor_arrows();
  ASSERT_EQ(arrows.size(), 2u);
  for (const auto& [from, to] : arrows) {
    const Eigen::Vector3d g = (to - from) / 0.1;  // 0.1 m per g
    EXPECT_NEAR(g.norm(), 1.0, 0.08);
    EXPECT_GT(g.normalized().y(), 0.95) << g.transpose();
  }
  // The arrows are on the forearms: their start is the forearm joint.
  const int forearm = w.take()->skeleton->find("left_forearm");
  const auto pose = forward_kinematics(*w.take()->skeleton, *w.take()->motion, 120);
  EXPECT_LT((arrows[0].first - pose.positions[ix(forearm)]).norm(), 1e-9);
  // And they are drawn: the pixel just below each arrow's tip is not background.
  const QImage img = w.viewport()->grabFramebuffer().convertToFormat(QImage::Format_RGB32);
  for (const auto& [from, to] : arrows) {
    const Eigen::Vector3d inside = from + 0.8 * (to - from);
    EXPECT_TRUE(differs_from_background(img, w.viewport()->project(inside.x(), inside.y(), inside.z())));
  }
  // A moving take: the tennis serve's right-forearm arrow changes with the frame.
  w.select(5, 1);
  ASSERT_TRUE(settled(w));
  w.set_frame(60);
  const auto a = w.scene()->sensor_arrows().at(1);
  w.set_frame(130);
  const auto b = w.scene()->sensor_arrows().at(1);
  EXPECT_GT(((a.second - a.first) - (b.second - b.first)).norm(), 0.02);
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  w.viewport()->grabFramebuffer().save(QStringLiteral(MG_ACTUAL_DIR "/sensors_tennis_serve.png"));
}

}  // namespace
}  // namespace mg::editor

int main(int argc, char** argv) {
  mg::editor::prepare_gl_environment();
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
