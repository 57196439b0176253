#include "editor/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSlider>
#include <QStatusBar>
#include <QStyle>
#include <QToolButton>
#include <QVBoxLayout>
#include <cmath>
#include <map>

#include <QDockWidget>
#include <QHeaderView>
#include <QTreeWidget>
#include <QUndoStack>

#include "core/graph/graph_build.h"
#include "editor/controllers/evaluation_controller.h"
#include "editor/document/document.h"
#include "editor/jobs/evaluation_job.h"
#include "editor/jobs/load_take_job.h"
#include "editor/jobs/playback_job.h"
#include "editor/viewport/take_scene.h"
#include "editor/viewport/vtk_viewport.h"
#include "editor/views/build_dialog.h"
#include "editor/views/distance_view.h"
#include "editor/views/evaluation_view.h"
#include "editor/views/graph_view.h"
#include "editor/views/playback_panel.h"
#include "editor/views/signal_plot.h"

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

  // Project views: the take browser on the left, the signal plot below the timeline.
  doc_ = new Document(this);
  browser_ = new QTreeWidget(this);
  browser_->setHeaderLabels({tr("Take / sensor"), tr("Sync")});
  browser_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  add_dock(this, tr("Takes"), "takes", browser_, Qt::LeftDockWidgetArea);
  plot_ = new SignalPlot(this);
  auto* plot_dock = add_dock(this, tr("Sensor signal"), "signal", plot_, Qt::BottomDockWidgetArea);
  // Graph views: the graph on the timelines beside the signal plot, the distance matrix right.
  graph_view_ = new GraphView(this);
  auto* graph_dock = graph_dock_ =
      add_dock(this, tr("Motion graph"), "graph", graph_view_, Qt::BottomDockWidgetArea, plot_dock);
  distance_view_ = new DistanceView(this);
  auto* distance_dock = add_dock(this, tr("Distance matrix"), "distance", distance_view_, Qt::RightDockWidgetArea);
  // Playback through the graph, beside the distance matrix.
  playback_panel_ = new PlaybackPanel(this);
  auto* playback_dock =
      add_dock(this, tr("Playback"), "playback", scrolled(playback_panel_), Qt::RightDockWidgetArea, distance_dock);
  distance_dock->raise();
  playback_job_ = new PlaybackJob(this);
  connect(playback_panel_, &PlaybackPanel::play_requested, this, [this](int take, const SearchSettings& settings) {
    doc_->set_search_settings(settings);  // what is played with is what the project stores
    start_playback(take, settings);
  });
  auto show_search = [this]() { playback_panel_->set_settings(doc_->project().search); };
  connect(doc_, &Document::project_opened, this, show_search);
  connect(doc_, &Document::settings_changed, this, show_search);
  connect(playback_panel_, &PlaybackPanel::cancel_requested, playback_job_, &PlaybackJob::cancel);
  connect(playback_job_, &PlaybackJob::progress, this, [this](double f) { playback_panel_->set_busy(true, f); });
  connect(playback_job_, &PlaybackJob::failed, this, [this](const QString& m) {
    playback_panel_->set_busy(false);
    playback_panel_->show_step(m);
    statusBar()->showMessage(m);
  });
  connect(playback_job_, &PlaybackJob::finished, this, [this](std::shared_ptr<const Playback> p) {
    playback_panel_->set_busy(false);
    playback_ = std::move(p);
    playback_edges_.clear();
    for (const auto& f : playback_->walk)
      if (playback_edges_.empty() || playback_edges_.back() != f.clip) playback_edges_.push_back(f.clip);
    auto take = std::make_shared<Take>();
    take->name = "playback";
    take->format = "bvh";
    take->skeleton = playback_->skeleton;
    take->motion = playback_->motion;
    playback_take_ = take;
    current_take_ = -1;
    show_take(take, tr("Playback through the graph"));
    set_playing(true);
  });
  // The evaluation report, beside them (its controller owns the view and the job).
  evaluation_ = new EvaluationController(doc_, this);
  auto* evaluation_dock = add_dock(this, tr("Evaluation"), "evaluation", scrolled(evaluation_->view()),
                                   Qt::RightDockWidgetArea, playback_dock);
  distance_dock->raise();
  // The graph views belong to projects: hidden until one is open.
  graph_dock->hide();
  distance_dock->hide();
  playback_dock->hide();
  evaluation_dock->hide();
  connect(this, &MainWindow::project_opened, this, [this, graph_dock, distance_dock, playback_dock, evaluation_dock]() {
    graph_dock->show();
    distance_dock->show();
    playback_dock->show();
    evaluation_dock->show();
    fill_playback_takes();
  });
  connect(doc_, &Document::graph_changed, this, &MainWindow::on_graph_changed);
  connect(doc_, &Document::graph_error, this, [this](const QString& m) { report_load_error(tr("Motion graph"), m); });
  connect(doc_, &Document::database_ready, this, [this]() {
    statusBar()->showMessage(tr("Graph ready for editing"));
    playback_panel_->set_ready(doc_->graph() && doc_->built().database);
  });
  connect(distance_view_->canvas(), &DistanceCanvas::candidate_activated, this,
          [this](int i, int j) { show_pair(i, j); });
  connect(graph_view_, &GraphView::node_selected, this, [this](int v) {
    const auto g = doc_->graph();
    if (!g || v < 0) return;
    scene_->clear_overlay();
    select_global_frame(g->node(v).frame);
    statusBar()->showMessage(graph_view_->describe_node(v));
  });
  connect(graph_view_, &GraphView::edge_selected, this, [this](int e) {
    const auto g = doc_->graph();
    if (!g || e < 0) return;
    const auto& edge = g->edge(e);
    statusBar()->showMessage(graph_view_->describe_edge(e));
    if (edge.kind == EdgeKind::transition) {
      show_pair(edge.source, edge.target);
    } else {
      scene_->clear_overlay();
      select_global_frame(edge.kind == EdgeKind::clip ? edge.first : g->node(edge.from).frame);
    }
  });
  connect(graph_view_, &GraphView::delete_requested, this, [this](int e) {
    QString error;
    if (!doc_->delete_transition(e, &error)) graph_edit_failed(error);
  });
  connect(graph_view_, &GraphView::merge_requested, this, [this](std::vector<int> nodes) {
    QString error;
    if (!doc_->merge_nodes(nodes, &error)) graph_edit_failed(error);
  });
  connect(graph_view_, &GraphView::default_pose_requested, this, [this]() {
    const auto g = doc_->graph();
    const int f = global_frame();
    if (!g || f < 0) return graph_edit_failed(tr("Show a take of the graph first."));
    auto poses = g->params.default_poses;
    poses.push_back(f);
    QString error;
    if (!doc_->set_default_poses(poses, &error)) graph_edit_failed(error);
  });
  connect(graph_view_, &GraphView::rebuild_rings_requested, this, [this]() {
    const auto g = doc_->graph();
    QString error;
    if (g && !doc_->set_default_poses(g->params.default_poses, &error)) graph_edit_failed(error);
  });
  connect(browser_, &QTreeWidget::itemSelectionChanged, this, &MainWindow::on_browser_selection);
  connect(plot_, &SignalPlot::offset_dragged, this, [this](double o) {
    if (current_take_ >= 0 && current_sensor_ >= 0) doc_->set_sync_offset(current_take_, current_sensor_, o);
  });
  connect(doc_, &Document::sync_changed, this, [this](int t, int s) {
    update_sensor_item(t, s);
    if (t == current_take_ && take_) show_sensors(*take_, &doc_->project().takes[static_cast<std::size_t>(t)]);
    if (t == current_take_ && s == current_sensor_)
      plot_->set_offset(
          doc_->project().takes[static_cast<std::size_t>(t)].sensors[static_cast<std::size_t>(s)].sync.offset_s);
  });
  loader_ = new LoadTakeJob(this);
  connect(loader_, &LoadTakeJob::loaded, this, &MainWindow::on_loaded);
  connect(loader_, &LoadTakeJob::failed, this,
          [this](const QString& message, const QString&) { report_load_error(tr("Open take"), message); });
  connect(play_, &QToolButton::clicked, this, [this]() { set_playing(!playing()); });
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    if (!playing()) set_frame(v);
  });
  connect(&timer_, &QTimer::timeout, this, &MainWindow::on_tick);
  connect(viewport_, &VtkViewport::gl_failed, this, [this](const QString& m) { statusBar()->showMessage(m); });

  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open take or project..."), this, &MainWindow::choose_file);
  open->setShortcut(QKeySequence::Open);
  QAction* save = file->addAction(tr("&Save project"), this, [this]() {
    QString error;
    if (!doc_->is_open()) return;
    if (doc_->save(&error))
      statusBar()->showMessage(tr("Saved %1").arg(QString::fromStdString(doc_->project().path.string())));
    else
      QMessageBox::warning(this, tr("Save project"), error);
  });
  save->setShortcut(QKeySequence::Save);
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
  QMenu* graph = menuBar()->addMenu(tr("&Graph"));
  QAction* build = graph->addAction(tr("&Build motion graph..."), this, [this]() { open_build_dialog(); });
  build->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_B));
  QAction* removed =
      graph->addAction(tr("Show &removed elements"), this, [this](bool on) { graph_view_->set_show_removed(on); });
  removed->setCheckable(true);
  removed->setChecked(true);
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

