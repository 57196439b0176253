#include "editor/controllers/live_controller.h"

#include "core/runtime/synthesizer.h"

#include <QAction>
#include <QComboBox>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QPushButton>
#include <QSettings>
#include <QUrl>
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/database/session_import.h"
#include "core/devices/fake_backend.h"
#include "core/devices/hid_capture.h"
#include "core/devices/hidapi_transport.h"
#include "core/devices/recording.h"
#include "core/live/live_recording.h"
#include "core/mocap/bvh.h"
#include "core/runtime/frame_table.h"
#include "editor/document/document.h"
#include "editor/jobs/live_job.h"
#include "editor/views/live_panel.h"
#include "editor/views/live_plot.h"

namespace mg::editor {

namespace {
using clock = std::chrono::steady_clock;

// Where a controller's site or mounting is kept between runs ("live/sites", "live/mounting"):
// one key per identity, percent-encoded, since Bluetooth addresses and device paths hold ':'
// and '/'.
QString identity_key(const QString& group, const QString& identity) {
  return group + QLatin1Char('/') + QString::fromLatin1(QUrl::toPercentEncoding(identity));
}

// How long the controllers (or a replay's captures) have to come up before live mode gives up.
constexpr auto kConnectWait = std::chrono::seconds(5);
}  // namespace

LiveController::LiveController(Document* doc, QWidget* view_parent)
    : QObject(view_parent), doc_(doc), panel_(new LivePanel(view_parent)) {
  start_action_ = new QAction(tr("Start / stop &live"), this);
  start_action_->setShortcut(QKeySequence(Qt::Key_F5));
  start_action_->setShortcutContext(Qt::ApplicationShortcut);
  replay_action_ = new QAction(tr("&Replay captures..."), this);
  connect(start_action_, &QAction::triggered, this, [this]() {
    if (live()) {
      stop();
      return;
    }
    QString why;
    if (!start_live(&why)) {
      panel_->show_status(why);
      emit message(why);
    }
  });
  connect(replay_action_, &QAction::triggered, this, &LiveController::choose_replay);
  replay_folder_action_ = new QAction(tr("Replay a &folder of captures..."), this);
  replay_folder_action_->setStatusTip(tr("Replay every capture of a folder, such as a session recorded here"));
  connect(replay_folder_action_, &QAction::triggered, this, &LiveController::choose_replay_folder);
  connect(panel_, &LivePanel::start_requested, start_action_, &QAction::trigger);
  connect(panel_, &LivePanel::stop_requested, this, &LiveController::stop);
  connect(panel_, &LivePanel::replay_requested, this, &LiveController::choose_replay);
  connect(panel_, &LivePanel::rewind_requested, this, &LiveController::rewind);
  connect(panel_, &LivePanel::site_chosen, this, &LiveController::set_site);
  connect(panel_, &LivePanel::record_toggled, this, &LiveController::set_record);
  connect(panel_, &LivePanel::calibrate_requested, this, [this]() {
    QString why;
    if (!calibrate(&why)) {
      panel_->show_status(why);
      emit message(why);
    }
  });
  connect(panel_, &LivePanel::identify_requested, this, [this](int device) {
    if (manager_) manager_->rumble(device, std::chrono::milliseconds(300));
  });
  const auto show_responsiveness = [this]() {
    const SearchSettings& s = doc_->project().search;
    panel_->set_responsiveness(responsiveness_of(s.match), s.mode == SearchMode::match);
  };
  connect(doc_, &Document::settings_changed, this, show_responsiveness);
  connect(doc_, &Document::project_opened, this, show_responsiveness);
  connect(panel_, &LivePanel::responsiveness_chosen, this, [this](int point) {
    SearchSettings s = doc_->project().search;
    s.match = with_responsiveness(s.match, static_cast<Responsiveness>(point));
    if (s == doc_->project().search) return;
    doc_->set_search_settings(s);
    const auto name = responsiveness_name(static_cast<Responsiveness>(point));
    emit message(tr("Responsiveness: %1 (applies from the next start of live mode)")
                     .arg(QString::fromUtf8(name.data(), static_cast<qsizetype>(name.size()))));
  });
  const auto update_sites = [this]() {
    panel_->set_sites(sites());
    refresh_devices();
  };
  connect(doc_, &Document::graph_changed, this, update_sites);
  connect(doc_, &Document::database_ready, this, update_sites);
  connect(doc_, &Document::project_opened, this, [this, update_sites]() {
    stop();
    update_sites();
  });
  devices_timer_.setInterval(250);
  connect(&devices_timer_, &QTimer::timeout, this, &LiveController::refresh_devices);
  frame_timer_.setInterval(15);  // a little faster than a 60 Hz display, so no frame is missed
  connect(&frame_timer_, &QTimer::timeout, this, &LiveController::tick);
  panel_->show_status(tr("Wear the controllers, choose each one's site, then Start live."));
  // The mountings found last time, per controller.
  QSettings settings;
  settings.beginGroup(QStringLiteral("live/mounting"));
  for (const QString& key : settings.childKeys()) {
    const QStringList v = settings.value(key).toString().split(QLatin1Char(' '));
    if (v.size() != 5) continue;
    MountingCalibration m;
    m.ok = true;
    m.calibration.orientation =
        Eigen::Quaterniond(v[0].toDouble(), v[1].toDouble(), v[2].toDouble(), v[3].toDouble()).normalized();
    m.calibration.residual_g = v[4].toDouble();
    calibrations_[QUrl::fromPercentEncoding(key.toLatin1()).toStdString()] = m;
  }
  show_mountings();
}

void LiveController::show_mountings() {
  std::map<std::string, QString> text;
  for (const auto& [id, m] : calibrations_)
    text[id] = m.ok ? tr("%1 g").arg(m.calibration.residual_g, 0, 'f', 3) : tr("failed");
  panel_->set_mounting(text);
}

LiveController::~LiveController() {
  job_.reset();
  manager_.reset();
}

QStringList LiveController::sites() const {
  QStringList out;
  if (const auto& db = doc_->built().database)
    for (const auto& s : db->sensor_sites) out << QString::fromStdString(s);
  return out;
}

void LiveController::make_manager(bool replay, bool record) {
  job_.reset();
  manager_.reset();
  if (!replay && !live_backend_) {
    live_backend_ = std::make_unique<HidapiBackend>();
    live_origin_ = clock::now();
  }
  replay_ = replay;
  recording_ = record;
  DeviceManager::Options options;
  options.record = record;
  manager_ = std::make_shared<DeviceManager>(replay ? *replay_backend_ : *live_backend_, options);
  if (!replay) {  // the sites the controllers were worn at last time
    QSettings settings;
    settings.beginGroup(QStringLiteral("live/sites"));
    for (const QString& key : settings.childKeys())
      manager_->assign(QUrl::fromPercentEncoding(key.toLatin1()).toStdString(),
                       settings.value(key).toString().toStdString());
  }
  manager_->start();
}

void LiveController::set_backend(std::unique_ptr<DeviceBackend> backend, clock::time_point origin) {
  stop();
  manager_.reset();
  live_backend_ = std::move(backend);
  live_origin_ = origin;
  make_manager(false, false);
  refresh_devices();
}

void LiveController::set_active(bool active) {
  active_ = active;
  if (active && !manager_) make_manager(false, false);
  if (active || live())
    devices_timer_.start();
  else
    devices_timer_.stop();
  refresh_devices();
}

void LiveController::set_record(bool on) {
  record_ = on;
  panel_->set_record(on);
}

std::vector<DeviceStatus> LiveController::devices() const {
  return manager_ ? manager_->devices() : std::vector<DeviceStatus>{};
}

void LiveController::set_site(const QString& identity, const QString& site) {
  if (!manager_) return;
  manager_->assign(identity.toStdString(), site.toStdString());
  if (!replay_) QSettings().setValue(identity_key(QStringLiteral("live/sites"), identity), site);
  emit message(site.isEmpty() ? tr("%1 is worn nowhere").arg(identity) : tr("%1 is worn at %2").arg(identity, site));
  refresh_devices();
}

void LiveController::refresh_devices() {
  if (!manager_) {
    panel_->set_devices({});
    return;
  }
  for (const auto& e : manager_->events())
    if (e.kind != DeviceEvent::Kind::battery) emit message(QString::fromStdString(e.text));
  panel_->set_devices(manager_->devices());
}

bool LiveController::launch(bool replay, QString* why) {
  const auto graph = doc_->graph();
  const auto db = doc_->built().database;
  if (!graph || !db) {
    *why = tr("Build or open a motion graph first: live mode runs the search over it.");
    return false;
  }
  std::map<int, int> slot_site;
  std::vector<bool> worn(db->sensor_sites.size(), false);
  for (const auto& d : manager_->devices()) {
    if (!d.connected || d.site.empty()) continue;
    const auto it = std::find(db->sensor_sites.begin(), db->sensor_sites.end(), d.site);
    if (it == db->sensor_sites.end()) continue;
    const auto site = static_cast<int>(it - db->sensor_sites.begin());
    if (worn[ix(site)]) {
      *why = tr("Two controllers are worn at %1: choose another site for one of them.")
                 .arg(QString::fromStdString(d.site));
      return false;
    }
    worn[ix(site)] = true;
    slot_site[d.device] = site;
  }
  QStringList missing;
  for (std::size_t s = 0; s < worn.size(); ++s)
    if (!worn[s]) missing << QString::fromStdString(db->sensor_sites[s]);
  if (!missing.isEmpty()) {
    *why = tr("No connected controller is worn at %1: choose each site in the table (the graph's database has %2).")
               .arg(missing.join(QStringLiteral(", ")), sites().join(QStringLiteral(", ")));
    return false;
  }
  try {
    job_ = std::make_unique<LiveJob>(graph, db, doc_->project().search, manager_, slot_site,
                                     replay ? replay_origin_ : live_origin_, replay, recording_,
                                     replay ? std::vector<Eigen::Quaterniond>{} : mountings(slot_site));
  } catch (const std::exception& e) {
    *why = QString::fromStdString(e.what());
    return false;
  }
  slot_site_ = slot_site;
  spans_.clear();
  latencies_ms_.clear();
  session_.clear();
  session_name_ = replay ? QStringLiteral("replay") : QStringLiteral("live");
  frames_ = 0;
  shown_ = nullptr;
  shown_label_.clear();
  panel_clock_.invalidate();
  panel_->plot()->clear();
  panel_->set_live(true, replay);
  panel_->show_status(tr("Measuring each controller's rate (half a second)..."));
  frame_timer_.start();
  devices_timer_.start();
  return true;
}

std::vector<Eigen::Quaterniond> LiveController::mountings(const std::map<int, int>& slot_site) const {
  std::vector<Eigen::Quaterniond> out;
  bool any = false;
  if (!manager_) return out;
  for (const auto& d : manager_->devices()) {
    const auto it = slot_site.find(d.device);
    const auto m = calibrations_.find(d.identity);
    if (it == slot_site.end() || m == calibrations_.end() || !m->second.ok) continue;
    if (out.empty()) out.assign(slot_site.size(), Eigen::Quaterniond::Identity());
    if (static_cast<std::size_t>(it->second) < out.size()) out[ix(it->second)] = m->second.calibration.orientation;
    any = true;
  }
  if (!any) out.clear();
  return out;
}

bool LiveController::calibrate(QString* why) {
  if (live() || calibrating_) {
    *why = tr("Stop live mode first: Calibrate reads the controllers itself.");
    return false;
  }
  const auto graph = doc_->graph();
  const auto db = doc_->built().database;
  if (!graph || !db) {
    *why = tr("Build or open a motion graph first: the calibration turns each controller onto its site's sensor.");
    return false;
  }
  if (!manager_ || replay_) make_manager(false, record_);
  bool any = false;
  for (const auto& d : manager_->devices())
    any = any || (d.connected &&
                  std::find(db->sensor_sites.begin(), db->sensor_sites.end(), d.site) != db->sensor_sites.end());
  if (!any) {
    *why = tr("No connected controller is worn at a site of the graph's database: choose their sites first.");
    return false;
  }
  calibrating_ = true;
  calibrate_from_ = clock::now();
  calibration_samples_.clear();
  std::vector<DeviceSample> stale;
  manager_->drain(stale);  // what came before the performer was asked to stand still
  panel_->set_live(true);
  panel_->calibrate_button()->setEnabled(false);
  panel_->start_button()->setEnabled(false);
  panel_->show_status(tr("Calibrating: stand still in the default pose (2 s)..."));
  frame_timer_.start();
  return true;
}

void LiveController::end_calibration() {
  calibrating_ = false;
  frame_timer_.stop();
  panel_->set_live(false);
  panel_->start_button()->setEnabled(true);
  const auto graph = doc_->graph();
  const auto db = doc_->built().database;
  QStringList lines;
  if (graph && db) {
    const auto expected = rest_gravity(*graph, *db);
    QSettings settings;
    for (const auto& d : manager_->devices()) {
      const auto site = std::find(db->sensor_sites.begin(), db->sensor_sites.end(), d.site);
      if (!d.connected || site == db->sensor_sites.end()) continue;
      const auto s = static_cast<std::size_t>(site - db->sensor_sites.begin());
      const MountingCalibration m = calibrate_mounting(calibration_samples_[d.device], expected[s].cast<double>());
      const QString name = QString::fromStdString(d.identity);
      const QString key = identity_key(QStringLiteral("live/mounting"), name);
      calibrations_[d.identity] = m;
      if (m.ok) {
        const auto& q = m.calibration.orientation;
        settings.setValue(key, QStringLiteral("%1 %2 %3 %4 %5")
                                   .arg(q.w(), 0, 'g', 17)
                                   .arg(q.x(), 0, 'g', 17)
                                   .arg(q.y(), 0, 'g', 17)
                                   .arg(q.z(), 0, 'g', 17)
                                   .arg(m.calibration.residual_g, 0, 'g', 17));
        lines << tr("%1 at %2: done, residual %3 g")
                     .arg(name, QString::fromStdString(d.site))
                     .arg(m.calibration.residual_g, 0, 'f', 3);
      } else {
        settings.remove(key);
        lines << tr("%1 at %2: failed, %3 (no mounting kept: its readings are used as they come)")
                     .arg(name, QString::fromStdString(d.site), QString::fromStdString(m.why));
      }
    }
  }
  show_mountings();
  const QString result =
      lines.isEmpty() ? tr("Calibration: no controller was worn at a site") : lines.join(QStringLiteral("\n"));
  panel_->show_status(result);
  emit message(lines.isEmpty() ? result
                               : tr("Calibration done: %n controller(s)", nullptr, static_cast<int>(lines.size())));
  emit calibrated();
}

void LiveController::wait_then_launch(std::vector<std::string> identities, bool replay) {
  waiting_ = true;
  waiting_replay_ = replay;
  waiting_for_ = std::move(identities);
  wait_from_ = clock::now();
  spans_.clear();
  frames_ = 0;
  panel_->set_live(true, replay);
  frame_timer_.start();
  devices_timer_.start();
  emit live_changed(true);
}

bool LiveController::start_live(QString* why) {
  if (live()) {
    *why = tr("Live mode is already running.");
    return false;
  }
  recorded_take_ = -1;
  if (manager_ && !replay_ && recording_ == record_) {  // the controllers as they are
    if (!launch(false, why)) return false;
    emit live_changed(true);
    return true;
  }
  // A new manager (after a replay, for the first time, or to record from the connection on):
  // live mode starts once the controllers worn at the sites have come up in it.
  std::vector<std::string> worn;
  if (manager_ && !replay_)
    for (const auto& d : manager_->devices())
      if (d.connected && !d.site.empty()) worn.push_back(d.identity);
  make_manager(false, record_);
  panel_->show_status(record_ ? tr("Connecting the controllers again, to record them from their first report...")
                              : tr("Connecting the controllers..."));
  wait_then_launch(std::move(worn), false);
  return true;
}

bool LiveController::start_replay(const std::vector<std::pair<QString, QString>>& captures, QString* why) {
  if (live()) {
    *why = tr("Stop live mode first.");
    return false;
  }
  if (!doc_->graph() || !doc_->built().database) {
    *why = tr("Build or open a motion graph first: the replay runs the search over it.");
    return false;
  }
  if (captures.empty()) {
    *why = tr("No capture chosen.");
    return false;
  }
  const QStringList known = sites();
  for (const auto& [file, site] : captures)
    if (!known.contains(site)) {
      *why = tr("%1: '%2' is not a sensor site of the graph's database (%3)")
                 .arg(file, site, known.join(QStringLiteral(", ")));
      return false;
    }
  QStringList missing;
  for (const QString& site : known)
    if (std::none_of(captures.begin(), captures.end(), [&](const auto& c) { return c.second == site; }))
      missing << site;
  if (!missing.isEmpty()) {
    *why = tr("No capture for %1: the graph's database has the sites %2, one capture each.")
               .arg(missing.join(QStringLiteral(", ")), known.join(QStringLiteral(", ")));
    return false;
  }
  std::vector<std::pair<std::string, HidCapture>> read;
  std::vector<std::string> identities;
  try {
    for (const auto& [file, site] : captures) {
      read.emplace_back(file.toStdString(), read_hid_capture(file.toStdString()));
      identities.push_back(file.toStdString());
    }
    replay_origin_ = clock::now();
    auto backend = std::make_unique<ReplayBackend>(read, replay_origin_);
    job_.reset();
    manager_.reset();
    replay_backend_ = std::move(backend);
    make_manager(true, false);
  } catch (const std::exception& e) {
    *why = QString::fromStdString(e.what());
    return false;
  }
  for (std::size_t i = 0; i < captures.size(); ++i) manager_->assign(identities[i], captures[i].second.toStdString());
  panel_->show_status(tr("Opening %n capture(s)...", nullptr, static_cast<int>(captures.size())));
  wait_then_launch(std::move(identities), true);
  return true;
}

QStringList captures_in_folder(const QString& folder) {
  QStringList found;
  const QDir dir(folder);
  for (const QFileInfo& f :
       dir.entryInfoList({QStringLiteral("*.hid"), QStringLiteral("*.txt"), QStringLiteral("*.rec")},
                         QDir::Files | QDir::Readable, QDir::Name)) {
    if (f.isSymLink()) continue;  // a link in a shared folder could point anywhere
    try {
      (void)read_hid_capture(f.filePath().toStdString());  // one that does not read is no capture
      found << f.filePath();
    } catch (const std::exception&) {
    }
  }
  return found;
}

void LiveController::choose_replay() {
  if (live()) return;
  const QStringList files = QFileDialog::getOpenFileNames(panel_, tr("Replay controller captures"), QString(),
                                                          tr("Controller captures (*.txt *.hid *.rec);;All files (*)"));
  replay_files(files);
}

void LiveController::choose_replay_folder() {
  if (live()) return;
  const QString folder =
      QFileDialog::getExistingDirectory(panel_, tr("Replay the captures of a folder (a recorded live session)"));
  if (folder.isEmpty()) return;
  const QStringList files = captures_in_folder(folder);
  if (files.isEmpty()) {
    const QString why = tr("%1 holds no controller capture (.hid, .txt or .rec files that read as one)").arg(folder);
    panel_->show_status(why);
    emit message(why);
    return;
  }
  replay_files(files);
}

void LiveController::replay_files(const QStringList& files) {
  if (files.isEmpty()) return;
  const QStringList known = sites();
  std::vector<std::pair<QString, QString>> chosen;
  if (known.size() == 1 && files.size() == 1) {
    chosen.emplace_back(files.front(), known.front());
  } else {
    // One site per capture: guessed from the file name where it names one, else asked.
    QDialog ask(panel_);
    ask.setWindowTitle(tr("Where each capture's controller was worn"));
    auto* form = new QFormLayout(&ask);
    std::vector<QComboBox*> boxes;
    for (int i = 0; i < files.size(); ++i) {
      auto* box = new QComboBox(&ask);
      box->addItems(known);
      const QString name = QFileInfo(files[i]).fileName();
      int guess = known.isEmpty() ? -1 : i % static_cast<int>(known.size());
      for (int s = 0; s < known.size(); ++s)
        if (name.contains(known[s])) guess = s;
      box->setCurrentIndex(guess);
      form->addRow(name, box);
      boxes.push_back(box);
    }
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &ask);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &ask, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &ask, &QDialog::reject);
    if (ask.exec() != QDialog::Accepted) return;
    for (int i = 0; i < files.size(); ++i) chosen.emplace_back(files[i], boxes[ix(i)]->currentText());
  }
  QString why;
  if (!start_replay(chosen, &why)) {
    panel_->show_status(why);
    emit message(why);
  }
}

