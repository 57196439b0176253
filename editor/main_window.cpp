#include "editor/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QCryptographicHash>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressDialog>
#include <QScrollArea>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QStyle>
#include <QToolButton>
#include <QUrl>
#include <QVBoxLayout>
#include <cmath>
#include <cstdio>

#include <QDockWidget>
#include <QHeaderView>
#include <QTreeWidget>
#include <QUndoStack>

#include "core/base/index.h"
#include "core/base/text.h"
#include "core/database/take_sync.h"
#include "core/graph/graph_build.h"
#include "editor/controllers/evaluation_controller.h"
#include "editor/controllers/graph_controller.h"
#include "editor/controllers/labels_controller.h"
#include "editor/controllers/live_controller.h"
#include "editor/controllers/playback_controller.h"
#include "editor/controllers/project_controller.h"
#include "editor/controllers/review_controller.h"
#include "editor/controllers/takes_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/evaluation_job.h"
#include "editor/jobs/load_take_job.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/build_dialog.h"
#include "editor/views/distance_view.h"
#include "editor/views/evaluation_view.h"
#include "editor/views/graph_panel.h"
#include "editor/views/graph_view.h"
#include "editor/views/label_track.h"
#include "editor/views/live_panel.h"
#include "editor/views/playback_panel.h"
#include "editor/views/signal_plot.h"
#include "editor/views/trace_view.h"
#include "editor/views/transition_inspector.h"

namespace mg::editor {

namespace {
// A panel in a scroll area: a narrow window or dock scrolls it instead of growing to fit it.
QWidget* scrolled(QWidget* panel) {
  auto* area = new QScrollArea();
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  area->setWidget(panel);
  return area;
}

// A dock of `window` holding `widget`, named for the saved layout, in `area` or as a tab beside
// `beside`.
QDockWidget* add_dock(QMainWindow* window, const QString& title, const char* name, QWidget* widget,
                      Qt::DockWidgetArea area, QDockWidget* beside = nullptr) {
  auto* dock = new QDockWidget(title, window);
  dock->setObjectName(QString::fromLatin1(name));
  dock->setWidget(widget);
  window->addDockWidget(area, dock);
  if (beside) window->tabifyDockWidget(beside, dock);
  return dock;
}
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(tr("Motion Graph Studio"));
  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  layout->setContentsMargins(0, 0, 0, 0);
  viewport_ = new VtkViewport(central);
  layout->addWidget(viewport_, 1);

