#pragma once
// The Live dock's controller. It owns the device manager (hidapi controllers, or captures
// replayed on the wall clock), keeps the panel's table of controllers up to date while the dock
// is shown, remembers the site each controller is worn at (per controller identity, between
// runs), and runs live mode: a LiveJob on the open graph with the project's search settings,
// whose newest pose goes to the viewport at the display rate and whose step the panel shows.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QStringList>
#include <QTimer>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/devices/device_manager.h"
#include "core/live/live_calibration.h"
#include "core/mocap/motion.h"
#include "core/runtime/playback.h"
#include "core/runtime/search_trace.h"
#include "editor/jobs/live_job.h"

class QAction;
class QWidget;

namespace mg::editor {

class Document;
class LiveJob;
class LivePanel;

/// The controller captures a folder holds (.hid, .txt and .rec files that read as one; links
/// passed over), by name:
/// what Live > Replay a folder of captures plays.
QStringList captures_in_folder(const QString& folder);

class LiveController : public QObject {
  Q_OBJECT
 public:
  LiveController(Document* doc, QWidget* view_parent);
  ~LiveController() override;
  LivePanel* panel() const { return panel_; }
  QAction* start_action() const { return start_action_; }
  QAction* replay_action() const { return replay_action_; }
  QAction* replay_folder_action() const { return replay_folder_action_; }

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
  /// Record the next live session (not replays): its captures and CSVs beside the project, and
  /// a take of the avatar's walk with the controllers' samples added to the project at Stop.
  void set_record(bool on);
  bool record() const { return record_; }
  /// The take the last recording added (-1: none).
  int recorded_take() const { return recorded_take_; }
  /// Calibrate: for two seconds the performer stands still in the default pose; then each
  /// worn controller's mounting comes from its still reading (calibrate_mounting), is kept for
  /// its identity (between runs too) and turns its readings from the next start of live mode.
  /// Not while live. False with the reason when it cannot start; the result arrives with
  /// calibrated().
  bool calibrate(QString* why);
  bool calibrating() const { return calibrating_; }
  /// The last calibration's result per controller identity.
  const std::map<std::string, MountingCalibration>& calibrations() const { return calibrations_; }
  /// Stops live mode or the replay (what it showed stays in spans()).
  void stop();
  bool live() const { return job_ != nullptr || waiting_; }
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
  /// The last session (live or replayed, its last kSessionFrames) as a playback: each frame's
  /// step and why, the input the search was given, and the motion a Synthesizer makes of the
  /// frames shown (what the avatar did). Null while live or when there was none.
  std::shared_ptr<const Playback> session_playback() const;
  /// Hands session_playback() to the window to rewind (emits rewind_ready); false with a
  /// message when there is nothing to rewind.
  bool rewind();
  static constexpr std::size_t kSessionFrames = 60 * 60 * 10;  ///< ten minutes at 60 Hz

 signals:
  /// The newest pose while live (the window shows it in the viewport).
  void pose_changed(const mg::Skeleton& skeleton, const mg::WorldPose& pose);
  void live_changed(bool live);
  /// A calibration ended (its results in calibrations()).
  void calibrated();
  void message(const QString& text);
  /// A session to rewind: the window shows it as a playback, its trace in the Search trace dock.
  void rewind_ready(std::shared_ptr<const mg::Playback> playback, const mg::TraceSource& source);

 private:
  /// A new manager over the live controllers' backend or the replay's (recording or not); the
  /// live controllers get the sites they were worn at last time.
  void make_manager(bool replay, bool record);
  /// Starts live mode once `identities` are connected (at most kConnectWait; with none given,
  /// after one discovery), or gives up with a reason.
  void wait_then_launch(std::vector<std::string> identities, bool replay);
  void refresh_devices();
  void tick();
  void drain_frames();
  bool launch(bool replay, QString* why);
  void finish(const QString& why);
  /// Writes the recorded session beside the project and adds it as a take (one undo step);
  /// the reason in `why` when it cannot.
  bool save_recording(QString* why);
  void choose_replay();
  void choose_replay_folder();
  /// Asks where each capture was worn (guessed from its name) and replays them.
  void replay_files(const QStringList& files);
  void end_calibration();
  /// The panel's Mounting column from calibrations_.
  void show_mountings();
  /// The mountings of the controllers in `slot_site`, per database site (empty: none kept).
  std::vector<Eigen::Quaterniond> mountings(const std::map<int, int>& slot_site) const;
  QStringList sites() const;

  Document* doc_;
  LivePanel* panel_;
  QAction* start_action_;
  QAction* replay_action_;
  QAction* replay_folder_action_;
  std::unique_ptr<DeviceBackend> live_backend_, replay_backend_;
  std::chrono::steady_clock::time_point live_origin_, replay_origin_;
  std::shared_ptr<DeviceManager> manager_;
  bool replay_ = false, recording_ = false, record_ = false, active_ = false;
  int recorded_take_ = -1;
  bool waiting_ = false, waiting_replay_ = false;
  std::chrono::steady_clock::time_point wait_from_;
  std::vector<std::string> waiting_for_;
  std::map<int, int> slot_site_;  // of the running session
  bool calibrating_ = false;
  std::chrono::steady_clock::time_point calibrate_from_;
  std::map<int, std::vector<ImuSample>> calibration_samples_;  // per manager slot
  std::map<std::string, MountingCalibration> calibrations_;    // per identity, kept
  std::unique_ptr<LiveJob> job_;
  QTimer devices_timer_, frame_timer_;
  std::vector<Span> spans_;
  std::vector<double> latencies_ms_;
  std::deque<LiveFrame> session_;  ///< the frames of the last session, for a rewind
  QString session_name_;           ///< "live" or "replay"
  int frames_ = 0;
  const WorldPose* shown_ = nullptr;
  std::shared_ptr<const WorldPose> pose_;
  QString shown_label_;
  QElapsedTimer panel_clock_;
};

}  // namespace mg::editor
