#pragma once
// The Live dock's controller. It owns the device manager (hidapi controllers, or captures
// replayed on the wall clock), keeps the panel's table of controllers up to date while the dock
// is shown, remembers the site each controller is worn at (per controller identity, between
// runs), and runs live mode: a LiveJob on the open graph with the project's search settings,
// whose newest pose goes to the viewport at the display rate and whose step the panel shows.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <chrono>
#include <memory>
#include <utility>
#include <vector>

#include "core/devices/device_manager.h"
#include "core/mocap/motion.h"

class QAction;
class QWidget;

namespace mg::editor {

class Document;
class LiveJob;
class LivePanel;

class LiveController : public QObject {
  Q_OBJECT
 public:
  LiveController(Document* doc, QWidget* view_parent);
  ~LiveController() override;
  LivePanel* panel() const { return panel_; }
  QAction* start_action() const { return start_action_; }
  QAction* replay_action() const { return replay_action_; }

  /// Where live controllers come from: hidapi unless a test gives another (fakes), with the
  /// clock their samples count from. Stops live mode and replaces the manager.
  void set_backend(std::unique_ptr<DeviceBackend> backend,
                   std::chrono::steady_clock::time_point origin = std::chrono::steady_clock::now());
  /// Discovery runs while the Live dock is shown (and during live mode).
  void set_active(bool active);
  /// Starts live mode on the controllers worn at every site of the graph's database; false
  /// with the reason (no graph yet, a site without a controller, ...).
  bool start_live(QString* why);
  /// Replays captures, each worn at a site ((file, site) pairs), through the device manager on
  /// the wall clock, as if live; live mode ends with them. False with the reason.
  bool start_replay(const std::vector<std::pair<QString, QString>>& captures, QString* why);
  /// Stops live mode or the replay (what it showed stays in spans()).
  void stop();
  bool live() const { return job_ != nullptr || waiting_replay_; }
  /// The worn controllers' site: `site` "" to wear it nowhere. Kept for its identity.
  void set_site(const QString& identity, const QString& site);
  std::vector<DeviceStatus> devices() const;
  const LiveJob* job() const { return job_.get(); }

  /// A label shown (the clip's labels joined by '+', "" for none) from start_s to end_s, on
  /// the session's clock from the first frame.
  struct Span {
    QString label;
    double start_s = 0, end_s = 0;
  };
  /// What live mode showed since it last started.
  const std::vector<Span>& spans() const { return spans_; }
  int frames() const { return frames_; }
  /// Latencies from a frame's last sample to its pose, ms (the probe's backlog left out).
  const std::vector<double>& latencies_ms() const { return latencies_ms_; }

 signals:
  /// The newest pose while live (the window shows it in the viewport).
  void pose_changed(const mg::Skeleton& skeleton, const mg::WorldPose& pose);
  void live_changed(bool live);
  void message(const QString& text);

 private:
  void make_manager(std::unique_ptr<DeviceBackend> backend, std::chrono::steady_clock::time_point origin, bool replay);
  void refresh_devices();
  void tick();
  void drain_frames();
  bool launch(bool replay, QString* why);
  void finish(const QString& why);
  void choose_replay();
  QStringList sites() const;

  Document* doc_;
  LivePanel* panel_;
  QAction* start_action_;
  QAction* replay_action_;
  std::unique_ptr<DeviceBackend> backend_;
  std::shared_ptr<DeviceManager> manager_;
  std::chrono::steady_clock::time_point origin_;
  bool replay_ = false, active_ = false, waiting_replay_ = false, hidapi_ = true;
  std::chrono::steady_clock::time_point replay_deadline_;
  std::vector<std::pair<std::string, int>> replay_sites_;  // capture identity, site
  std::unique_ptr<LiveJob> job_;
  QTimer devices_timer_, frame_timer_;
  std::vector<Span> spans_;
  std::vector<double> latencies_ms_;
  int frames_ = 0;
  const WorldPose* shown_ = nullptr;
  std::shared_ptr<const WorldPose> pose_;
  QString shown_label_;
  QElapsedTimer panel_clock_;
};

}  // namespace mg::editor