  doc_ = new Document(this);
  auto* bar = new QGridLayout();
  bar->setContentsMargins(6, 4, 6, 4);
  bar->setVerticalSpacing(2);
  play_ = new QToolButton(central);
  play_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  play_->setToolTip(tr("Play / pause (Space)"));
  play_->setShortcut(QKeySequence(Qt::Key_Space));
  play_->setEnabled(false);
  slider_ = new QSlider(Qt::Horizontal, central);
  slider_->setEnabled(false);
  frame_label_ = new QLabel(central);
  frame_label_->setMinimumWidth(180);
  labels_ = new LabelsController(doc_, central);
  auto* labels_caption = new QLabel(tr("Labels"), central);
  labels_caption->setToolTip(labels_->track()->toolTip());
  bar->addWidget(play_, 0, 0);
  bar->addWidget(slider_, 0, 1);
  bar->addWidget(frame_label_, 0, 2);
  bar->addWidget(labels_caption, 1, 0);
  bar->addWidget(labels_->track(), 1, 1);
  bar->setColumnStretch(1, 1);
  layout->addLayout(bar);
  setCentralWidget(central);
  scene_ = std::make_unique<TakeScene>(viewport_->renderer());
  connect(play_, &QToolButton::clicked, this, [this]() { set_playing(!playing()); });
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    if (!playing()) set_frame(v);
  });
  connect(&timer_, &QTimer::timeout, this, &MainWindow::on_tick);
  connect(viewport_, &VtkViewport::gl_failed, this, &MainWindow::status);
  connect(viewport_, &VtkViewport::clicked, this, &MainWindow::on_viewport_click);
  connect(labels_, &LabelsController::message, this, &MainWindow::status);
  connect(labels_, &LabelsController::frame_requested, this, [this](int f) {
    set_playing(false);
    set_frame(f);
  });

  // The docks, each with its controller: the take browser left, the signal plot and the graph
  // below the timeline, the distance matrix, playback and evaluation right.
  takes_ = new TakesController(doc_, this);
  add_dock(this, tr("Takes"), "takes", takes_->browser(), Qt::LeftDockWidgetArea);
  auto* plot_dock = add_dock(this, tr("Sensor signal"), "signal", takes_->plot(), Qt::BottomDockWidgetArea);
  graph_ = new GraphController(doc_, this);
  graph_dock_ = add_dock(this, tr("Motion graph"), "graph", graph_->graph_panel(), Qt::BottomDockWidgetArea, plot_dock);
  review_ = new ReviewController(doc_, this);
  transitions_dock_ = add_dock(this, tr("Transitions"), "transitions", scrolled(review_->inspector()),
                               Qt::BottomDockWidgetArea, graph_dock_);
  connect(review_, &ReviewController::play_requested, this, &MainWindow::show_transition);
  connect(review_, &ReviewController::speed_changed, this, &MainWindow::set_speed);
  connect(review_, &ReviewController::message, this, &MainWindow::status);
  // The graph view colours transitions by the inspector's measures once they are known.
  auto measures_to_graph = [this]() {
    std::vector<TransitionQuality> quality;
    std::vector<bool> measured;
    if (review_->current_measures(&quality, &measured))
      graph_->graph_panel()->set_measures(std::move(quality), std::move(measured));
    else
      graph_->graph_panel()->set_measures({}, {});
  };
  connect(review_, &ReviewController::measured, this, measures_to_graph);
  connect(doc_, &Document::graph_changed, this, measures_to_graph);
  auto* distance_dock =
      add_dock(this, tr("Distance matrix"), "distance", graph_->distance_view(), Qt::RightDockWidgetArea);
  playback_ = new PlaybackController(doc_, graph_->graph_view(), this);
  auto* playback_dock =
      add_dock(this, tr("Playback"), "playback", scrolled(playback_->panel()), Qt::RightDockWidgetArea, distance_dock);
  auto* trace_dock =
      add_dock(this, tr("Search trace"), "trace", playback_->trace_view(), Qt::BottomDockWidgetArea, transitions_dock_);
  connect(playback_->trace_view(), &SearchTraceView::candidate_activated, this, &MainWindow::show_candidate);
  evaluation_ = new EvaluationController(doc_, this);
  auto* evaluation_dock = add_dock(this, tr("Evaluation"), "evaluation", scrolled(evaluation_->view()),
                                   Qt::RightDockWidgetArea, playback_dock);
  live_ = new LiveController(doc_, this);
  live_dock_ = add_dock(this, tr("Live"), "live", scrolled(live_->panel()), Qt::RightDockWidgetArea, evaluation_dock);
  connect(live_dock_, &QDockWidget::visibilityChanged, live_, &LiveController::set_active);
  connect(live_, &LiveController::pose_changed, this, &MainWindow::show_live_pose);
  connect(live_, &LiveController::message, this, &MainWindow::status);
  connect(live_, &LiveController::rewind_ready, this,
          [this, trace_dock](const std::shared_ptr<const Playback>& p, const TraceSource& source) {
            playback_->show_session(p, source);
            trace_dock->raise();
          });
  distance_dock->raise();
  // The graph docks belong to projects: hidden until one is open.
  const std::vector<QDockWidget*> project_docks{graph_dock_,   transitions_dock_, trace_dock, distance_dock,
                                                playback_dock, evaluation_dock,   live_dock_};
  for (auto* dock : project_docks) dock->hide();
  connect(this, &MainWindow::project_opened, this, [project_docks]() {
    for (auto* dock : project_docks) dock->show();
  });

  project_ = new ProjectController(doc_, this, [this](const QString& what) { return confirm_discard(what); });
  connect(project_, &ProjectController::message, this, &MainWindow::status);
  connect(project_, &ProjectController::created, this, [this](const QString& path) {
    pending_ = {};
    current_take_ = -1;
    setWindowTitle(tr("%1 - Motion Graph Studio").arg(QFileInfo(path).fileName()));
    remember_project(path);
    emit project_opened();
  });
  connect(project_, &ProjectController::imported, this, [this](int n) {
    if (n > 0) select(static_cast<int>(doc_->project().takes.size()) - n, 0);  // the first one imported
  });
  setAcceptDrops(true);
  connect(doc_, &Document::takes_changed, this, [this]() {
    const int n = static_cast<int>(doc_->project().takes.size());
    if (pending_.take >= n) pending_ = {};
    if (showing_playback_ || showing_live_) return;
    if (current_take_ >= 0 && current_take_ < n) {
      // Its sensors are other ones now (a file attached, or that undone): show it as it is.
      if (take_ && doc_->loaded_take(current_take_) != take_) select(current_take_, 0);
      return;
    }
    if (current_take_ < 0) return;
    // The take shown was removed (its import undone): show nothing rather than a take that is gone.
    set_playing(false);
    current_take_ = -1;
    take_.reset();
    scene_->clear();
    slider_->setEnabled(false);
    play_->setEnabled(false);
    update_frame_label();
    viewport_->update();
  });

  // What the docks select, the viewport shows.
  connect(takes_, &TakesController::selected, this, &MainWindow::select);
  connect(takes_, &TakesController::message, this, &MainWindow::status);
  connect(takes_, &TakesController::pick_site_requested, this, &MainWindow::start_site_pick);
  connect(takes_, &TakesController::sync_changed, this, [this](int t, int) {
    if (t == current_take_ && take_) show_sensors(*take_, &doc_->project().takes[ix(t)]);
  });
  connect(graph_, &GraphController::frame_requested, this, [this](int f) {
    scene_->clear_overlay();
    select_global_frame(f);
  });
  connect(graph_, &GraphController::pair_requested, this, &MainWindow::show_pair);
  connect(graph_, &GraphController::message, this, &MainWindow::status);
  connect(graph_, &GraphController::edit_failed, this, [this](const QString& m) {
    status(m);
    emit load_failed(m);
  });
  connect(playback_, &PlaybackController::ready, this, &MainWindow::show_playback);
  connect(playback_, &PlaybackController::message, this, &MainWindow::status);
  connect(doc_, &Document::take_ready, this, &MainWindow::on_take_ready);
  connect(doc_, &Document::take_failed, this, [this](int t, const QString& m) {
    if (t != pending_.take) return;
    pending_ = {};
    status(m);
    emit load_failed(m);
  });
  connect(doc_, &Document::graph_changed, this, [this]() { graph_->set_cursor(global_frame()); });
  connect(doc_, &Document::graph_error, this, [this](const QString& m) { report_load_error(tr("Motion graph"), m); });
  connect(doc_, &Document::database_ready, this, [this]() { status(tr("Graph ready for editing")); });
  loader_ = new LoadTakeJob(this);
  connect(loader_, &LoadTakeJob::loaded, this, &MainWindow::on_loaded);
  connect(loader_, &LoadTakeJob::failed, this, [this](const QString& message, const QString& path) {
    report_load_error(tr("Open %1").arg(QFileInfo(path).fileName()), message);
  });
  build_menus();
  status(tr("Open a take: BVH, ASF/AMC, C3D or Vicon Nexus CSV (File > Open)"));
  update_frame_label();
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(project_->new_project_action());
  QAction* open = file->addAction(tr("&Open take or project..."), this, &MainWindow::choose_file);
  open->setShortcut(QKeySequence::Open);
  recent_menu_ = file->addMenu(tr("Open &recent"));
  connect(recent_menu_, &QMenu::aboutToShow, this, &MainWindow::fill_recent_menu);
  file->addAction(project_->import_files_action());
  file->addAction(project_->import_folder_action());
  QAction* save = file->addAction(tr("&Save project"), this, [this]() {
    QString error;
    if (!doc_->is_open()) return;
    if (doc_->save(&error))
      status(tr("Saved %1").arg(QString::fromStdString(doc_->project().path.string())));
    else
      QMessageBox::warning(this, tr("Save project"), error);
  });
  save->setShortcut(QKeySequence::Save);
  file->addSeparator();
  export_review_ = file->addAction(tr("&Export review..."), this, [this]() {
    const QString suggested =
        doc_->is_open() ? QString::fromStdString(doc_->project().path.stem().string() + ".review.html") : QString();
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export the transition review"), suggested, tr("HTML report (*.html)"));
    if (path.isEmpty()) return;
    QString error;
    if (!export_review(path, &error)) QMessageBox::warning(this, tr("Export review"), error);
  });
  export_review_->setToolTip(
      tr("A self-contained HTML report of the review (the worst transitions with stills of "
         "their blends, the pruning summary) and every transition as CSV beside it"));
  export_review_->setEnabled(false);
  connect(doc_, &Document::graph_changed, export_review_,
          [this]() { export_review_->setEnabled(doc_->graph() != nullptr); });
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), qApp, &QApplication::quit);
  quit->setShortcut(QKeySequence::Quit);
  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undo = doc_->undo_stack()->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = doc_->undo_stack()->createRedoAction(this, tr("&Redo"));
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  QMenu* takes = menuBar()->addMenu(tr("&Takes"));
  takes->addAction(takes_->sync_all_action());
  takes->addAction(takes_->sync_selected_action());
  takes->addSeparator();
  takes->addAction(takes_->attach_action());
  QMenu* graph = menuBar()->addMenu(tr("&Graph"));
  QAction* build = graph->addAction(tr("&Build motion graph..."), this, [this]() { open_build_dialog(); });
  build->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_B));
  QAction* removed = graph->addAction(tr("Show &removed elements"), this,
                                      [this](bool on) { graph_->graph_view()->set_show_removed(on); });
  removed->setCheckable(true);
  removed->setChecked(true);
  connect(graph_->graph_view(), &GraphView::show_removed_changed, removed, &QAction::setChecked);
  QMenu* live = menuBar()->addMenu(tr("&Live"));
  live->addAction(live_->start_action());
  live->addAction(live_->replay_action());
  live->addAction(live_->replay_folder_action());
  QMenu* view = menuBar()->addMenu(tr("&View"));
  QAction* reset = view->addAction(tr("&Reset camera"), this, [this]() {
    scene_->reset_camera();
    viewport_->update();
  });
  reset->setShortcut(QKeySequence(Qt::Key_Home));
}

