// The Live dock under Xvfb, with no controller attached: captures of the demo performer's two
// forearm sensors (one of its takes turned into Wii Remote reports) replayed through the dock
// on the wall clock, as if live. The avatar's pixels move, the labels shown over time are those
// of `mgtool live` on the same captures, the GUI thread keeps turning (its longest gaps are
// reported), and scripted fake controllers get their sites from the table, are unplugged and
// replugged during live mode and carry on at their site.
#include <gtest/gtest.h>

#include <fstream>

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTest>
#include <QUndoStack>
#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/devices/fake_backend.h"
#include "core/devices/fake_wiimote.h"
#include "core/devices/hid_capture.h"
#include "core/runtime/frame_table.h"
#include "editor/controllers/live_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/live_job.h"
#include "editor/main_window.h"
#include "editor/viewport/gl_setup.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/live_panel.h"
#include "editor/views/live_plot.h"
#include "editor/views/trace_view.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/live_support.h"

namespace mg::editor {
namespace {

using test::run;

struct DemoLive {
  std::filesystem::path dir, project, graph, left, right;
};

// The demo project and graph, and the first `seconds` of its first take's two forearm sensors
// as Wii Remote captures.
DemoLive make_demo_live(const std::string& name, double seconds) {
  DemoLive d;
  d.dir = test::scratch_dir(name);
  d.project = test::demo_project(d.dir);
  d.graph = test::demo_graph(d.dir, d.project.string());
  const auto rows = test::csv_rows(d.dir / "demo" / test::csv_rows(d.dir / "demo" / "manifest.csv")[1][3]);
  std::vector<test::WiiSample> left, right;  // columns: time, left x y z, right x y z
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double t = std::stod(rows[i][0]) - std::stod(rows[1][0]);
    if (t > seconds) break;
    left.push_back({t, std::stod(rows[i][1]), std::stod(rows[i][2]), std::stod(rows[i][3])});
    right.push_back({t, std::stod(rows[i][4]), std::stod(rows[i][5]), std::stod(rows[i][6])});
  }
  d.left = d.dir / "left.txt";
  d.right = d.dir / "right.txt";
  std::ofstream(d.left) << test::wii_capture(left);
  std::ofstream(d.right) << test::wii_capture(right);
  return d;
}

struct Window {
  MainWindow w;
  explicit Window(const std::filesystem::path& project) {
    w.set_error_dialogs(false);
    w.resize(1280, 800);
    w.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&w));
    QSignalSpy ready(w.document(), &Document::database_ready);
    w.open_file(QString::fromStdString(project.string()));
    EXPECT_TRUE(ready.wait(120000)) << "the graph's database";
    w.live_dock()->show();
    w.live_dock()->raise();
  }
  LiveController* live() { return w.live_controller(); }
};

// How many of the dock's controllers are connected now.
int connected(const LiveController* live) {
  int n = 0;
  for (const auto& s : live->devices()) n += s.connected;
  return n;
}

// Gives the dock `backend`, wears `left` and `right` at the demo's two forearm sites and waits
// (at most 10 s) until both are connected.
void wear_two(LiveController* live, std::unique_ptr<FakeBackend> backend, const char* left, const char* right) {
  live->set_backend(std::move(backend));
  live->set_site(QString::fromLatin1(left), QStringLiteral("left_forearm"));
  live->set_site(QString::fromLatin1(right), QStringLiteral("right_forearm"));
  QElapsedTimer clock;
  clock.start();
  while (connected(live) < 2 && clock.elapsed() < 10000) QTest::qWait(20);
}

// The label shown at time t of a list of (label, start, end) spans.
template <typename Spans, typename Get>
std::string label_at(const Spans& spans, double t, Get get) {
  std::string label;
  for (const auto& s : spans)
    if (std::get<1>(get(s)) <= t) label = std::get<0>(get(s));
  return label;
}

