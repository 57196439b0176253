#include "editor/main_window.h"

#include <QAction>
#include <QApplication>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QSlider>
#include <QStatusBar>
#include <QStyle>
#include <QToolButton>
#include <QVBoxLayout>

#include "editor/jobs/load_take_job.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"

namespace mg::editor {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("Motion Graph Studio"));
  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(0, 0, 0, 0);
  viewport_ = new VtkViewport(central);
  layout->addWidget(viewport_, 1);

  auto* bar = new QHBoxLayout();
  bar->setContentsMargins(6, 4, 6, 4);
  play_ = new QToolButton(central);
  play_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  play_->setToolTip(tr("Play / pause (Space)"));
  play_->setShortcut(QKeySequence(Qt::Key_Space));
  play_->setEnabled(false);
  slider_ = new QSlider(Qt::Horizontal, central);
  slider_->setEnabled(false);
  frame_label_ = new QLabel(central);
  frame_label_->setMinimumWidth(180);
  bar->addWidget(play_);
  bar->addWidget(slider_, 1);
  bar->addWidget(frame_label_);
  layout->addLayout(bar);
  setCentralWidget(central);

  scene_ = std::make_unique<TakeScene>(viewport_->renderer());
  loader_ = new LoadTakeJob(this);
  connect(loader_, &LoadTakeJob::loaded, this, &MainWindow::on_loaded);
  connect(loader_, &LoadTakeJob::failed, this, [this](const QString& message, const QString&) {
    statusBar()->showMessage(tr("Could not open the file"));
    emit load_failed(message);
    // Window-modal but not blocking: the take already open stays usable behind it.
    if (isVisible() && error_dialogs_) {
      auto* box = new QMessageBox(QMessageBox::Warning, tr("Open take"), message, QMessageBox::Ok, this);
      box->setAttribute(Qt::WA_DeleteOnClose);
      box->open();
    }
  });
  connect(play_, &QToolButton::clicked, this, [this]() { set_playing(!playing()); });
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    if (!playing()) set_frame(v);
  });
  connect(&timer_, &QTimer::timeout, this, &MainWindow::on_tick);
  connect(viewport_, &VtkViewport::gl_failed, this, [this](const QString& m) { statusBar()->showMessage(m); });

  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open take..."), this, &MainWindow::choose_file);
  open->setShortcut(QKeySequence::Open);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), qApp, &QApplication::quit);
  quit->setShortcut(QKeySequence::Quit);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  QAction* reset = view->addAction(tr("&Reset camera"), this, [this]() {
    scene_->reset_camera();
    viewport_->update();
  });
  reset->setShortcut(QKeySequence(Qt::Key_Home));
  statusBar()->showMessage(tr("Open a take: BVH, ASF/AMC, C3D or Vicon Nexus CSV (File > Open)"));
  update_frame_label();
}

MainWindow::~MainWindow() = default;

void MainWindow::choose_file() {
  const QString path = QFileDialog::getOpenFileName(this, tr("Open take"), {},
                                                    tr("Takes (*.bvh *.amc *.asf *.c3d *.csv);;All files (*)"));
  if (!path.isEmpty()) open_file(path);
}

void MainWindow::open_file(const QString& path) {
  set_playing(false);
  statusBar()->showMessage(tr("Loading %1...").arg(QFileInfo(path).fileName()));
  loader_->start(path);
}

void MainWindow::on_loaded(std::shared_ptr<const Take> take, const QString& path) {
  take_ = std::move(take);
  scene_->set_take(*take_);
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, std::max(0, scene_->frames() - 1));
    slider_->setValue(0);
  }
  slider_->setEnabled(scene_->frames() > 1);
  play_->setEnabled(scene_->frames() > 1);
  setWindowTitle(tr("%1 - Motion Graph Studio").arg(QFileInfo(path).fileName()));
  QString what;
  if (take_->skeleton) what = tr("%1 joints").arg(take_->skeleton->joint_count());
  if (take_->markers) what += (what.isEmpty() ? QString() : QStringLiteral(", ")) + tr("%1 markers").arg(take_->markers->markers());
  statusBar()->showMessage(tr("%1: %2 frames at %3 Hz, %4").arg(QFileInfo(path).fileName()).arg(take_->frames())
                               .arg(take_->rate_hz(), 0, 'g', 4).arg(what));
  update_frame_label();
  viewport_->update();
  emit take_loaded();
}

void MainWindow::set_frame(int frame) {
  if (!take_) return;
  scene_->set_frame(frame);
  if (slider_->value() != scene_->frame()) {
    const QSignalBlocker block(slider_);
    slider_->setValue(scene_->frame());
  }
  update_frame_label();
  viewport_->update();
}

void MainWindow::set_playing(bool on) {
  if (on == playing() || (on && (!take_ || scene_->frames() < 2))) return;
  if (on) {
    if (scene_->frame() >= scene_->frames() - 1) set_frame(0);
    play_start_frame_ = scene_->frame();
    clock_.start();
    timer_.start(15);  // ~60 Hz display; the frame shown follows the take's own rate
  } else {
    timer_.stop();
  }
  play_->setIcon(style()->standardIcon(on ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
}

void MainWindow::on_tick() {
  const double rate = take_->rate_hz() > 0 ? take_->rate_hz() : 30.0;
  const auto advanced = static_cast<long long>(clock_.elapsed() * rate / 1000.0);
  const int n = scene_->frames();
  set_frame(static_cast<int>((play_start_frame_ + advanced) % n));  // loops
}

void MainWindow::update_frame_label() {
  if (!take_) {
    frame_label_->setText(tr("no take"));
    return;
  }
  const double rate = take_->rate_hz() > 0 ? take_->rate_hz() : 1.0;
  frame_label_->setText(tr("frame %1 / %2   %3 s").arg(scene_->frame() + 1).arg(scene_->frames())
                            .arg(scene_->frame() / rate, 0, 'f', 2));
}

}  // namespace mg::editor