MainWindow::~MainWindow() {
  // Closing hides the docks: the Live dock's controller must not talk to a window half gone.
  disconnect(live_dock_, nullptr, live_, nullptr);
  disconnect(live_, nullptr, this, nullptr);
  live_->stop();
}

QTreeWidget* MainWindow::take_browser() const { return takes_->browser(); }
SignalPlot* MainWindow::signal_plot() const { return takes_->plot(); }
GraphView* MainWindow::graph_view() const { return graph_->graph_view(); }
DistanceView* MainWindow::distance_view() const { return graph_->distance_view(); }
PlaybackPanel* MainWindow::playback_panel() const { return playback_->panel(); }
const Playback* MainWindow::playback() const { return playback_->playback().get(); }
EvaluationView* MainWindow::evaluation_view() const { return evaluation_->view(); }
EvaluationJob* MainWindow::evaluation_job() const { return evaluation_->job(); }

void MainWindow::show_live_pose(const Skeleton& skeleton, const WorldPose& pose) {
  if (!showing_live_) {  // the first pose: the take or playback shown gives way
    set_playing(false);
    take_.reset();
    showing_playback_ = false;
    current_take_ = -1;
    slider_->setEnabled(false);
    play_->setEnabled(false);
    showing_live_ = true;
    showing_transition_ = false;
    scene_->clear_ghosts();
    speed_ = 1.0;
    frame_label_->setText(tr("live"));
    labels_->show_take(-1, 0);
  }
  scene_->set_pose(skeleton, pose);
  viewport_->update();
}

