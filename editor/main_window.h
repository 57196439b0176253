#pragma once
// The main window: the 3-D viewport with the take, a play/pause control and a frame slider.
#include <QElapsedTimer>
#include <QMainWindow>
#include <QMessageBox>
#include <QTimer>
#include <functional>
#include <memory>

#include "core/database/project.h"
#include "core/database/take.h"
#include "core/review/transition_quality.h"
#include "core/runtime/playback.h"
#include "editor/document/document.h"

class QAction;
class QDockWidget;
class QLabel;
class QMenu;
class QSlider;
class QToolButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace mg::editor {

class BuildDialog;
class DistanceView;
class EvaluationController;
class EvaluationJob;
class EvaluationView;
class GraphController;
class GraphView;
class LabelTrack;
class ReviewController;
class LabelsController;
class LiveController;
class LoadTakeJob;
class PlaybackController;
class PlaybackPanel;
class ProjectController;
class SignalPlot;
class TakeScene;
class TakesController;
class VtkViewport;

/// The window: the 3-D viewport with its timeline in the middle, the docks around it. Each dock
/// has its controller (takes and signal, graph and distances, playback, evaluation) that talks
/// to the document; the window ties what they select to what the viewport shows.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a take in the background (emits take_loaded or load_failed), or opens a project
  /// (.mgproj: emits project_opened or load_failed).
  void open_file(const QString& path);
  /// Shows take `take` of the open project, and its sensor `sensor` in the signal plot. A take
  /// not yet imported is imported on a worker first (loading() meanwhile; take_loaded or
  /// load_failed follows).
  void select(int take, int sensor = 0);
  /// A project take is being imported to be shown, or the project's graph file being read.
  bool loading() const;
  void set_frame(int frame);
  void set_playing(bool playing);
  bool playing() const { return timer_.isActive(); }
  /// Whether load errors also open a (non-blocking) message box; off for --screenshot runs.
  void set_error_dialogs(bool on);
  /// What the user answers when the open project has unsaved changes and is about to be closed
  /// or replaced: Save, Discard or Cancel. By default a question box (with dialogs off: Cancel,
  /// so that nothing is ever lost unasked); tests give their own answer.
  using UnsavedPrompt = std::function<QMessageBox::StandardButton(const QString& what)>;
  void set_unsaved_prompt(UnsavedPrompt prompt) { unsaved_prompt_ = std::move(prompt); }
  /// What the user answers, the first time a project is opened that reads files outside its
  /// folder (each listed: path and what it is for): open it or not. By default a question box;
  /// with dialogs off (screenshot runs) the files are listed on stderr and it opens. Once
  /// allowed, the same project with the same outside files opens without asking.
  using OutsidePrompt = std::function<bool(const QString& project, const QStringList& files)>;
  void set_outside_prompt(OutsidePrompt prompt) { outside_prompt_ = std::move(prompt); }
  /// The window's size and docks as they were when it was last closed (QSettings); the
  /// program calls it at start (not in screenshot runs, which must not depend on the user's).
  void restore_layout();
  /// Projects opened or created, the latest first (at most kRecentProjects; File > Open recent).
  static QStringList recent_projects();
  static constexpr int kRecentProjects = 8;
  QMenu* recent_menu() const { return recent_menu_; }
  /// True when the project may be closed: no unsaved changes, or they were saved or discarded.
  bool confirm_discard(const QString& what);
  /// File > Export review without its file dialog: the report to `path` (and the CSV beside
  /// it), with a progress dialog; false with `error` when nothing was written.
  bool export_review(const QString& path, QString* error);
  /// While a playback is shown: the pose of database frame `candidate` beside `shown` (the
  /// frame the clip on screen shows), aligned, in place of the avatar until the timeline moves.
  void show_candidate(int shown, int candidate);
  QAction* export_review_action() const { return export_review_; }

