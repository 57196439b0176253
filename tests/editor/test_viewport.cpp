// Rendering tests of the 3-D viewport under Xvfb + Mesa: the frame shows the skeleton where the
// camera projects its joints, matches a reviewed baseline image, and playback moves it.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QImage>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>

#include "editor/main_window.h"
#include "editor/viewport/gl_setup.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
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
  const QColor bg = QColor::fromRgbF(static_cast<float>(TakeScene::kBackground[0]), static_cast<float>(TakeScene::kBackground[1]),
                                     static_cast<float>(TakeScene::kBackground[2]));
  // Any pixel within 2 px of the projected point: the joint sphere covers it.
  for (int dy = -2; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx) {
      const int x = static_cast<int>(std::lround(p.x())) + dx, y = static_cast<int>(std::lround(p.y())) + dy;
      if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) continue;
      const QColor c = img.pixelColor(x, y);
      if (std::abs(c.red() - bg.red()) + std::abs(c.green() - bg.green()) + std::abs(c.blue() - bg.blue()) > 60) return true;
    }
  return false;
}

/// Compares with tests/editor/baselines/NAME.png. On a mismatch or a missing baseline the actual
/// image is written to build/.../actual/NAME.png for review (and copying, once reviewed).
void expect_matches_baseline(const QImage& actual, const QString& name) {
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  const QString actual_path = QStringLiteral(MG_ACTUAL_DIR "/") + name + QStringLiteral(".png");
  const QString baseline_path = QStringLiteral(MG_BASELINE_DIR "/") + name + QStringLiteral(".png");
  const QImage base = QImage(baseline_path).convertToFormat(QImage::Format_RGB32);
  if (base.isNull()) {
    actual.save(actual_path);
    FAIL() << "no baseline " << baseline_path.toStdString() << "; wrote " << actual_path.toStdString() << " for review";
  }
  ASSERT_EQ(base.size(), actual.size());
  double sum = 0;
  int far = 0;
  for (int y = 0; y < base.height(); ++y)
    for (int x = 0; x < base.width(); ++x) {
      const QRgb a = actual.pixel(x, y), b = base.pixel(x, y);
      const int d = std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) + std::abs(qBlue(a) - qBlue(b));
      sum += d;
      far += d > 60 ? 1 : 0;
    }
  const double pixels = static_cast<double>(base.width()) * base.height();
  const double mean = sum / (3.0 * pixels), far_fraction = far / pixels;
  if (mean > 1.5 || far_fraction > 0.005) actual.save(actual_path);
  EXPECT_LE(mean, 1.5) << "mean channel difference to " << baseline_path.toStdString() << "; actual in " << actual_path.toStdString();
  EXPECT_LE(far_fraction, 0.005) << "fraction of pixels far from the baseline; actual in " << actual_path.toStdString();
}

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

TEST(Viewport, MarkersOfARealC3d) {
  MG_REQUIRE_SHARED_DATA();
  const Loaded l = load_and_render(QString::fromStdString(test::data_file("hdm05/HDM_dg_06-03_03_120.c3d").string()), 100);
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
  EXPECT_EQ(failed.takeFirst().at(0).toString().toStdString(), "/nonexistent/take.bvh: file not found or not a regular file");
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

}  // namespace
}  // namespace mg::editor

int main(int argc, char** argv) {
  mg::editor::prepare_gl_environment();
  QApplication app(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