void MainWindow::status(const QString& message) { statusBar()->showMessage(message); }

void MainWindow::choose_file() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open take"), {}, tr("Takes and projects (*.mgproj *.bvh *.amc *.asf *.c3d *.csv);;All files (*)"));
  if (!path.isEmpty()) open_file(path);
}

bool MainWindow::loading() const { return pending_.take >= 0 || doc_->graph_loading(); }

void MainWindow::open_file(const QString& path) {
  set_playing(false);
  if (path.endsWith(QStringLiteral(".mgproj"), Qt::CaseInsensitive)) {
    open_project(path);
    return;
  }
  status(tr("Loading %1...").arg(QFileInfo(path).fileName()));
  loader_->start(path);
}

void MainWindow::on_loaded(const std::shared_ptr<const Take>& take, const QString& path) {
  show_take(take, QFileInfo(path).fileName());
  show_sensors(*take, nullptr);
  emit take_loaded();
}

void MainWindow::show_take(std::shared_ptr<const Take> take, const QString& title) {
  take_ = std::move(take);
  showing_playback_ = false;
  scene_->set_take(*take_);
  QString what;
  if (take_->skeleton) what = tr("%1 joints").arg(take_->skeleton->joint_count());
  if (take_->markers)
    what += (what.isEmpty() ? QString() : QStringLiteral(", ")) + tr("%1 markers").arg(take_->markers->markers());
  after_scene_changed(title, what);
}

void MainWindow::show_playback(const std::shared_ptr<const Playback>& playback) {
  if (!playback->skeleton || !playback->motion) {
    status(tr("The playback has no synthesized motion to show"));
    return;
  }
  take_.reset();
  showing_playback_ = true;
  current_take_ = -1;
  scene_->set_motion(*playback->skeleton, *playback->motion);
  after_scene_changed(tr("Playback through the graph"), tr("%1 joints").arg(playback->skeleton->joint_count()));
  set_playing(true);
}

void MainWindow::show_transition(int edge, const std::shared_ptr<const PlayedTransition>& played, double speed) {
  const Skeleton* skeleton = review_->skeleton();
  if (!played || !skeleton) return;
  set_playing(false);
  take_.reset();
  showing_playback_ = false;
  current_take_ = -1;
  scene_->set_motion(*skeleton, played->motion);
  // The two windows the transition joins, as ghosts: the source's (cyan) where the avatar plays
  // it, the destination's (magenta) aligned onto it, as the distance D compared them.
  const auto g = doc_->graph();
  const auto db = doc_->built().database;
  if (g && db && edge >= 0 && edge < static_cast<int>(g->edges.size())) {
    const GraphEdge& e = g->edge(edge);
    std::vector<Eigen::Vector3d> source, destination;
    for (int p = 0; p < db->point_count(); ++p) {
      source.push_back(db->point(e.source, p).cast<double>());
      destination.push_back(apply_alignment(e.alignment, db->point(e.target, p).cast<double>()));
    }
    scene_->set_ghosts(source, destination, db->point_bones(db->take_of(e.source)));
  }
  const int frames = played->motion.frames, blend_end = std::min(frames, played->jump + played->blend);
  after_scene_changed(tr("Transition %1").arg(edge),
                      tr("the source's last %1 frames, a blend of %2, then the destination; looping at speed %3; "
                         "ghosts: the windows compared, the source's (cyan) and the destination's aligned (magenta)")
                          .arg(played->jump)
                          .arg(played->blend)
                          .arg(speed));
  showing_transition_ = true;
  labels_->show_take(-1, frames,
                     {{tr("source").toStdString(), 0, played->jump},
                      {tr("blend").toStdString(), played->jump, blend_end},
                      {tr("destination").toStdString(), blend_end, frames}});
  speed_ = speed;
  set_playing(true);
}