void LiveController::stop() {
  if (!live()) return;
  finish(replay_ ? tr("Replay stopped") : tr("Live mode stopped"));
}

void LiveController::finish(const QString& why) {
  const bool had_job = job_ != nullptr;
  if (job_) {
    job_->stop();
    drain_frames();  // the frames made before it stopped
  }
  QString text = tr("%1 after %n frame(s).", nullptr, frames_).arg(why);
  if (had_job && recording_ && !replay_) {
    QString problem;
    if (save_recording(&problem))
      text +=
          tr(" Recorded as the take %1.").arg(QString::fromStdString(doc_->project().takes[ix(recorded_take_)].name));
    else
      text += tr(" Nothing was recorded: %1").arg(problem);
  }
  job_.reset();
  waiting_ = false;
  frame_timer_.stop();
  if (!active_) devices_timer_.stop();
  panel_->set_live(false);
  panel_->set_rewindable(!session_.empty());
  panel_->show_status(text);
  emit message(text);
  emit live_changed(false);
}

bool LiveController::save_recording(QString* why) {
  const auto db = doc_->built().database;
  if (!db || !job_) {
    *why = tr("no session");
    return false;
  }
  if (!job_->skeleton() || job_->walk().frames == 0) {
    *why = tr("the graph's takes are not skeletal, so there is no walk to make a take of");
    return false;
  }
  // Every sample of the session: the manager stops, its recordings are then complete; a new
  // one finds the controllers again.
  manager_->stop();
  const auto recordings = manager_->recordings();
  const auto status = manager_->devices();
  std::vector<std::vector<ImuSample>> per_site(db->sensor_sites.size());
  bool gyro = true;
  for (std::size_t i = 0; i < status.size() && i < recordings.size(); ++i)
    if (const auto it = slot_site_.find(status[i].device); it != slot_site_.end()) {
      per_site[ix(it->second)] = recordings[i].samples;
      gyro = gyro && recordings[i].gyro;
    }
  const std::string stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss")).toStdString();
  const std::filesystem::path project_dir = doc_->project().path.parent_path();
  std::filesystem::path dir = project_dir / "live" / ("session-" + stamp);
  for (int n = 2; std::filesystem::exists(dir); ++n)
    dir = project_dir / "live" / fmt::format("session-{}-{}", stamp, n);
  std::string name = "live-" + stamp;
  for (int n = 2; std::any_of(doc_->project().takes.begin(), doc_->project().takes.end(),
                              [&](const TakeEntry& t) { return t.name == name; });
       ++n)
    name = fmt::format("live-{}-{}", stamp, n);
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  for (const auto& r : recordings) {
    const auto mine = recording_files(dir, r);
    files.insert(files.end(), mine.begin(), mine.end());
  }
  Motion walk = job_->walk();
  walk.rate_hz = db->rate_hz;
  files.emplace_back(dir / (name + ".bvh"), format_bvh(*job_->skeleton(), walk));
  files.emplace_back(dir / (name + ".accel.csv"), sites_csv(db->sensor_sites, per_site, job_->first_time_s(), gyro));
  try {
    std::filesystem::create_directories(dir);
    for (const auto& [path, text] : files) write_file_atomic(path, text);
    ImportItem item;
    item.name = name;
    item.motion = dir / (name + ".bvh");
    item.sensor = dir / (name + ".accel.csv");
    auto [take, entry] = import_item(item);
    for (auto& s : entry.sensors) s.site = s.name;  // the columns are named after the sites
    for (auto& s : take.sensors) s.site = s.name;
    doc_->add_takes({{std::make_shared<const Take>(std::move(take)), std::move(entry)}});
  } catch (const std::exception& e) {
    *why = QString::fromStdString(e.what());
    make_manager(false, record_);
    return false;
  }
  recorded_take_ = static_cast<int>(doc_->project().takes.size()) - 1;
  make_manager(false, record_);
  return true;
}

