#include "editor/views/live_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollBar>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/base/index.h"
#include "core/runtime/search_settings.h"
#include "editor/jobs/live_job.h"
#include "editor/views/live_plot.h"

namespace mg::editor {

namespace {
enum Column { kController, kBattery, kRate, kStatus, kMounting, kSite, kColumns };

QString connection_text(const DeviceStatus& d) {
  return QString::fromUtf8(d.info.bus == HidBus::bluetooth ? "BT" : d.info.bus == HidBus::usb ? "USB" : "?");
}

QString status_text_of(const DeviceStatus& d) {
  if (!d.connected) return d.connections > 0 ? LivePanel::tr("unplugged") : LivePanel::tr("not started");
  QString s = d.calibrated ? LivePanel::tr("connected") : LivePanel::tr("connected, nominal");
  if (d.dropped > 0) s += LivePanel::tr(", %1 dropped").arg(d.dropped);
  return s;
}
}  // namespace

LivePanel::LivePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* heading = new QLabel(tr("<b>Controllers</b> (double-click one to make it rumble)"), this);
  layout->addWidget(heading);
  table_ = new QTableWidget(0, kColumns, this);
  table_->setHorizontalHeaderLabels(
      {tr("Controller"), tr("Battery"), tr("Rate"), tr("Status"), tr("Mounting"), tr("Worn at")});
  table_->horizontalHeaderItem(kMounting)->setToolTip(
      tr("Calibrate's result: how far the still reading, turned, is from the database's, g"));
  // As tall as its rows (up to six), so that the text below it keeps its room.
  table_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table_);
  empty_ = new QLabel(tr("No controller found. Connect a Wii Remote, Joy-Con, Pro Controller, DualShock 4 or "
                         "DualSense over Bluetooth or USB (the user guide's Live mode section has the udev rules "
                         "a desktop user needs), or replay captures."),
                      this);
  empty_->setWordWrap(true);
  layout->addWidget(empty_);
  auto* buttons = new QHBoxLayout();
  start_ = new QPushButton(tr("Start live (F5)"), this);
  start_->setToolTip(tr("Run the online search from the controllers worn at the graph's sensor sites"));
  replay_ = new QPushButton(tr("Replay captures..."), this);
  replay_->setToolTip(tr("Play recorded controller captures through the same path in real time, as if live"));
  rewind_ = new QPushButton(tr("Rewind"), this);
  rewind_->setToolTip(
      tr("The last session as a playback: the avatar on the timeline and, in the Search trace "
         "dock, why the search did what it did at each frame"));
  rewind_->setEnabled(false);
  buttons->addWidget(start_);
  buttons->addWidget(replay_);
  buttons->addWidget(rewind_);
  calibrate_ = new QPushButton(tr("Calibrate"), this);
  calibrate_->setToolTip(
      tr("The performer stands still in the default pose for 2 s: each controller's mounting on its site comes "
         "from its still reading, and live mode turns its readings by it"));
  buttons->addWidget(calibrate_);
  record_ = new QCheckBox(tr("Record"), this);
  record_->setToolTip(
      tr("Keep the next live session: each controller's capture and samples in a folder beside the project, and "
         "a take of the avatar's walk with the controllers' readings added to the project when you stop"));
  buttons->addWidget(record_);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  auto* respond = new QHBoxLayout();
  respond->addWidget(new QLabel(tr("Responsiveness"), this));
  responsiveness_ = new QComboBox(this);
  // Reported on UTD-MHAD subjects 4-6 (docs/evaluation-protocol.md, settings chosen on 1-3): the
  // lag, and the share of unknown takes that start a known motion (Type II) for the arm circle
  // and the jog.
  responsiveness_->addItem(tr("Quick: starts sooner"), static_cast<int>(Responsiveness::quick));
  responsiveness_->setItemData(0,
                               tr("evidence=3. On UTD-MHAD subjects 4-6: lag median 0.47 s; Type II 1.00 (arm circle), "
                                  "0 (jog); accuracy 0.958"),
                               Qt::ToolTipRole);
  responsiveness_->addItem(tr("Balanced"), static_cast<int>(Responsiveness::balanced));
  responsiveness_->setItemData(1,
                               tr("The defaults. On UTD-MHAD subjects 4-6: lag median 0.56 s; Type II 1.00 (arm "
                                  "circle), 0 (jog); accuracy 0.958"),
                               Qt::ToolTipRole);
  responsiveness_->addItem(tr("Sure: fewer false starts"), static_cast<int>(Responsiveness::sure));
  responsiveness_->setItemData(2,
                               tr("start_after_s=0.6 verify=1: holds each start 0.6 s and leaves an action the input "
                                  "stops matching. On UTD-MHAD subjects 4-6: lag median 0.89 s; Type II 0.17 (arm "
                                  "circle), 0 (jog); wrong action shown 0 s (p90); accuracy 0.979"),
                               Qt::ToolTipRole);
  respond->addWidget(responsiveness_);
  respond->addStretch(1);
  layout->addLayout(respond);
  connect(responsiveness_, &QComboBox::activated, this, [this](int index) {
    const QVariant v = responsiveness_->itemData(index);
    if (v.isValid()) emit responsiveness_chosen(v.toInt());
  });
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  status_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::MinimumExpanding);
  status_->setMinimumHeight(3 * status_->fontMetrics().lineSpacing());
  layout->addWidget(status_);
  now_ = new QLabel(this);
  QFont big = now_->font();
  big.setPointSizeF(big.pointSizeF() * 1.6);
  big.setBold(true);
  now_->setFont(big);
  layout->addWidget(now_);
  detail_ = new QLabel(this);
  detail_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(detail_);
  plot_ = new LivePlot(this);
  layout->addWidget(plot_, 1);
  connect(start_, &QPushButton::clicked, this, [this]() {
    if (live_)
      emit stop_requested();
    else
      emit start_requested();
  });
  connect(replay_, &QPushButton::clicked, this, &LivePanel::replay_requested);
  connect(rewind_, &QPushButton::clicked, this, &LivePanel::rewind_requested);
  connect(calibrate_, &QPushButton::clicked, this, &LivePanel::calibrate_requested);
  connect(record_, &QCheckBox::toggled, this, &LivePanel::record_toggled);
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int) {
    if (row >= 0 && row < static_cast<int>(row_device_.size())) emit identify_requested(row_device_[ix(row)]);
  });
  set_devices({});
  set_live(false);
}