void MainWindow::set_speed(double speed) {
  if (!showing_transition_) return;
  const bool was = playing();
  set_playing(false);
  speed_ = speed;
  if (was) set_playing(true);
}

// The timeline, title and status line for what the scene shows now.
void MainWindow::after_scene_changed(const QString& title, const QString& what) {
  showing_live_ = false;  // a take or playback replaced the live avatar
  showing_transition_ = false;
  speed_ = 1.0;
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, std::max(0, scene_->frames() - 1));
    slider_->setValue(0);
  }
  slider_->setEnabled(scene_->frames() > 1);
  play_->setEnabled(scene_->frames() > 1);
  setWindowTitle(tr("%1 - Motion Graph Studio").arg(title));
  status(tr("%1: %2 frames at %3 Hz, %4").arg(title).arg(scene_->frames()).arg(scene_->rate_hz(), 0, 'g', 4).arg(what));
  update_frame_label();
  labels_->show_take(-1, showing_playback_ ? 0 : scene_->frames(), take_ ? take_->labels : std::vector<Label>{});
  labels_->track()->set_cursor(0);
  playback_->show_frame(showing_playback_ ? 0 : -1);
  viewport_->update();
}

void MainWindow::report_load_error(const QString& title, const QString& message) {
  status(tr("Could not open the file"));
  emit load_failed(message);
  // Window-modal but not blocking: what is already open stays usable behind it.
  if (isVisible() && error_dialogs_) {
    auto* box = new QMessageBox(QMessageBox::Warning, title, message, QMessageBox::Ok, this);
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  }
}

void MainWindow::show_sensors(const Take& take, const TakeEntry* entry) {
  std::vector<SceneSensor> sensors;
  if (take.skeleton) {
    for (const auto& stream : take.sensors) {
      SceneSensor s;
      s.joint = take.skeleton->find(stream.site);
      s.stream = stream;
      if (entry)
        for (const auto& e : entry->sensors)
          if (e.name == stream.name) {
            s.joint = take.skeleton->find(e.site);
            s.orientation = e.orientation;
            s.offset_s = e.sync.offset_s;
            s.rate_ratio = e.sync.rate_ratio;
          }
      if (s.joint >= 0) sensors.push_back(std::move(s));
    }
  }
  scene_->set_sensors(std::move(sensors));
  viewport_->update();
}