void LiveController::drain_frames() {
  for (const LiveFrame& f : job_->take_frames()) {
    ++frames_;
    panel_->plot()->add(f);
    const QString label = QString::fromStdString(f.label);
    if (spans_.empty() || spans_.back().label != label) spans_.push_back({label, f.time_s, f.time_s});
    if (const auto& db = doc_->built().database) spans_.back().end_s = f.time_s + 1.0 / db->rate_hz;
    if (std::isfinite(f.latency_ms)) latencies_ms_.push_back(f.latency_ms);
    session_.push_back(f);
    if (session_.size() > kSessionFrames) session_.pop_front();
  }
}

std::shared_ptr<const Playback> LiveController::session_playback() const {
  const auto db = doc_->built().database;
  if (live() || session_.empty() || !db) return nullptr;
  auto p = std::make_shared<Playback>();
  p->input.rate_hz = db->rate_hz;
  p->input.sites = static_cast<int>(session_.front().input_g.size());
  std::optional<Synthesizer> synth;
  if (std::all_of(db->takes.begin(), db->takes.end(), [](const auto& t) { return t.skeleton.has_value(); })) {
    synth.emplace(*db);
    p->motion.emplace();
  }
  for (const LiveFrame& f : session_) {
    if (f.frame < 0 || static_cast<int>(f.input_g.size()) != p->input.sites) continue;
    p->walk.push_back({f.clip, f.node, f.frame, f.d_min, f.threshold, f.left_by, f.why});
    p->input.acc.insert(p->input.acc.end(), f.input_g.begin(), f.input_g.end());
    if (synth) {  // the frames shown, through a Synthesizer: what the avatar did
      synth->push(f.frame);
      append_pose(*p->motion, synth->pose());
    }
  }
  p->input.frames = static_cast<int>(p->walk.size());
  if (synth) p->skeleton = synth->skeleton();
  return p;
}