EvaluationView* MainWindow::evaluation_view() const { return evaluation_->view(); }
EvaluationJob* MainWindow::evaluation_job() const { return evaluation_->job(); }

void MainWindow::choose_file() {
  const QString path = QFileDialog::getOpenFileName(
      this, tr("Open take"), {}, tr("Takes and projects (*.mgproj *.bvh *.amc *.asf *.c3d *.csv);;All files (*)"));
  if (!path.isEmpty()) open_file(path);
}

void MainWindow::open_file(const QString& path) {
  set_playing(false);
  if (path.endsWith(QStringLiteral(".mgproj"), Qt::CaseInsensitive)) {
    open_project(path);
    return;
  }
  statusBar()->showMessage(tr("Loading %1...").arg(QFileInfo(path).fileName()));
  loader_->start(path);
}

void MainWindow::on_loaded(std::shared_ptr<const Take> take, const QString& path) {
  show_take(take, QFileInfo(path).fileName());
  show_sensors(*take, nullptr);
}

void MainWindow::show_take(std::shared_ptr<const Take> take, const QString& title) {
  take_ = std::move(take);
  scene_->set_take(*take_);
  {
    const QSignalBlocker block(slider_);
    slider_->setRange(0, std::max(0, scene_->frames() - 1));
    slider_->setValue(0);
  }
  slider_->setEnabled(scene_->frames() > 1);
  play_->setEnabled(scene_->frames() > 1);
  setWindowTitle(tr("%1 - Motion Graph Studio").arg(title));
  QString what;
  if (take_->skeleton) what = tr("%1 joints").arg(take_->skeleton->joint_count());
  if (take_->markers)
    what += (what.isEmpty() ? QString() : QStringLiteral(", ")) + tr("%1 markers").arg(take_->markers->markers());
  statusBar()->showMessage(
      tr("%1: %2 frames at %3 Hz, %4").arg(title).arg(take_->frames()).arg(take_->rate_hz(), 0, 'g', 4).arg(what));
  update_frame_label();
  update_playback_step();
  viewport_->update();
  emit take_loaded();
}