bool MainWindow::confirm_discard(const QString& what) {
  if (!doc_->is_open() || doc_->undo_stack()->isClean()) return true;
  QMessageBox::StandardButton answer = QMessageBox::Cancel;
  if (unsaved_prompt_) {
    answer = unsaved_prompt_(what);
  } else if (error_dialogs_) {
    answer = QMessageBox::question(this, tr("Unsaved changes"),
                                   tr("%1 has changes that are not saved. Save them before %2?")
                                       .arg(QString::fromStdString(doc_->project().path.filename().string()), what),
                                   QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  }
  if (answer == QMessageBox::Discard) return true;
  if (answer != QMessageBox::Save) return false;
  QString error;
  if (doc_->save(&error)) return true;
  report_load_error(tr("Save project"), error);  // not saved: stay, nothing is lost
  return false;
}

void MainWindow::set_error_dialogs(bool on) {
  error_dialogs_ = on;
  project_->set_dialogs(on);
  takes_->set_dialogs(on);
}

LabelTrack* MainWindow::label_track() const { return labels_->track(); }

void MainWindow::start_site_pick(int take, int sensor) {
  const Project& p = doc_->project();
  if (take < 0 || take >= static_cast<int>(p.takes.size()) || sensor < 0 ||
      sensor >= static_cast<int>(p.takes[ix(take)].sensors.size()))
    return;
  if (take != current_take_ || !take_) select(take, sensor);  // its joints must be on screen
  pick_take_ = take;
  pick_sensor_ = sensor;
  viewport_->setCursor(Qt::CrossCursor);
  status(tr("Click the joint %1 was worn at (Esc cancels)")
             .arg(QString::fromStdString(p.takes[ix(take)].sensors[ix(sensor)].name)));
}

std::string MainWindow::joint_at(const QPointF& at, double radius) const {
  if (!take_ || !take_->skeleton || showing_live_ || showing_playback_) return {};
  const Skeleton& sk = *take_->skeleton;
  const std::vector<Eigen::Vector3d> points = scene_->visible_points();
  const std::vector<std::string> sites = sensor_sites(*take_);
  std::string best;
  double best_d = radius;
  for (int j = 0; j < sk.size() && j < static_cast<int>(points.size()); ++j) {
    const std::string& name = sk.joints[ix(j)].name;
    if (std::find(sites.begin(), sites.end(), name) == sites.end()) continue;
    const Eigen::Vector3d& w = points[ix(j)];
    const QPointF px = viewport_->project(w.x(), w.y(), w.z());
    const double d = std::hypot(px.x() - at.x(), px.y() - at.y());
    if (d <= best_d) {
      best_d = d;
      best = name;
    }
  }
  return best;
}

void MainWindow::on_viewport_click(const QPointF& at) {
  if (pick_take_ < 0) return;
  const int t = std::exchange(pick_take_, -1), s = std::exchange(pick_sensor_, -1);
  viewport_->unsetCursor();
  if (t != current_take_ || t >= static_cast<int>(doc_->project().takes.size())) {
    status(tr("Site not set: another take is shown now"));
    return;
  }
  const std::string joint = joint_at(at);
  if (joint.empty()) {
    status(tr("Site not set: no joint there (right-click the sensor to pick again, or choose from its list)"));
    return;
  }
  doc_->set_sensor_site(t, s, joint);
}

void MainWindow::keyPressEvent(QKeyEvent* event) {
  if (event->key() == Qt::Key_Escape && pick_take_ >= 0) {
    pick_take_ = pick_sensor_ = -1;
    viewport_->unsetCursor();
    status(tr("Site not changed"));
    return;
  }
  QMainWindow::keyPressEvent(event);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  const auto urls = event->mimeData()->urls();
  if (std::any_of(urls.begin(), urls.end(), [](const QUrl& u) { return u.isLocalFile(); }))
    event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& u : event->mimeData()->urls())
    if (u.isLocalFile()) paths << u.toLocalFile();
  if (paths.isEmpty()) return;
  event->acceptProposedAction();
  const bool project_file = paths.size() == 1 && paths.front().endsWith(QStringLiteral(".mgproj"), Qt::CaseInsensitive);
  if (doc_->is_open() && !project_file)
    project_->import_paths(paths);
  else
    open_file(paths.front());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!confirm_discard(tr("closing"))) {
    event->ignore();
    return;
  }
  QSettings settings;  // the layout, for the next run (restore_layout)
  settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
  settings.setValue(QStringLiteral("window/state"), saveState());
  event->accept();
}

void MainWindow::restore_layout() {
  const QSettings settings;
  restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
  if (!doc_->is_open())  // the project docks wait for a project, whatever the last layout
    for (auto* dock : findChildren<QDockWidget*>())
      if (dock->objectName() != QStringLiteral("takes") && dock->objectName() != QStringLiteral("signal")) dock->hide();
}

QStringList MainWindow::recent_projects() {
  return QSettings().value(QStringLiteral("recent/projects")).toStringList();
}

void MainWindow::remember_project(const QString& path) {
  QStringList list = recent_projects();
  const QString full = QFileInfo(path).absoluteFilePath();
  list.removeAll(full);
  list.prepend(full);
  while (list.size() > kRecentProjects) list.removeLast();
  QSettings().setValue(QStringLiteral("recent/projects"), list);
}

void MainWindow::fill_recent_menu() {
  recent_menu_->clear();
  const QStringList list = recent_projects();
  for (const QString& path : list) {
    const QFileInfo info(path);
    QAction* a =
        recent_menu_->addAction(info.exists() ? info.fileName() : tr("%1 (moved or deleted)").arg(info.fileName()),
                                this, [this, path]() { open_file(path); });
    a->setToolTip(path);
    a->setStatusTip(path);
    a->setEnabled(info.exists());
  }
  if (list.isEmpty()) recent_menu_->addAction(tr("No project opened yet"))->setEnabled(false);
  recent_menu_->addSeparator();
  recent_menu_->addAction(tr("Clear the list"), this, []() { QSettings().remove(QStringLiteral("recent/projects")); })
      ->setEnabled(!list.isEmpty());
}