TEST(LiveDock, AReplayMovesTheAvatarAndShowsTheLabelsOfMgtoolLive) {
  const DemoLive d = make_demo_live("live_dock_replay", 6.0);
  const test::ToolRun ref = run("live " + d.graph.string() + " --replay " + d.left.string() +
                                "=left_forearm --replay " + d.right.string() + "=right_forearm --json");
  ASSERT_EQ(ref.status, 0) << ref.out;
  const auto reference = nlohmann::json::parse(ref.out);

  Window win(d.project);
  LiveController* live = win.live();
  QString why;
  // Sites that are not the database's are refused, naming them.
  EXPECT_FALSE(live->start_replay({{QString::fromStdString(d.left.string()), QStringLiteral("left_hand")}}, &why));
  EXPECT_TRUE(why.contains(QStringLiteral("left_hand"))) << why.toStdString();
  ASSERT_TRUE(live->start_replay({{QString::fromStdString(d.left.string()), QStringLiteral("left_forearm")},
                                  {QString::fromStdString(d.right.string()), QStringLiteral("right_forearm")}},
                                 &why))
      << why.toStdString();
  EXPECT_TRUE(live->live());
  EXPECT_TRUE(live->panel()->start_button()->text().contains(QStringLiteral("Stop")));

  // While it runs: the GUI thread's gaps (a 5 ms timer), and the viewport at two moments.
  QElapsedTimer clock;
  clock.start();
  std::vector<double> gaps;
  qint64 last = clock.elapsed();
  QTimer probe;
  QObject::connect(&probe, &QTimer::timeout, [&]() {
    const qint64 now = clock.elapsed();
    gaps.push_back(static_cast<double>(now - last));
    last = now;
  });
  probe.start(5);
  QImage early, later;
  int paints = 0;
  QObject::connect(live, &LiveController::pose_changed, [&]() { ++paints; });
  while (live->live() && clock.elapsed() < 60000) {
    QTest::qWait(10);
    if (early.isNull() && win.w.showing_live() && live->frames() > 30) early = win.w.viewport()->grabFramebuffer();
    if (later.isNull() && live->frames() > 200) later = win.w.viewport()->grabFramebuffer();
  }
  probe.stop();
  ASSERT_FALSE(live->live()) << "the replay ends with its captures";
  EXPECT_TRUE(live->panel()->status_text().contains(QStringLiteral("Replay ended")))
      << live->panel()->status_text().toStdString();
  EXPECT_FALSE(live->panel()->start_button()->text().contains(QStringLiteral("Stop")));

  // The avatar moved: the two frames differ on many pixels.
  ASSERT_FALSE(early.isNull());
  ASSERT_FALSE(later.isNull());
  ASSERT_EQ(early.size(), later.size());
  int changed = 0;
  const QImage a = early.convertToFormat(QImage::Format_RGB32), b = later.convertToFormat(QImage::Format_RGB32);
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) changed += a.pixel(x, y) != b.pixel(x, y);
  EXPECT_GT(changed, 200) << "pixels that changed between frame 30 and frame 200 of live mode";
  EXPECT_GT(paints, 30) << "poses sent to the viewport";
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  later.save(QStringLiteral(MG_ACTUAL_DIR "/live_replay_viewport.png"));
  // The plot holds the last 5 s of frames and draws both curves in both sites' bands.
  LivePlot* plot = live->panel()->plot();
  EXPECT_GE(plot->points(), 280u);
  EXPECT_LE(plot->points(), 302u);
  const QImage drawn = plot->grab().toImage().convertToFormat(QImage::Format_RGB32);
  plot->grab().save(QStringLiteral(MG_ACTUAL_DIR "/live_replay_plot.png"));
  const auto near = [](QRgb c, QRgb want) {
    return std::abs(qRed(c) - qRed(want)) + std::abs(qGreen(c) - qGreen(want)) + std::abs(qBlue(c) - qBlue(want)) < 40;
  };
  for (int band = 0; band < 2; ++band) {
    int blue = 0, orange = 0;
    for (int y = drawn.height() * band / 2; y < drawn.height() * (band + 1) / 2; ++y)
      for (int x = 0; x < drawn.width(); ++x) {
        blue += near(drawn.pixel(x, y), LivePlot::kInput);
        orange += near(drawn.pixel(x, y), LivePlot::kDatabase);
      }
    EXPECT_GT(blue, 100) << "band " << band;
    EXPECT_GT(orange, 100) << "band " << band;
  }
  VtkViewport::grab_with_viewport(&win.w, win.w.viewport())
      .save(QStringLiteral(MG_ACTUAL_DIR "/live_replay_window.png"));

  // The labels over time are mgtool live's on the same captures (as fast as it can: the
  // dock's samples carry their arrival times, a few hundred microseconds off, which can move a
  // decision by a frame).
  const auto& spans = live->spans();
  ASSERT_FALSE(spans.empty());
  std::vector<std::tuple<std::string, double, double>> mine, theirs;
  for (const auto& s : spans) mine.emplace_back(s.label.toStdString(), s.start_s, s.end_s);
  for (const auto& s : reference["labels"])
    theirs.emplace_back(s["label"] == "-" ? std::string() : s["label"].get<std::string>(), s["start_s"].get<double>(),
                        s["end_s"].get<double>());
  const auto same_tuple = [](const auto& s) { return s; };
  int same = 0, frames = 0;
  for (double t = 0; t < 5.5; t += 1.0 / 60, ++frames)
    same += label_at(mine, t, same_tuple) == label_at(theirs, t, same_tuple);
  for (const auto& [label, start, end] : mine) std::printf("  dock  %7.3f - %7.3f  %s\n", start, end, label.c_str());
  for (const auto& [label, start, end] : theirs) std::printf("  tool  %7.3f - %7.3f  %s\n", start, end, label.c_str());
  EXPECT_GE(same, frames * 85 / 100) << same << " of " << frames << " frames show mgtool live's label";
  EXPECT_NEAR(live->frames(), reference["frames"].get<double>(), 6);
  std::sort(gaps.begin(), gaps.end());
  const double p99 = gaps.empty() ? 0 : gaps[gaps.size() * 99 / 100];
  std::printf("[ live dock ] %d frames, %zu GUI timer gaps: median %.1f ms, p99 %.1f ms, max %.1f ms; %d poses shown\n",
              live->frames(), gaps.size(), gaps.empty() ? 0 : gaps[gaps.size() / 2], p99,
              gaps.empty() ? 0 : gaps.back(), paints);
  RecordProperty("gui_gap_p99_ms", std::to_string(p99));

  // Rewound: the session as a playback (the avatar on the timeline), each frame's record in
  // the Search trace dock, a start's top candidate the way it took.
  ASSERT_TRUE(live->panel()->rewind_button()->isEnabled());
  QSignalSpy rewound(live, &LiveController::rewind_ready);
  QTest::mouseClick(live->panel()->rewind_button(), Qt::LeftButton);
  ASSERT_EQ(rewound.count(), 1);
  EXPECT_TRUE(win.w.showing_playback());
  const Playback* p = win.w.playback();
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(static_cast<int>(p->walk.size()), live->frames());
  EXPECT_EQ(win.w.scene()->frames(), static_cast<int>(p->walk.size()));
  EXPECT_EQ(p->input.frames, static_cast<int>(p->walk.size()));
  win.w.set_playing(false);
  auto* trace = win.w.findChild<SearchTraceView*>();
  ASSERT_NE(trace, nullptr);
  int starts = 0;
  for (int k = 0; k < static_cast<int>(p->walk.size()); ++k) {
    const PlayedFrame& f = p->walk[ix(k)];
    if (f.why.rule == SearchRule::started) {
      ++starts;
      ASSERT_GT(f.why.count, 0);
      EXPECT_EQ(f.left_by, f.why.top[0].way) << k;
    }
    if (k % 50 != 0) continue;
    win.w.set_frame(k);
    EXPECT_EQ(trace->frame(), k);
    EXPECT_EQ(trace->candidates()->rowCount(), f.why.count) << k;
    EXPECT_TRUE(trace->header_text().contains(SearchTraceView::explain(f.why.rule).toHtmlEscaped())) << k;
  }
  EXPECT_GT(starts, 0) << "the replayed curls start something";
}