void LivePanel::set_sites(const QStringList& sites) {
  sites_ = sites;
  plot_->set_sites(sites);
  row_device_.clear();  // the combos are made anew at the next set_devices
  row_identity_.clear();
  table_->setRowCount(0);
}

void LivePanel::set_devices(const std::vector<DeviceStatus>& devices) {
  empty_->setVisible(devices.empty());
  table_->setVisible(!devices.empty());
  const bool same_rows = [&] {
    if (devices.size() != row_device_.size()) return false;
    for (std::size_t i = 0; i < devices.size(); ++i)
      if (devices[i].device != row_device_[i]) return false;
    return true;
  }();
  if (!same_rows) {
    table_->setRowCount(static_cast<int>(devices.size()));
    row_device_.clear();
    row_identity_.clear();
    for (std::size_t i = 0; i < devices.size(); ++i) {
      row_device_.push_back(devices[i].device);
      row_identity_.push_back(devices[i].identity);
      for (int c = 0; c < kSite; ++c) table_->setItem(static_cast<int>(i), c, new QTableWidgetItem());
      auto* site = new QComboBox(table_);
      site->addItem(tr("(not worn)"), QString());
      for (const auto& s : sites_) site->addItem(s, s);
      site->setEnabled(!sites_.empty());
      site->setToolTip(sites_.empty() ? tr("Build or open a motion graph first: its database has the sensor sites")
                                      : tr("The sensor site this controller is worn at (kept for this controller)"));
      const QString identity = QString::fromStdString(devices[i].identity);
      connect(site, &QComboBox::currentIndexChanged, this,
              [this, site, identity](int) { emit site_chosen(identity, site->currentData().toString()); });
      table_->setCellWidget(static_cast<int>(i), kSite, site);
    }
  }
  const int rows_shown = std::clamp(static_cast<int>(devices.size()), 1, 6);
  table_->setFixedHeight(table_->horizontalHeader()->sizeHint().height() + 2 * table_->frameWidth() +
                         rows_shown * table_->verticalHeader()->defaultSectionSize() +
                         (table_->horizontalScrollBar()->isVisible() ? table_->horizontalScrollBar()->height() : 0));
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const DeviceStatus& d = devices[i];
    const int row = static_cast<int>(i);
    const QString name = QString::fromUtf8(std::string(controller_name(d.info.kind)).c_str());
    table_->item(row, kController)->setText(tr("%1 (%2)").arg(name, connection_text(d)));
    table_->item(row, kController)->setToolTip(QString::fromStdString(d.identity));

    table_->item(row, kBattery)->setText(d.battery_percent >= 0 ? tr("%1 %").arg(d.battery_percent) : tr("-"));
    table_->item(row, kRate)->setText(d.connected && d.rate_hz > 0 ? tr("%1 Hz").arg(std::lround(d.rate_hz)) : tr("-"));
    table_->item(row, kStatus)->setText(status_text_of(d));
    table_->item(row, kStatus)
        ->setToolTip(d.calibrated ? tr("Read with the controller's own calibration")
                                  : tr("The controller's calibration could not be read: nominal values are used"));
    const auto m = mounting_.find(d.identity);
    table_->item(row, kMounting)->setText(m == mounting_.end() ? tr("-") : m->second);
    auto* site = qobject_cast<QComboBox*>(table_->cellWidget(row, kSite));
    const int at = site->findData(QString::fromStdString(d.site));
    const QSignalBlocker quiet(site);
    site->setCurrentIndex(at >= 0 ? at : 0);
  }
}