bool MainWindow::approve_outside(const QString& project, const std::vector<ReferencedFile>& outside) {
  QStringList files;
  for (const auto& f : outside)
    files << tr("%1  (%2)")
                 .arg(QString::fromStdString(text::sanitize_utf8(f.path.string())),
                      QString::fromStdString(text::sanitize_utf8(f.role)));
  // Remembered per project file, with the list it was allowed for: a changed list asks again.
  QSettings settings;
  const QString key =
      QStringLiteral("trusted_projects/") +
      QString::fromLatin1(
          QCryptographicHash::hash(QFileInfo(project).absoluteFilePath().toUtf8(), QCryptographicHash::Sha256).toHex());
  const QString allowed = files.join(QLatin1Char('\n'));
  if (settings.value(key).toString() == allowed) return true;
  bool yes = false;
  if (outside_prompt_) {
    yes = outside_prompt_(project, files);
  } else if (error_dialogs_) {
    QMessageBox box(QMessageBox::Warning, tr("Open project"),
                    tr("%1 reads %n file(s) outside its folder. Open it only if you expect them:", nullptr,
                       static_cast<int>(files.size()))
                        .arg(QFileInfo(project).fileName()),
                    QMessageBox::Open | QMessageBox::Cancel, this);
    box.setInformativeText(files.mid(0, 12).join(QLatin1Char('\n')) +
                           (files.size() > 12 ? tr("\n... and %1 more").arg(files.size() - 12) : QString()));
    box.setDefaultButton(QMessageBox::Cancel);
    yes = box.exec() == QMessageBox::Open;
  } else {
    std::fprintf(stderr, "%s reads files outside its folder:\n%s\n", qPrintable(project), qPrintable(allowed));
    return true;
  }
  if (yes) settings.setValue(key, allowed);
  return yes;
}

void MainWindow::open_project(const QString& path) {
  if (!confirm_discard(tr("opening %1").arg(QFileInfo(path).fileName()))) {
    status(tr("Kept the open project (its changes are not saved)"));
    return;
  }
  QString error;
  if (!doc_->open(path, &error,
                  [&](const std::vector<ReferencedFile>& outside) { return approve_outside(path, outside); })) {
    if (error.isEmpty())
      status(tr("Did not open %1: it reads files outside its folder").arg(QFileInfo(path).fileName()));
    else
      report_load_error(tr("Open project"), error);
    return;
  }
  pending_ = {};
  current_take_ = -1;
  setWindowTitle(tr("%1 - Motion Graph Studio").arg(QFileInfo(path).fileName()));
  remember_project(path);
  emit project_opened();
  if (doc_->graph_loading()) status(tr("Reading the motion graph..."));
  if (!doc_->project().takes.empty()) select(0, 0);
}

void MainWindow::select(int t, int s) {
  Pending what;
  what.take = t;
  what.sensor = s;
  show_pending(what);
}

void MainWindow::on_take_ready(int t) {
  if (t == pending_.take) show_pending(pending_);
}

void MainWindow::show_pending(Pending what) {
  const int t = what.take;
  if (!doc_->is_open() || t < 0 || t >= static_cast<int>(doc_->project().takes.size())) return;
  const TakeEntry& entry = doc_->project().takes[ix(t)];
  const auto take = doc_->loaded_take(t);
  if (!take) {  // imported on a worker first; on_take_ready comes back here
    pending_ = what;
    status(tr("Loading %1...").arg(QString::fromStdString(entry.name)));
    doc_->request_take(t);
    return;
  }
  pending_ = {};
  const bool other = t != current_take_ || take.get() != take_.get();
  if (other) {
    show_take(take, QString::fromStdString(take->name));
    show_sensors(*take, &entry);
  }
  current_take_ = t;
  if (other) labels_->show_take(t, take->frames());
  takes_->show_sensor(t, what.sensor);
  const auto g = doc_->graph();
  if (g && what.frame >= 0) {
    set_playing(false);
    set_frame(g->take_frame(what.frame, take_->rate_hz()).frame);
  }
  if (what.pair_i >= 0) draw_pair(what.pair_i, what.pair_j);
  if (other) emit take_loaded();
}

BuildDialog* MainWindow::open_build_dialog() {
  if (!doc_->is_open()) {
    status(tr("Open a project first (File > Open)"));
    return nullptr;
  }
  if (!build_dialog_) {
    build_dialog_ = new BuildDialog(doc_, this);
    build_dialog_->setAttribute(Qt::WA_DeleteOnClose);
    connect(build_dialog_, &QObject::destroyed, this, [this]() { build_dialog_ = nullptr; });
    connect(build_dialog_, &BuildDialog::built, graph_dock_, &QDockWidget::raise);  // show what was built
  }
  build_dialog_->set_quantile(graph_->distance_view()->quantile());
  build_dialog_->show();
  build_dialog_->raise();
  return build_dialog_;
}

bool MainWindow::start_playback(int take, const SearchSettings& settings) {
  QString why;
  set_playing(false);
  if (playback_->start(take, settings, &why)) return true;
  status(why);
  return false;
}

int MainWindow::global_frame() const {
  const auto g = doc_->graph();
  if (!g || !take_ || current_take_ < 0) return -1;
  return g->global_frame(doc_->project().takes[ix(current_take_)].name, scene_->frame(), take_->rate_hz());
}