TEST(LiveDock, FakeControllersGetTheirSitesFromTheTableAndSurviveAnUnplug) {
  const DemoLive d = make_demo_live("live_dock_fakes", 1.0);
  QSettings().remove(QStringLiteral("live/sites"));
  Window win(d.project);
  LiveController* live = win.live();
  auto backend = std::make_unique<FakeBackend>();
  FakeBackend* fakes = backend.get();
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:01");
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:02");
  live->set_backend(std::move(backend));
  QElapsedTimer clock;
  clock.start();
  while (connected(live) < 2 && clock.elapsed() < 10000) QTest::qWait(20);
  ASSERT_EQ(connected(live), 2);
  QTest::qWait(300);  // the table refreshes
  QTableWidget* table = live->panel()->table();
  ASSERT_EQ(table->rowCount(), 2);
  EXPECT_EQ(table->item(0, 0)->text(), QStringLiteral("Wii Remote (BT)"));

  // Without sites live mode does not start, and says which site lacks a controller.
  QString why;
  EXPECT_FALSE(live->start_live(&why));
  EXPECT_TRUE(why.contains(QStringLiteral("left_forearm"))) << why.toStdString();
  // Sites chosen in the table's combo boxes.
  for (int row = 0; row < 2; ++row) {
    auto* box = qobject_cast<QComboBox*>(table->cellWidget(row, 5));
    ASSERT_NE(box, nullptr);
    box->setCurrentIndex(box->findData(row == 0 ? QStringLiteral("left_forearm") : QStringLiteral("right_forearm")));
  }
  ASSERT_TRUE(live->start_live(&why)) << why.toStdString();
  while (live->frames() < 60 && clock.elapsed() < 20000) QTest::qWait(10);
  ASSERT_GE(live->frames(), 60);

  // Unplugged: live mode goes on; replugged: the controller is at its site again.
  fakes->unplug("00:17:ab:00:00:02");
  while (connected(live) > 1 && clock.elapsed() < 30000) QTest::qWait(10);
  EXPECT_TRUE(live->live());
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:02");
  while (connected(live) < 2 && clock.elapsed() < 40000) QTest::qWait(10);
  ASSERT_EQ(connected(live), 2);
  for (const auto& s : live->devices())
    EXPECT_EQ(s.site, s.identity == "00:17:ab:00:00:01" ? "left_forearm" : "right_forearm") << s.identity;
  const int before = live->frames();
  QTest::qWait(500);
  EXPECT_GT(live->frames(), before + 10) << "frames keep coming after the replug";
  // Both gone: live mode runs on at rest (the sites' last readings held, still), and says so.
  fakes->unplug("00:17:ab:00:00:01");
  fakes->unplug("00:17:ab:00:00:02");
  while (connected(live) > 0 && clock.elapsed() < 45000) QTest::qWait(10);
  const int alone = live->frames();
  QTest::qWait(600);
  EXPECT_TRUE(live->live());
  EXPECT_GT(live->frames(), alone + 10) << "held frames, at the display rate";
  EXPECT_TRUE(live->panel()->status_text().contains(QStringLiteral("No controller is connected")))
      << live->panel()->status_text().toStdString();
  EXPECT_TRUE(live->spans().back().label.isEmpty()) << "rest, not a motion";
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:01");
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:02");
  while (connected(live) < 2 && clock.elapsed() < 55000) QTest::qWait(10);
  live->stop();
  EXPECT_FALSE(live->live());
  // The sites are kept for these controllers: a new manager (the next run) has them.
  auto again = std::make_unique<FakeBackend>();
  again->plug(ControllerKind::wii_remote, "00:17:ab:00:00:02");
  live->set_backend(std::move(again));
  while (connected(live) < 1 && clock.elapsed() < 50000) QTest::qWait(20);
  ASSERT_EQ(live->devices().size(), 1u);
  EXPECT_EQ(live->devices().front().site, "right_forearm");
  QSettings().remove(QStringLiteral("live/sites"));
}