  VtkViewport* viewport() const { return viewport_; }
  TakeScene* scene() const { return scene_.get(); }
  /// The take shown, or null (none yet, or the playback's motion is shown).
  const Take* take() const { return take_.get(); }
  /// The motion synthesized by the last playback is what the viewport shows.
  bool showing_playback() const { return showing_playback_; }
  QSlider* frame_slider() const { return slider_; }
  Document* document() const { return doc_; }
  QTreeWidget* take_browser() const;
  SignalPlot* signal_plot() const;
  GraphView* graph_view() const;
  DistanceView* distance_view() const;
  PlaybackPanel* playback_panel() const;
  EvaluationView* evaluation_view() const;
  EvaluationJob* evaluation_job() const;
  /// New project, import of takes (files, folders, drops).
  ProjectController* project_controller() const { return project_; }
  /// The Live dock's controller (controllers, live mode, replay).
  LiveController* live_controller() const { return live_; }
  QDockWidget* live_dock() const { return live_dock_; }
  /// The viewport shows live mode's avatar.
  bool showing_live() const { return showing_live_; }
  /// The take browser and signal plot's controller.
  TakesController* takes_controller() const { return takes_; }
  /// The transition inspector's controller.
  ReviewController* review_controller() const { return review_; }
  GraphController* graph_controller() const { return graph_; }
  QDockWidget* transitions_dock() const { return transitions_dock_; }
  /// Showing a transition of the inspector, looping; the speed it plays at (1: the take's).
  bool showing_transition() const { return showing_transition_; }
  double play_speed() const { return speed_; }
  /// The label track under the timeline, and its controller.
  LabelsController* labels_controller() const { return labels_; }
  LabelTrack* label_track() const;
  /// Picking a sensor's site in the viewport: the next click on a joint of the take shown
  /// places sensor `sensor` of take `take` there (undoably); Escape or a click away cancels.
  void start_site_pick(int take, int sensor);
  bool picking_site() const { return pick_take_ >= 0; }
  /// The joint of the take shown drawn nearest widget point `at` of the viewport that a sensor
  /// can be worn at, within `radius` pixels; "" when none.
  std::string joint_at(const QPointF& at, double radius = 14) const;
  /// Plays project take `take`'s sensors through the graph with the search the settings name (in
  /// the background; the synthesized motion then plays in the viewport). False with a status
  /// message when there is no graph with its database yet or a playback is running.
  bool start_playback(int take, const SearchSettings& settings = {});
  /// The playback shown, or null.
  const Playback* playback() const;
  /// Opens the build dialog (not modal); returns it.
  BuildDialog* open_build_dialog();
  /// Shows the pair of windows starting at global frames i and j: the take of i at i, and both
  /// first poses overlaid with j aligned onto i (once that take is loaded). False (with a
  /// status message) before the database of the graph is loaded.
  bool show_pair(int i, int j);
  /// The global database frame shown in the viewport, or -1.
  int global_frame() const;

 signals:
  /// Another take is on screen (a file opened, or a project take shown once imported).
  void take_loaded();
  void project_opened();
  void load_failed(const QString& message);

 private:
  /// What is to be shown once a project take is imported: the take, its sensor, and a global
  /// frame and candidate pair of the graph (-1: none).
  struct Pending {
    int take = -1, sensor = 0, frame = -1, pair_i = -1, pair_j = -1;
  };
  void show_pending(Pending what);  // by value: it may be pending_ itself, reset on the way
  void on_take_ready(int take);
  void on_loaded(const std::shared_ptr<const Take>& take, const QString& path);
  void show_take(std::shared_ptr<const Take> take, const QString& title);
  void show_playback(const std::shared_ptr<const Playback>& playback);
  void show_live_pose(const Skeleton& skeleton, const WorldPose& pose);
  void show_transition(int edge, const std::shared_ptr<const PlayedTransition>& played, double speed);
  void set_speed(double speed);
  void after_scene_changed(const QString& title, const QString& what);
  void open_project(const QString& path);
  void closeEvent(QCloseEvent* event) override;
  /// Files dropped on the window: imported into the open project, else opened (File > Open).
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void show_sensors(const Take& take, const TakeEntry* entry);
  void report_load_error(const QString& title, const QString& message);
  void on_tick();
  void update_frame_label();
  void choose_file();
  void select_global_frame(int frame, int pair_j = -1);
  void draw_pair(int i, int j);
  void status(const QString& message);
  void on_viewport_click(const QPointF& at);
  void keyPressEvent(QKeyEvent* event) override;
  void build_menus();
  void remember_project(const QString& path);
  void fill_recent_menu();
  QAction* export_review_ = nullptr;
  QMenu* recent_menu_ = nullptr;

  VtkViewport* viewport_ = nullptr;
  std::unique_ptr<TakeScene> scene_;
  std::shared_ptr<const Take> take_;
  bool showing_playback_ = false;
  LoadTakeJob* loader_ = nullptr;
  QToolButton* play_ = nullptr;
  QSlider* slider_ = nullptr;
  QLabel* frame_label_ = nullptr;
  QTimer timer_;
  QElapsedTimer clock_;
  int play_start_frame_ = 0;
  bool error_dialogs_ = true;
  UnsavedPrompt unsaved_prompt_;
  OutsidePrompt outside_prompt_;
  bool approve_outside(const QString& project, const std::vector<ReferencedFile>& outside);
  Document* doc_ = nullptr;
  TakesController* takes_ = nullptr;
  LabelsController* labels_ = nullptr;
  ReviewController* review_ = nullptr;
  QDockWidget* transitions_dock_ = nullptr;
  bool showing_transition_ = false;
  double speed_ = 1.0;
  int pick_take_ = -1, pick_sensor_ = -1;
  GraphController* graph_ = nullptr;
  PlaybackController* playback_ = nullptr;
  EvaluationController* evaluation_ = nullptr;
  ProjectController* project_ = nullptr;
  LiveController* live_ = nullptr;
  QDockWidget* live_dock_ = nullptr;
  bool showing_live_ = false;
  QDockWidget* graph_dock_ = nullptr;
  BuildDialog* build_dialog_ = nullptr;
  int current_take_ = -1;
  Pending pending_;
};

}  // namespace mg::editor