// Shows global frame `frame` in the project take it comes from (imported first if need be);
// with `pair_j` >= 0 the poses of the windows at `frame` and `pair_j` are overlaid too.
void MainWindow::select_global_frame(int frame, int pair_j) {
  const auto g = doc_->graph();
  if (!g) return;
  const TakeFrame at = g->take_frame(frame, 0);
  if (at.take < 0) return;
  const TakeEntry* entry = doc_->project().find(g->takes[ix(at.take)].name);
  if (!entry) return;
  Pending what;
  what.take = static_cast<int>(entry - doc_->project().takes.data());
  what.sensor = std::max(takes_->sensor(), 0);
  what.frame = frame;
  if (pair_j >= 0) {
    what.pair_i = frame;
    what.pair_j = pair_j;
  }
  show_pending(what);
}

bool MainWindow::show_pair(int i, int j) {
  const auto& b = doc_->built();
  if (!b.database || !b.engine) {
    status(tr("The takes of the graph are still loading"));
    return false;
  }
  if (!b.engine->valid(i) || !b.engine->valid(j)) return false;
  select_global_frame(i, j);
  return true;
}

void MainWindow::draw_pair(int i, int j) {
  const auto& b = doc_->built();
  if (!b.database || !b.engine || !b.engine->valid(i) || !b.engine->valid(j)) return;
  const Database& db = *b.database;
  const Alignment t = b.engine->pair(i, j);
  std::vector<Eigen::Vector3d> pa, pb;
  for (int p = 0; p < db.point_count(); ++p) {
    pa.push_back(db.point(i, p).cast<double>());
    pb.push_back(apply_alignment(t, db.point(j, p).cast<double>()));
  }
  scene_->set_overlay(pa, pb, db.point_bones(db.take_of(i)));
  viewport_->update();
  status(tr("Frames %1 and %2: D = %3, window %4 aligned by %5 deg")
             .arg(i)
             .arg(j)
             .arg(t.distance, 0, 'g', 4)
             .arg(b.engine->window())
             .arg(t.theta * 180 / M_PI, 0, 'f', 1));
}

void MainWindow::show_candidate(int shown, int candidate) {
  if (!showing_playback_) return;
  set_playing(false);
  const auto& b = doc_->built();
  if (!b.engine || !b.engine->valid(shown) || !b.engine->valid(candidate)) {
    status(tr("Frame %1 has no full window to align with").arg(candidate));
    return;
  }
  draw_pair(shown, candidate);  // the frame the clip shows in cyan, the candidate in magenta
}

void MainWindow::set_frame(int frame) {
  if (scene_->frames() == 0) return;
  if (showing_playback_ && scene_->has_overlay()) scene_->clear_overlay();  // a candidate's pose, left behind
  scene_->set_frame(frame);
  if (slider_->value() != scene_->frame()) {
    const QSignalBlocker block(slider_);
    slider_->setValue(scene_->frame());
  }
  update_frame_label();
  labels_->track()->set_cursor(take_ ? scene_->frame() : -1);
  viewport_->update();
  if (take_) takes_->plot()->set_cursor(scene_->frame() / scene_->rate_hz());
  graph_->set_cursor(global_frame());
  playback_->show_frame(showing_playback_ ? scene_->frame() : -1);
}

void MainWindow::set_playing(bool on) {
  if (on == playing() || (on && scene_->frames() < 2)) return;
  if (on) {
    scene_->clear_overlay();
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
  const auto advanced = static_cast<long long>(clock_.elapsed() * scene_->rate_hz() * speed_ / 1000.0);
  const int n = scene_->frames();
  set_frame(static_cast<int>((play_start_frame_ + advanced) % n));  // loops
}

void MainWindow::update_frame_label() {
  if (showing_live_) {
    frame_label_->setText(tr("live"));
    return;
  }
  if (scene_->frames() == 0) {
    frame_label_->setText(tr("no take"));
    return;
  }
  frame_label_->setText(tr("frame %1 / %2   %3 s")
                            .arg(scene_->frame() + 1)
                            .arg(scene_->frames())
                            .arg(scene_->frame() / scene_->rate_hz(), 0, 'f', 2));
}

bool MainWindow::export_review(const QString& path, QString* error) {
  // Stills are rendered on this thread (OpenGL), a transition at a time between events: the
  // window stays live and Cancel is honoured.
  QProgressDialog dialog(tr("Rendering the worst transitions' stills..."), tr("Cancel"), 0, 1, this);
  dialog.setWindowModality(Qt::WindowModal);
  dialog.setMinimumDuration(300);
  const bool ok = review_->export_review(path, error, [&](int done, int total) {
    dialog.setMaximum(total);
    dialog.setValue(done);
    QCoreApplication::processEvents();
    return !dialog.wasCanceled();
  });
  if (ok) status(tr("Review exported to %1").arg(path));
  return ok;
}

}  // namespace mg::editor