// Record: a live session of two fake controllers, one unplugged and replugged halfway, becomes
// captures and CSVs beside the project and a take of the avatar's walk with both sites' readings,
// added in one undo step; every sample read is in the device CSVs.
TEST(LiveDock, ARecordedSessionBecomesATakeAndOneUndoRemovesIt) {
  const DemoLive d = make_demo_live("live_dock_record", 0.5);
  QSettings().remove(QStringLiteral("live/sites"));
  Window win(d.project);
  LiveController* live = win.live();
  Document* doc = win.w.document();
  auto backend = std::make_unique<FakeBackend>();
  FakeBackend* fakes = backend.get();
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:0a");
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:0b");
  wear_two(live, std::move(backend), "00:17:ab:00:00:0a", "00:17:ab:00:00:0b");
  QElapsedTimer clock;
  clock.start();
  live->panel()->record_box()->setChecked(true);
  EXPECT_TRUE(live->record());
  const std::string before = doc->serialised();
  const auto takes_before = doc->project().takes.size();
  QString why;
  ASSERT_TRUE(live->start_live(&why)) << why.toStdString();
  while (live->frames() < 60 && clock.elapsed() < 30000) QTest::qWait(10);
  ASSERT_GE(live->frames(), 60) << live->panel()->status_text().toStdString();
  fakes->unplug("00:17:ab:00:00:0b");
  while (connected(live) > 1 && clock.elapsed() < 40000) QTest::qWait(10);
  fakes->plug(ControllerKind::wii_remote, "00:17:ab:00:00:0b");
  while (connected(live) < 2 && clock.elapsed() < 50000) QTest::qWait(10);
  QTest::qWait(400);
  live->stop();
  ASSERT_GE(live->recorded_take(), 0) << live->panel()->status_text().toStdString();
  ASSERT_EQ(doc->project().takes.size(), takes_before + 1);
  const TakeEntry& entry = doc->project().takes.back();
  EXPECT_TRUE(live->panel()->status_text().contains(QString::fromStdString(entry.name)));
  ASSERT_EQ(entry.sensors.size(), 2u);
  EXPECT_EQ(entry.sensors[0].site, "left_forearm");
  EXPECT_EQ(entry.sensors[1].site, "right_forearm");
  const auto dir = entry.motion.parent_path();
  EXPECT_EQ(dir.parent_path().filename(), "live");
  EXPECT_EQ(dir.parent_path().parent_path(), d.project.parent_path());
  // The replugged remote: a capture per connection, and one CSV with every sample of both.
  const std::string b = "wii-remote-00-17-ab-00-00-0b";
  EXPECT_TRUE(std::filesystem::exists(dir / (b + "-1.hid")));
  EXPECT_TRUE(std::filesystem::exists(dir / (b + "-2.hid")));
  EXPECT_TRUE(std::filesystem::exists(dir / "wii-remote-00-17-ab-00-00-0a.hid"));
  // What Live > Replay a folder of captures finds there: the three captures, not the CSVs or
  // the walk, nor a link planted beside them.
  std::filesystem::create_symlink(dir / "wii-remote-00-17-ab-00-00-0a.hid", dir / "planted.hid");
  std::ofstream(dir / "notes.txt") << "take 3 was good\n";
  const QStringList found = captures_in_folder(QString::fromStdString(dir.string()));
  ASSERT_EQ(found.size(), 3) << found.join(QLatin1Char(' ')).toStdString();
  EXPECT_TRUE(found[0].endsWith(QStringLiteral("wii-remote-00-17-ab-00-00-0a.hid")));
  EXPECT_TRUE(found[1].endsWith(QStringLiteral("-0b-1.hid")));
  EXPECT_TRUE(found[2].endsWith(QStringLiteral("-0b-2.hid")));
  const auto rows_of = [](const std::filesystem::path& f) { return test::csv_rows(f).size() - 1; };
  std::size_t reports = 0;  // one sample per 0x3x report of a Wii Remote
  for (const char* n : {"-1.hid", "-2.hid"})
    for (const auto& r : read_hid_capture(dir / (b + n)).input) reports += !r.bytes.empty() && r.bytes[0] == 0x31;
  EXPECT_GT(reports, 100u);
  EXPECT_EQ(rows_of(dir / (b + ".accel.csv")), reports) << "every sample the remote sent is in its CSV";
  // The take's sensor file: the left remote's samples, the right's at their times; its motion
  // the walk, one frame per frame made.
  EXPECT_EQ(rows_of(entry.sensor), rows_of(dir / "wii-remote-00-17-ab-00-00-0a.accel.csv"));
  const auto take = doc->loaded_take(static_cast<int>(takes_before));
  ASSERT_NE(take, nullptr);
  ASSERT_TRUE(take->motion.has_value());
  EXPECT_NEAR(take->motion->frames, live->frames(), 1);
  doc->undo_stack()->undo();
  EXPECT_EQ(doc->project().takes.size(), takes_before);
  EXPECT_EQ(doc->serialised(), before);
  QSettings().remove(QStringLiteral("live/sites"));
}

