#pragma once
// The Takes and Sensor signal docks' controller: it owns the project's take browser (each take
// with its labels, each sensor with its site and synchronisation) and the signal plot (the
// measured and the virtual accelerometer of the sensor chosen). A selection in the browser is
// reported by signal; dragging the measured curve changes the sensor's offset undoably. Its
// actions synchronise the sensors of every take or of the takes selected (on a worker, with
// progress and cancel, one undo step) and attach an accelerometer file to a take by hand.
#include <QObject>
#include <QString>
#include <string>
#include <vector>

class QAction;
class QMenu;
class QProgressDialog;
class QTreeWidget;
class QWidget;

namespace mg::editor {

class Document;
class SignalPlot;
class SyncJob;

class TakesController : public QObject {
  Q_OBJECT
 public:
  /// The views are made with `view_parent` as their parent (the main window, which docks them).
  TakesController(Document* doc, QWidget* view_parent);
  QTreeWidget* browser() const { return browser_; }
  SignalPlot* plot() const { return plot_; }

  /// Plots sensor `sensor` of take `take` (loaded) against its virtual signal and marks both
  /// in the browser; take -1 or a take without that sensor clears the plot.
  void show_sensor(int take, int sensor);
  int take() const { return take_; }
  /// The menu a right click on sensor `sensor` of take `take` opens: one action per site the
  /// take offers (its joints, then its markers), the current one checked; choosing one sets
  /// the site undoably. Null while the take is not loaded (it is requested then).
  QMenu* site_menu(int take, int sensor);
  int sensor() const { return sensor_; }

  QAction* sync_all_action() const { return sync_all_; }
  QAction* sync_selected_action() const { return sync_selected_; }
  QAction* attach_action() const { return attach_; }
  /// The takes selected in the browser (a sensor's line counts for its take), in project order.
  std::vector<int> selected_takes() const;
  /// Synchronises the sensors of `takes` on the worker; false (with a message) when there is
  /// nothing to synchronise or a run is going. synchronised() or sync_ended() follows.
  bool synchronise(std::vector<int> takes);
  SyncJob* sync_job() const { return sync_job_; }
  /// Reads `file` as take `take`'s accelerometer CSV (Document::attach_sensor).
  void attach_sensor(int take, const QString& file);
  /// Whether progress and failures also open dialogs; off in tests and screenshots.
  void set_dialogs(bool on) { dialogs_ = on; }

 signals:
  /// A synchronisation was applied (one undo step); `summary` says what it did.
  void synchronised(const QString& summary);
  /// A synchronisation ended with nothing applied: cancelled or failed.
  void sync_ended(const QString& why);
  /// The user asked to place sensor `sensor` of take `take` by clicking its joint in the viewport.
  void pick_site_requested(int take, int sensor);
  /// The user chose take `take` (sensor `sensor`, 0 for a take's own line) in the browser.
  void selected(int take, int sensor);
  /// A sensor's synchronisation changed (an edit, undo or redo): the window redraws it.
  void sync_changed(int take, int sensor);
  void message(const QString& text);

 private:
  void fill();
  void update_sensor_item(int take, int sensor);
  void update_actions();
  void choose_sensor_file(int take);
  void end_sync();

  Document* doc_;
  QTreeWidget* browser_;
  SignalPlot* plot_;
  int take_ = -1, sensor_ = -1;
  std::string shown_site_;  ///< the site of the sensor plotted
  QAction *sync_all_, *sync_selected_, *attach_;
  SyncJob* sync_job_;
  QProgressDialog* progress_ = nullptr;
  bool dialogs_ = true;
};

}  // namespace mg::editor