void MainWindow::report_load_error(const QString& title, const QString& message) {
  statusBar()->showMessage(tr("Could not open the file"));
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

void MainWindow::closeEvent(QCloseEvent* event) {
  if (confirm_discard(tr("closing")))
    event->accept();
  else
    event->ignore();
}

void MainWindow::open_project(const QString& path) {
  if (!confirm_discard(tr("opening %1").arg(QFileInfo(path).fileName()))) {
    statusBar()->showMessage(tr("Kept the open project (its changes are not saved)"));
    return;
  }
  QString error;
  if (!doc_->open(path, &error)) {
    report_load_error(tr("Open project"), error);
    return;
  }
  setWindowTitle(tr("%1 - Motion Graph Studio").arg(QFileInfo(path).fileName()));
  fill_browser();
  emit project_opened();
  if (!doc_->project().takes.empty()) select(0, 0);
}

void MainWindow::fill_browser() {
  const QSignalBlocker block(browser_);
  browser_->clear();
  const Project& p = doc_->project();
  for (std::size_t t = 0; t < p.takes.size(); ++t) {
    auto* item = new QTreeWidgetItem(browser_, {QString::fromStdString(p.takes[t].name)});
    QStringList labels;
    for (const auto& l : p.takes[t].labels)
      if (!labels.contains(QString::fromStdString(l.name))) labels << QString::fromStdString(l.name);
    item->setText(1, labels.join(QStringLiteral(", ")));
    item->setData(0, Qt::UserRole, static_cast<int>(t));
    item->setData(0, Qt::UserRole + 1, -1);
    for (std::size_t s = 0; s < p.takes[t].sensors.size(); ++s) {
      auto* child = new QTreeWidgetItem(item);
      child->setData(0, Qt::UserRole, static_cast<int>(t));
      child->setData(0, Qt::UserRole + 1, static_cast<int>(s));
    }
    for (std::size_t s = 0; s < p.takes[t].sensors.size(); ++s)
      update_sensor_item(static_cast<int>(t), static_cast<int>(s));
  }
  browser_->expandAll();
}

void MainWindow::update_sensor_item(int t, int s) {
  QTreeWidgetItem* take_item = browser_->topLevelItem(t);
  if (!take_item || s < 0 || s >= take_item->childCount()) return;
  const SensorEntry& e = doc_->project().takes[static_cast<std::size_t>(t)].sensors[static_cast<std::size_t>(s)];
  QTreeWidgetItem* item = take_item->child(s);
  item->setText(0, QStringLiteral("%1 @ %2").arg(QString::fromStdString(e.name), QString::fromStdString(e.site)));
  const char* source = e.sync.source == SensorSync::Source::manual      ? "manual"
                       : e.sync.source == SensorSync::Source::automatic ? "auto"
                                                                        : "not synchronised";
  item->setText(1, tr("%1 s (%2, confidence %3)")
                       .arg(e.sync.offset_s, 0, 'f', 3)
                       .arg(QString::fromLatin1(source))
                       .arg(e.sync.confidence, 0, 'f', 2));
}

void MainWindow::on_browser_selection() {
  const auto items = browser_->selectedItems();
  if (items.isEmpty()) return;
  const int t = items.front()->data(0, Qt::UserRole).toInt();
  const int s = items.front()->data(0, Qt::UserRole + 1).toInt();
  select(t, s < 0 ? 0 : s);
}

void MainWindow::select(int t, int s) {
  if (!doc_->is_open()) return;
  std::shared_ptr<const Take> take;
  try {
    take = doc_->take(t);
  } catch (const std::exception& e) {
    statusBar()->showMessage(QString::fromUtf8(e.what()));
    emit load_failed(QString::fromUtf8(e.what()));
    return;
  }
  if (!take) return;
  const TakeEntry& entry = doc_->project().takes[static_cast<std::size_t>(t)];
  if (t != current_take_) {
    show_take(take, QString::fromStdString(take->name));
    show_sensors(*take, &entry);
  }
  current_take_ = t;
  current_sensor_ = s >= 0 && s < static_cast<int>(entry.sensors.size()) ? s : -1;
  if (current_sensor_ < 0) {
    plot_->clear();
    return;
  }
  const SensorEntry& se = entry.sensors[static_cast<std::size_t>(current_sensor_)];
  const SensorStream* measured = nullptr;
  for (const auto& stream : take->sensors)
    if (stream.name == se.name) measured = &stream;
  try {
    const auto reference = doc_->virtual_sensor(t, current_sensor_);
    if (measured && reference)
      plot_->set_signals(*measured, *reference, se.sync.offset_s, se.sync.rate_ratio);
    else
      plot_->clear();
  } catch (const std::exception& e) {
    plot_->clear();
    statusBar()->showMessage(QString::fromUtf8(e.what()));
  }
}

BuildDialog* MainWindow::open_build_dialog() {
  if (!doc_->is_open()) {
    statusBar()->showMessage(tr("Open a project first (File > Open)"));
    return nullptr;
  }
  if (!build_dialog_) {
    build_dialog_ = new BuildDialog(doc_, this);
    build_dialog_->setAttribute(Qt::WA_DeleteOnClose);
    connect(build_dialog_, &QObject::destroyed, this, [this]() { build_dialog_ = nullptr; });
    connect(build_dialog_, &BuildDialog::built, graph_dock_, &QDockWidget::raise);  // show what was built
  }
  build_dialog_->set_quantile(distance_view_->quantile());
  build_dialog_->show();
  build_dialog_->raise();
  return build_dialog_;
}

void MainWindow::graph_edit_failed(const QString& message) {
  statusBar()->showMessage(message);
  emit load_failed(message);
}

void MainWindow::on_graph_changed(GraphChange what) {
  graph_view_->set_graph(doc_->graph());
  playback_panel_->set_ready(doc_->graph() && doc_->built().database);
  const auto& b = doc_->built();
  if (has(what, GraphChange::distances)) {
    if (b.scan && b.database) {
      std::vector<int> starts;
      for (const auto& t : b.database->takes) starts.push_back(t.first);
      distance_view_->set_data(b.scan, b.engine, starts);
    } else {
      distance_view_->clear();
    }
  }
  graph_view_->set_cursor(global_frame());
}

void MainWindow::fill_playback_takes() {
  QStringList names;
  std::vector<int> indices;
  const Project& p = doc_->project();
  for (std::size_t t = 0; t < p.takes.size(); ++t)
    if (!p.takes[t].sensors.empty() || !p.takes[t].sensor.empty()) {
      names << QString::fromStdString(p.takes[t].name);
      indices.push_back(static_cast<int>(t));
    }
  playback_panel_->set_takes(names, indices);
}

bool MainWindow::start_playback(int take, const SearchSettings& settings) {
  const auto graph = doc_->graph();
  const auto db = doc_->built().database;
  if (!graph || !db) {
    statusBar()->showMessage(tr("Build the motion graph first (its database is needed to play through it)."));
    return false;
  }
  if (playback_job_->running() || take < 0 || take >= static_cast<int>(doc_->project().takes.size())) return false;
  set_playing(false);
  playback_panel_->set_busy(true, 0);
  playback_panel_->show_step(tr("Searching and synthesizing..."));
  playback_job_->start(doc_->project().takes[static_cast<std::size_t>(take)], graph, db, settings);
  return true;
}

void MainWindow::update_playback_step() {
  const bool on = playback_ && take_ && take_ == playback_take_;
  if (!on) {
    if (!graph_view_->walk().empty()) graph_view_->set_walk({});
    return;
  }
  const auto g = doc_->graph();
  const int i = std::clamp(scene_->frame(), 0, static_cast<int>(playback_->walk.size()) - 1);
  const PlayedFrame& f = playback_->walk[static_cast<std::size_t>(i)];
  graph_view_->set_walk(playback_edges_, f.clip);
  graph_view_->set_cursor(f.frame);
  QString labels;
  if (g && f.clip >= 0 && f.clip < static_cast<int>(g->edges.size())) {
    QStringList l;
    for (const auto& name : g->edge(f.clip).labels) l << QString::fromStdString(name);
    labels = g->edge(f.clip).ring ? tr("default pose") : l.join(QStringLiteral(", "));
  }
  playback_panel_->show_step(tr("clip %1 (%2)\nnode %3\nd_min %4   threshold %5")
                                 .arg(f.clip)
                                 .arg(labels.isEmpty() ? tr("no label") : labels)
                                 .arg(f.node)
                                 .arg(std::isfinite(f.d_min) ? QString::number(f.d_min, 'g', 3) : tr("none yet"))
                                 .arg(f.threshold, 0, 'g', 3));
}

int MainWindow::global_frame() const {
  const auto g = doc_->graph();
  if (!g || !take_ || current_take_ < 0) return -1;
  const std::string& name = doc_->project().takes[static_cast<std::size_t>(current_take_)].name;
  for (const auto& t : g->takes)
    if (t.name == name) {
      const double rate = take_->rate_hz() > 0 ? take_->rate_hz() : g->rate_hz;
      return t.first + std::clamp(static_cast<int>(std::lround(scene_->frame() * g->rate_hz / rate)), 0, t.frames - 1);
    }
  return -1;
}

void MainWindow::select_global_frame(int frame) {
  const auto g = doc_->graph();
  if (!g) return;
  const int t = g->take_of(std::clamp(frame, 0, std::max(0, g->takes.back().first + g->takes.back().frames - 1)));
  if (t < 0) return;
  const auto& gt = g->takes[static_cast<std::size_t>(t)];
  const auto& takes = doc_->project().takes;
  for (std::size_t i = 0; i < takes.size(); ++i)
    if (takes[i].name == gt.name) {
      set_playing(false);
      select(static_cast<int>(i), current_sensor_ < 0 ? 0 : current_sensor_);
      if (!take_) return;
      const double rate = take_->rate_hz() > 0 ? take_->rate_hz() : g->rate_hz;
      set_frame(static_cast<int>(std::lround((frame - gt.first) * rate / g->rate_hz)));
      return;
    }
}

bool MainWindow::show_pair(int i, int j) {
  const auto& b = doc_->built();
  if (!b.database || !b.engine) {
    statusBar()->showMessage(tr("The takes of the graph are still loading"));
    return false;
  }
  const Database& db = *b.database;
  if (!b.engine->valid(i) || !b.engine->valid(j)) return false;
  select_global_frame(i);
  const Alignment t = b.engine->pair(i, j);
  std::vector<Eigen::Vector3d> pa, pb;
  for (int p = 0; p < db.point_count(); ++p) {
    pa.push_back(db.point(i, p).cast<double>());
    pb.push_back(apply_alignment(t, db.point(j, p).cast<double>()));
  }
  // Bones between the distance points: each point joins its nearest ancestor that is one.
  std::vector<std::pair<int, int>> bones;
  const auto& take = db.takes[static_cast<std::size_t>(db.take_of(i))];
  if (take.skeleton) {
    std::map<int, int> point_of_joint;
    for (int p = 0; p < db.point_count(); ++p) {
      const int jnt = take.skeleton->find(db.points[static_cast<std::size_t>(p)]);
      if (jnt >= 0) point_of_joint[jnt] = p;
    }
    for (const auto& [jnt, p] : point_of_joint) {
      for (int up = take.skeleton->joints[static_cast<std::size_t>(jnt)].parent; up >= 0;
           up = take.skeleton->joints[static_cast<std::size_t>(up)].parent)
        if (point_of_joint.count(up)) {
          bones.emplace_back(point_of_joint[up], p);
          break;
        }
    }
  }
  scene_->set_overlay(pa, pb, bones);
  viewport_->update();
  statusBar()->showMessage(tr("Frames %1 and %2: D = %3, window %4 aligned by %5 deg")
                               .arg(i)
                               .arg(j)
                               .arg(t.distance, 0, 'g', 4)
                               .arg(b.engine->window())
                               .arg(t.theta * 180 / M_PI, 0, 'f', 1));
  return true;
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
  if (take_->rate_hz() > 0) plot_->set_cursor(scene_->frame() / take_->rate_hz());
  graph_view_->set_cursor(global_frame());
  update_playback_step();
}

void MainWindow::set_playing(bool on) {
  if (on == playing() || (on && (!take_ || scene_->frames() < 2))) return;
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
  frame_label_->setText(
      tr("frame %1 / %2   %3 s").arg(scene_->frame() + 1).arg(scene_->frames()).arg(scene_->frame() / rate, 0, 'f', 2));
}

}  // namespace mg::editor