// Calibrate: two still fake remotes get their mountings (the still reading turned onto the
// database's default-pose reading at their sites), kept for them; a remote that moves fails and
// says so.
TEST(LiveDock, CalibrateFindsEachStillControllersMountingAndRefusesOneThatMoves) {
  const DemoLive d = make_demo_live("live_dock_calibrate", 0.5);
  QSettings().remove(QStringLiteral("live/sites"));
  QSettings().remove(QStringLiteral("live/mounting"));
  Window win(d.project);
  LiveController* live = win.live();
  auto backend = std::make_unique<FakeBackend>();
  backend->plug(ControllerKind::wii_remote, "00:17:ab:00:00:c1");
  HidDeviceInfo moving_info;
  moving_info.kind = ControllerKind::wii_remote;
  moving_info.bus = HidBus::bluetooth;
  moving_info.serial = "00:17:ab:00:00:c2";
  moving_info.vendor_id = 0x057e;
  moving_info.product_id = 0x0306;
  moving_info.path = "fake:moving";
  backend->plug(moving_info, []() -> std::unique_ptr<HidTransport> {
    auto remote = std::make_unique<FakeWiimote>();
    // +-0.5 g along x at 2 Hz (the fake's calibration: zero 520 counts, 1 g = 104 counts)
    remote->set_motion([](double t) {
      return wiimote::Accel10{static_cast<std::uint16_t>(520 + std::lround(52 * std::sin(12.566 * t))), 520, 624};
    });
    return remote;
  });
  wear_two(live, std::move(backend), "00:17:ab:00:00:c1", "00:17:ab:00:00:c2");
  QElapsedTimer clock;
  clock.start();
  ASSERT_EQ(connected(live), 2);
  QSignalSpy done(live, &LiveController::calibrated);
  QString why;
  ASSERT_TRUE(live->calibrate(&why)) << why.toStdString();
  EXPECT_FALSE(live->calibrate(&why)) << "one calibration at a time";
  ASSERT_TRUE(done.wait(10000));
  const auto& c = live->calibrations();
  ASSERT_EQ(c.count("00:17:ab:00:00:c1"), 1u);
  ASSERT_EQ(c.count("00:17:ab:00:00:c2"), 1u);
  const MountingCalibration& still = c.at("00:17:ab:00:00:c1");
  ASSERT_TRUE(still.ok) << still.why;
  EXPECT_GT(still.calibration.samples, 150) << "2 s of a 100 Hz remote";
  const auto expected = rest_gravity(*win.w.document()->graph(), *win.w.document()->built().database);
  // The fake lies face up (+1 g on the device's y, as its decoder reports it): turned, the database's.
  const Eigen::Vector3d turned = still.calibration.orientation * Eigen::Vector3d(0, 1, 0.0095);
  EXPECT_GT(turned.normalized().dot(expected[0].cast<double>().normalized()), 0.999);
  EXPECT_LT(still.calibration.residual_g, std::abs(1.0 - expected[0].norm()) + 0.02);
  const MountingCalibration& moved = c.at("00:17:ab:00:00:c2");
  EXPECT_FALSE(moved.ok);
  EXPECT_NE(moved.why.find("moved"), std::string::npos) << moved.why;
  EXPECT_TRUE(live->panel()->status_text().contains(QStringLiteral("failed")))
      << live->panel()->status_text().toStdString();
  EXPECT_TRUE(live->panel()->status_text().contains(QStringLiteral("done, residual")));
  QDir().mkpath(QStringLiteral(MG_ACTUAL_DIR));
  VtkViewport::grab_with_viewport(&win.w, win.w.viewport())
      .save(QStringLiteral(MG_ACTUAL_DIR "/live_calibrated_window.png"));
  // Live mode starts afterwards, the still remote's readings turned by its mounting.
  ASSERT_TRUE(live->start_live(&why)) << why.toStdString();
  while (live->frames() < 30 && clock.elapsed() < 30000) QTest::qWait(10);
  EXPECT_GE(live->frames(), 30);
  live->stop();
  QSettings().remove(QStringLiteral("live/sites"));
  QSettings().remove(QStringLiteral("live/mounting"));
}