bool LiveController::rewind() {
  const auto p = session_playback();
  if (!p || p->walk.empty()) {
    emit message(tr("There is no ended session to rewind"));
    return false;
  }
  emit rewind_ready(p, {doc_->project().graph.string(), session_name_.toStdString(),
                        std::string(search_mode_name(doc_->project().search.mode))});
  return true;
}

void LiveController::tick() {
  if (calibrating_) {
    std::vector<DeviceSample> batch;
    manager_->drain(batch);
    for (auto& s : batch) calibration_samples_[s.device].push_back(std::move(s.sample));
    if (clock::now() - calibrate_from_ >= std::chrono::seconds(2)) end_calibration();
    return;
  }
  if (waiting_ && !job_) {
    bool up = true;
    for (const auto& identity : waiting_for_) {
      bool found = false;
      for (const auto& d : manager_->devices()) found = found || (d.identity == identity && d.connected);
      up = up && found;
    }
    const auto waited = clock::now() - wait_from_;
    if (waiting_for_.empty()) up = waited > std::chrono::milliseconds(1200);  // one discovery and a driver start
    if (!up && waited < kConnectWait) return;
    QString why;
    if (!launch(waiting_replay_, &why)) {
      finish(up ? why : tr("The controllers did not come up within 5 s"));
      return;
    }
    waiting_ = false;
    return;
  }
  if (!job_) return;
  drain_frames();
  const LiveSnapshot s = job_->snapshot();
  if (s.pose && s.pose.get() != shown_ && job_->skeleton()) {
    pose_ = s.pose;  // kept alive while shown
    shown_ = pose_.get();
    emit pose_changed(*job_->skeleton(), *pose_);
  }
  // The panel's text at most four times a second (the label at once when it changes): each
  // change of a widget has the whole window composed again, which on a software renderer costs
  // as much as a frame of the viewport.
  const bool label_changed = s.frames > 0 && QString::fromStdString(s.last.label) != shown_label_;
  if (s.started && s.frames > 0 && (label_changed || !panel_clock_.isValid() || panel_clock_.elapsed() >= 250)) {
    panel_clock_.start();
    shown_label_ = QString::fromStdString(s.last.label);
    double median = NAN;
    if (!latencies_ms_.empty()) {
      const std::size_t n = std::min<std::size_t>(latencies_ms_.size(), 600);  // the last 10 s
      std::vector<double> recent(latencies_ms_.end() - static_cast<std::ptrdiff_t>(n), latencies_ms_.end());
      std::nth_element(recent.begin(), recent.begin() + static_cast<std::ptrdiff_t>(n / 2), recent.end());
      median = recent[n / 2];
    }
    panel_->show_frame(s.last, s.frames, median);
    panel_->show_status(s.connected ? (replay_ ? tr("Replaying %n capture(s) in real time", nullptr,
                                                    static_cast<int>(slot_site_.size()))
                                               : tr("Live: the avatar follows the controllers"))
                                    : tr("No controller is connected: its last reading is held, still, so the avatar "
                                         "goes back to rest as the search returns there; a controller that comes back "
                                         "carries on."));
  }
  if (!s.running)
    finish(!s.error.empty() ? QString::fromStdString(s.error) : replay_ ? tr("Replay ended") : tr("Live mode ended"));
}

}  // namespace mg::editor
