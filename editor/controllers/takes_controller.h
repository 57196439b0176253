#pragma once
// The Takes and Sensor signal docks' controller: it owns the project's take browser (each take
// with its labels, each sensor with its site and synchronisation) and the signal plot (the
// measured and the virtual accelerometer of the sensor chosen). A selection in the browser is
// reported by signal; dragging the measured curve changes the sensor's offset undoably.
#include <QObject>
#include <QString>
#include <string>

class QMenu;
class QTreeWidget;
class QWidget;

namespace mg::editor {

class Document;
class SignalPlot;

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

 signals:
  /// The user chose take `take` (sensor `sensor`, 0 for a take's own line) in the browser.
  void selected(int take, int sensor);
  /// A sensor's synchronisation changed (an edit, undo or redo): the window redraws it.
  void sync_changed(int take, int sensor);
  void message(const QString& text);

 private:
  void fill();
  void update_sensor_item(int take, int sensor);

  Document* doc_;
  QTreeWidget* browser_;
  SignalPlot* plot_;
  int take_ = -1, sensor_ = -1;
  std::string shown_site_;  ///< the site of the sensor plotted
};

}  // namespace mg::editor