// The Responsiveness control sets the match mode's documented points in the project, one undo
// step each, and shows the point of settings changed elsewhere.
TEST(LiveDock, ResponsivenessIsSavedInTheProjectAndUndone) {
  const DemoLive d = make_demo_live("live_dock_responsiveness", 0.5);
  Window win(d.project);
  QComboBox* box = win.live()->panel()->responsiveness();
  Document* doc = win.w.document();
  EXPECT_EQ(box->currentData().toInt(), static_cast<int>(Responsiveness::balanced));
  EXPECT_TRUE(box->isEnabled());
  const std::string before = doc->serialised();
  box->activated(box->findData(static_cast<int>(Responsiveness::sure)));
  EXPECT_EQ(doc->project().search.match.start_after_s, 0.6);
  EXPECT_EQ(doc->project().search.match.verify, 1.0);
  EXPECT_NE(doc->serialised(), before);
  EXPECT_TRUE(box->toolTip().contains(QStringLiteral("0.89 s"))) << box->toolTip().toStdString();
  doc->undo_stack()->undo();
  EXPECT_EQ(doc->serialised(), before);
  EXPECT_EQ(box->currentData().toInt(), static_cast<int>(Responsiveness::balanced));
  doc->undo_stack()->redo();
  EXPECT_EQ(box->currentData().toInt(), static_cast<int>(Responsiveness::sure));
  // Settings set by hand on no point: the control says so.
  SearchSettings hand = doc->project().search;
  hand.match.evidence = 2;
  doc->set_search_settings(hand);
  EXPECT_FALSE(box->currentData().isValid());
  EXPECT_TRUE(box->currentText().contains(QStringLiteral("by hand")));
  // The paper mode has no points.
  hand.mode = SearchMode::paper;
  doc->set_search_settings(hand);
  EXPECT_FALSE(box->isEnabled());
}

}  // namespace
}  // namespace mg::editor

int main(int argc, char** argv) {
  mg::editor::prepare_gl_environment();
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName(QStringLiteral("MotionGraphStudioTests"));
  QCoreApplication::setApplicationName(QStringLiteral("live_dock"));
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
