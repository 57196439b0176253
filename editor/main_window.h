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
#include "core/runtime/playback.h"
#include "editor/document/document.h"

class QDockWidget;
class QLabel;
class QSlider;
class QToolButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace mg::editor {

class BuildDialog;
class EvaluationController;
class DistanceView;
class Document;
class GraphView;
class LoadTakeJob;
class PlaybackJob;
class PlaybackPanel;
class EvaluationJob;
class EvaluationView;
class SignalPlot;
class TakeScene;
class VtkViewport;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a take in the background (emits take_loaded or load_failed), or opens a project
  /// (.mgproj: emits project_opened or load_failed).
  void open_file(const QString& path);
  /// Shows take `take` of the open project, and its sensor `sensor` in the signal plot.
  void select(int take, int sensor = 0);
  void set_frame(int frame);
  void set_playing(bool playing);
  bool playing() const { return timer_.isActive(); }
  /// Whether load errors also open a (non-blocking) message box; off for --screenshot runs.
  void set_error_dialogs(bool on) { error_dialogs_ = on; }
  /// What the user answers when the open project has unsaved changes and is about to be closed
  /// or replaced: Save, Discard or Cancel. By default a question box (with dialogs off: Cancel,
  /// so that nothing is ever lost unasked); tests give their own answer.
  using UnsavedPrompt = std::function<QMessageBox::StandardButton(const QString& what)>;
  void set_unsaved_prompt(UnsavedPrompt prompt) { unsaved_prompt_ = std::move(prompt); }
  /// True when the project may be closed: no unsaved changes, or they were saved or discarded.
  bool confirm_discard(const QString& what);

  VtkViewport* viewport() const { return viewport_; }
  TakeScene* scene() const { return scene_.get(); }
  const Take* take() const { return take_.get(); }
  QSlider* frame_slider() const { return slider_; }
  Document* document() const { return doc_; }
  QTreeWidget* take_browser() const { return browser_; }
  SignalPlot* signal_plot() const { return plot_; }
  GraphView* graph_view() const { return graph_view_; }
  DistanceView* distance_view() const { return distance_view_; }
  PlaybackPanel* playback_panel() const { return playback_panel_; }
  EvaluationView* evaluation_view() const;
  EvaluationJob* evaluation_job() const;
  /// Plays project take `take`'s sensors through the graph with the search the settings name (in
  /// the background; the synthesized motion then plays in the viewport). False with a status message when there is
  /// no graph with its database yet or a playback is running.
  bool start_playback(int take, const SearchSettings& settings = {});
  /// The playback shown, or null.
  const Playback* playback() const { return playback_.get(); }
  /// Opens the build dialog (not modal); returns it.
  BuildDialog* open_build_dialog();
  /// Shows the pair of windows starting at global frames i and j: the take of i at i, and both
  /// first poses overlaid with j aligned onto i. False (with a status message) before the
  /// database of the graph is loaded.
  bool show_pair(int i, int j);
  /// The global database frame shown in the viewport, or -1.
  int global_frame() const;

 signals:
  void take_loaded();
  void project_opened();
  void load_failed(const QString& message);

 private:
  void on_loaded(std::shared_ptr<const Take> take, const QString& path);
  void show_take(std::shared_ptr<const Take> take, const QString& title);
  void open_project(const QString& path);
  void closeEvent(QCloseEvent* event) override;
  void show_sensors(const Take& take, const TakeEntry* entry);
  void report_load_error(const QString& title, const QString& message);
  void fill_browser();
  void update_sensor_item(int take, int sensor);
  void on_browser_selection();
  void on_tick();
  void update_frame_label();
  void choose_file();
  void on_graph_changed(GraphChange what);
  void select_global_frame(int frame);
  void graph_edit_failed(const QString& message);
  void fill_playback_takes();
  void update_playback_step();

  VtkViewport* viewport_ = nullptr;
  std::unique_ptr<TakeScene> scene_;
  std::shared_ptr<const Take> take_;
  LoadTakeJob* loader_ = nullptr;
  QToolButton* play_ = nullptr;
  QSlider* slider_ = nullptr;
  QLabel* frame_label_ = nullptr;
  QTimer timer_;
  QElapsedTimer clock_;
  int play_start_frame_ = 0;
  bool error_dialogs_ = true;
  UnsavedPrompt unsaved_prompt_;
  Document* doc_ = nullptr;
  QTreeWidget* browser_ = nullptr;
  SignalPlot* plot_ = nullptr;
  GraphView* graph_view_ = nullptr;
  QDockWidget* graph_dock_ = nullptr;
  DistanceView* distance_view_ = nullptr;
  BuildDialog* build_dialog_ = nullptr;
  int current_take_ = -1, current_sensor_ = -1;
  PlaybackPanel* playback_panel_ = nullptr;
  EvaluationController* evaluation_ = nullptr;
  PlaybackJob* playback_job_ = nullptr;
  std::shared_ptr<const Playback> playback_;
  std::shared_ptr<const Take> playback_take_;  ///< the synthesized motion, as shown
  std::vector<int> playback_edges_;            ///< clips of the walk in order
};

}  // namespace mg::editor
