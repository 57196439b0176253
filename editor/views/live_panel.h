#pragma once
// The Live dock: the controllers attached (kind, connection, battery, report rate, status) with
// the sensor site each is worn at, Start/Stop live and Replay captures, and while live what the
// avatar shows now: the label, the clip and node, d_min against the threshold, the frames made
// and their latency. It only shows and asks; LiveController does the work.
#include <QStringList>
#include <QWidget>
#include <map>
#include <string>
#include <vector>

#include "core/devices/device_manager.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QTableWidget;

namespace mg::editor {

struct LiveFrame;
class LivePlot;

class LivePanel : public QWidget {
  Q_OBJECT
 public:
  explicit LivePanel(QWidget* parent = nullptr);
  /// The sensor sites a controller can be worn at (the graph database's; empty: no graph yet).
  void set_sites(const QStringList& sites);
  /// The controllers as the device manager sees them (rows keep their order by slot).
  void set_devices(const std::vector<DeviceStatus>& devices);
  /// What each controller's mounting calibration gave, by identity ("0.012 g", "failed: ...").
  void set_mounting(const std::map<std::string, QString>& text);
  QPushButton* calibrate_button() const { return calibrate_; }
  /// Live mode is on (Start becomes Stop), replaying (`replay`) or off.
  void set_live(bool live, bool replay = false);
  /// What the avatar shows now.
  void show_frame(const LiveFrame& frame, int frames, double latency_median_ms);
  /// The project's Responsiveness point (-1: settings set by hand, on no point); `enabled`
  /// false when the project's search mode is not `match` (the points are its settings).
  void set_responsiveness(int point, bool enabled);
  QComboBox* responsiveness() const { return responsiveness_; }
  void set_record(bool on);
  QCheckBox* record_box() const { return record_; }
  /// A sentence under the buttons (why live did not start, the probe, the end of a replay).
  void show_status(const QString& text);

  QTableWidget* table() const { return table_; }
  LivePlot* plot() const { return plot_; }
  QPushButton* start_button() const { return start_; }
  QPushButton* replay_button() const { return replay_; }
  QPushButton* rewind_button() const { return rewind_; }
  /// Whether the last session can be rewound (it ended with frames).
  void set_rewindable(bool on);
  QString now_text() const;
  QString status_text() const;

 signals:
  void start_requested();
  void stop_requested();
  void replay_requested();
  void rewind_requested();
  void calibrate_requested();
  /// The user chose the site of the controller `identity` ("" : not worn).
  void site_chosen(const QString& identity, const QString& site);
  /// Record (the next live session) switched on or off.
  void record_toggled(bool on);
  /// A Responsiveness point chosen (mg::Responsiveness as int).
  void responsiveness_chosen(int point);
  /// A double click on a controller's row: make it rumble, to tell which one it is.
  void identify_requested(int device);

 private:
  QTableWidget* table_;
  QLabel* empty_;
  QPushButton* start_;
  QPushButton* replay_;
  QPushButton* rewind_;
  QPushButton* calibrate_;
  std::map<std::string, QString> mounting_;
  std::vector<std::string> row_identity_;
  QLabel* status_;
  QComboBox* responsiveness_;
  QCheckBox* record_;
  QLabel* now_;
  QLabel* detail_;
  LivePlot* plot_;
  QStringList sites_;
  std::vector<int> row_device_;
  bool live_ = false;
};

}  // namespace mg::editor