void LivePanel::set_mounting(const std::map<std::string, QString>& text) {
  mounting_ = text;
  for (std::size_t row = 0; row < row_identity_.size(); ++row) {
    const auto m = mounting_.find(row_identity_[row]);
    if (auto* item = table_->item(static_cast<int>(row), kMounting))
      item->setText(m == mounting_.end() ? tr("-") : m->second);
  }
}

void LivePanel::set_record(bool on) {
  const QSignalBlocker quiet(record_);
  record_->setChecked(on);
}

void LivePanel::set_rewindable(bool on) { rewind_->setEnabled(on && !live_); }

void LivePanel::set_live(bool live, bool replay) {
  live_ = live;
  if (live) rewind_->setEnabled(false);
  record_->setEnabled(!live);
  calibrate_->setEnabled(!live);
  start_->setText(live ? (replay ? tr("Stop replay (F5)") : tr("Stop live (F5)")) : tr("Start live (F5)"));
  replay_->setEnabled(!live);
  if (!live) {
    now_->clear();
    detail_->clear();
  }
}

void LivePanel::show_frame(const LiveFrame& f, int frames, double latency_median_ms) {
  now_->setText(f.label.empty() ? tr("rest") : QString::fromStdString(f.label));
  const QString d = std::isfinite(f.d_min) ? QString::number(f.d_min, 'f', 4) : tr("-");
  QString text = tr("clip %1 to node %2, database frame %3\nd_min %4 (threshold %5)%6\n%7 frames at %8 s")
                     .arg(f.clip)
                     .arg(f.node)
                     .arg(f.frame)
                     .arg(d)
                     .arg(f.threshold, 0, 'f', 4)
                     .arg(std::isfinite(f.d_min) && f.d_min < f.threshold ? tr(": below") : QString())
                     .arg(frames)
                     .arg(f.time_s, 0, 'f', 1);
  if (std::isfinite(latency_median_ms)) text += tr(", latency median %1 ms").arg(latency_median_ms, 0, 'f', 2);
  if (f.held) text += tr("\na controller sent nothing for this frame: held at its last value");
  detail_->setText(text);
}

void LivePanel::set_responsiveness(int point, bool enabled) {
  const QSignalBlocker quiet(responsiveness_);
  const int custom = responsiveness_->findData(QVariant());
  if (point < 0) {
    if (custom < 0) responsiveness_->addItem(tr("Set by hand (Playback dock)"), QVariant());
    responsiveness_->setCurrentIndex(responsiveness_->count() - 1);
  } else {
    if (custom >= 0) responsiveness_->removeItem(custom);
    responsiveness_->setCurrentIndex(responsiveness_->findData(point));
  }
  responsiveness_->setEnabled(enabled);
  const QString tip = responsiveness_->itemData(responsiveness_->currentIndex(), Qt::ToolTipRole).toString();
  responsiveness_->setToolTip(
      enabled ? tr("Where the match search sits between lag and false starts, saved in the project. %1").arg(tip)
              : tr("The points are the match search's settings: choose the match mode in the Playback dock"));
}

void LivePanel::show_status(const QString& text) { status_->setText(text); }

QString LivePanel::now_text() const { return now_->text(); }
QString LivePanel::status_text() const { return status_->text(); }

}  // namespace mg::editor
