#include "editor/controllers/takes_controller.h"

#include <QAction>
#include <QFileDialog>
#include <QFileInfo>
#include <QHeaderView>
#include <QMenu>
#include <QMessageBox>
#include <QProgressDialog>
#include <QSignalBlocker>
#include <QTreeWidget>
#include <set>

#include "core/base/index.h"
#include "core/database/take_sync.h"
#include "editor/document/document.h"
#include "editor/jobs/sync_job.h"
#include "editor/views/signal_plot.h"

namespace mg::editor {

namespace {
// A take's label names, each once, for the take list's second column.
QString label_names(const TakeEntry& take) {
  QStringList names;
  for (const auto& l : take.labels)
    if (!names.contains(QString::fromStdString(l.name))) names << QString::fromStdString(l.name);
  return names.join(QStringLiteral(", "));
}
}  // namespace

TakesController::TakesController(Document* doc, QWidget* view_parent)
    : QObject(view_parent),
      doc_(doc),
      browser_(new QTreeWidget(view_parent)),
      plot_(new SignalPlot(view_parent)),
      sync_all_(new QAction(tr("&Synchronise all takes"), this)),
      sync_selected_(new QAction(tr("Synchronise &selected takes"), this)),
      attach_(new QAction(tr("&Attach sensor file..."), this)),
      sync_job_(new SyncJob(this)) {
  browser_->setHeaderLabels({tr("Take / sensor"), tr("Sync")});
  browser_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  browser_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  sync_all_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Y));
  sync_all_->setStatusTip(tr("Estimate every sensor's offset from its take's motion (manual offsets are kept)"));
  sync_selected_->setStatusTip(tr("Estimate the offsets of the sensors of the takes selected in the take list"));
  attach_->setStatusTip(tr("Read an accelerometer CSV as the sensors of the take selected"));
  connect(sync_all_, &QAction::triggered, this, [this]() {
    std::vector<int> all(doc_->project().takes.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    synchronise(std::move(all));
  });
  connect(sync_selected_, &QAction::triggered, this, [this]() { synchronise(selected_takes()); });
  connect(attach_, &QAction::triggered, this, [this]() {
    const auto takes = selected_takes();
    if (takes.size() == 1) choose_sensor_file(takes.front());
  });
  connect(sync_job_, &SyncJob::progress, this, [this](int done, int total) {
    if (!progress_) return;
    progress_->setMaximum(std::max(total, 1));
    progress_->setValue(done);
    progress_->setLabelText(tr("Synchronising take %1 of %2").arg(std::min(done + 1, total)).arg(total));
  });
  connect(sync_job_, &SyncJob::finished, this, [this](const std::shared_ptr<const SyncRun>& run) {
    end_sync();
    std::vector<Document::TakeEdit> edits;
    for (std::size_t i = 0; i < run->takes.size(); ++i) {
      // A take whose sensors changed meanwhile (a file attached) keeps what it has now.
      const TakeEntry& now = doc_->project().takes.at(ix(run->takes[i]));
      TakeEntry after = now;
      if (now.sensor != run->entries[i].sensor || now.sensors.size() != run->entries[i].sensors.size()) continue;
      for (std::size_t s = 0; s < after.sensors.size(); ++s) after.sensors[s].sync = run->entries[i].sensors[s].sync;
      edits.push_back({run->takes[i], std::move(after), nullptr});
    }
    doc_->edit_takes(
        run->takes.size() == 1
            ? tr("Synchronise %1").arg(QString::fromStdString(doc_->project().takes.at(ix(run->takes.front())).name))
            : tr("Synchronise %1 takes").arg(run->takes.size()),
        std::move(edits));
    const QString summary = sync_summary(*run);
    emit message(summary);
    emit synchronised(summary);
    QStringList failures;
    for (const auto& r : run->reports)
      if (!r.error.empty()) failures << QString::fromStdString(r.take + " / " + r.sensor + ": " + r.error);
    if (dialogs_ && !failures.isEmpty()) {
      auto* box =
          new QMessageBox(QMessageBox::Warning, tr("Synchronise"), summary, QMessageBox::Ok, browser_->window());
      box->setInformativeText(failures.mid(0, 12).join(QLatin1Char('\n')));
      box->setAttribute(Qt::WA_DeleteOnClose);
      box->open();
    }
  });
  connect(sync_job_, &SyncJob::cancelled, this, [this]() {
    end_sync();
    emit message(tr("Synchronisation cancelled: no offset changed"));
    emit sync_ended(tr("cancelled"));
  });
  connect(sync_job_, &SyncJob::failed, this, [this](const QString& why) {
    end_sync();
    emit message(tr("Synchronisation failed: %1").arg(why));
    emit sync_ended(why);
  });
  connect(doc_, &Document::attach_failed, this, [this](int, const QString& why) {
    emit message(tr("Sensor file not attached: %1").arg(why));
    if (dialogs_) {
      auto* box =
          new QMessageBox(QMessageBox::Warning, tr("Attach sensor file"), why, QMessageBox::Ok, browser_->window());
      box->setAttribute(Qt::WA_DeleteOnClose);
      box->open();
    }
  });
  connect(doc_, &Document::sensor_attached, this, [this](int t) {
    const TakeEntry& e = doc_->project().takes.at(ix(t));
    emit message(tr("%1 now has the sensors of %2 (%3); right-click each to set where it was worn")
                     .arg(QString::fromStdString(e.name), QString::fromStdString(e.sensor.filename().string()))
                     .arg(e.sensors.size()));
  });
  connect(doc_, &Document::labels_changed, this, [this](int t) {
    if (QTreeWidgetItem* item = browser_->topLevelItem(t)) item->setText(1, label_names(doc_->project().takes[ix(t)]));
  });
  update_actions();
  connect(doc_, &Document::project_opened, this, [this]() {
    take_ = sensor_ = -1;
    plot_->clear();
    fill();
  });
  connect(doc_, &Document::takes_changed, this, [this]() {
    if (take_ >= static_cast<int>(doc_->project().takes.size())) {  // its import was undone
      take_ = sensor_ = -1;
      plot_->clear();
    }
    fill();
  });
  browser_->setContextMenuPolicy(Qt::CustomContextMenu);
  connect(browser_, &QTreeWidget::customContextMenuRequested, this, [this](const QPoint& at) {
    const QTreeWidgetItem* item = browser_->itemAt(at);
    if (!item) return;
    const int t = item->data(0, Qt::UserRole).toInt(), s = item->data(0, Qt::UserRole + 1).toInt();
    QMenu* menu = nullptr;
    if (s >= 0) {
      menu = site_menu(t, s);
    } else {  // a take's own line
      menu = new QMenu(browser_);
      menu->setAttribute(Qt::WA_DeleteOnClose);
      menu->addAction(tr("Attach sensor file..."), this, [this, t]() { choose_sensor_file(t); });
      menu->addAction(tr("Synchronise this take"), this, [this, t]() { synchronise({t}); })
          ->setEnabled(!doc_->project().takes[ix(t)].sensors.empty() && !sync_job_->running());
    }
    if (menu) menu->popup(browser_->viewport()->mapToGlobal(at));
  });
  connect(browser_, &QTreeWidget::itemSelectionChanged, this, [this]() {
    update_actions();
    const auto items = browser_->selectedItems();
    if (items.isEmpty()) return;
    const int s = items.front()->data(0, Qt::UserRole + 1).toInt();
    emit selected(items.front()->data(0, Qt::UserRole).toInt(), s < 0 ? 0 : s);
  });
  connect(plot_, &SignalPlot::offset_dragged, this, [this](double o) {
    if (take_ >= 0 && sensor_ >= 0) doc_->set_sync_offset(take_, sensor_, o);
  });
  connect(doc_, &Document::sync_changed, this, [this](int t, int s) {
    update_sensor_item(t, s);
    if (t == take_ && s == sensor_) {
      const SensorEntry& e = doc_->project().takes[ix(t)].sensors[ix(s)];
      if (e.site != shown_site_) {  // placed elsewhere: another virtual signal
        show_sensor(t, s);
        if (!e.site.empty())
          emit message(
              tr("Sensor %1 is worn at %2").arg(QString::fromStdString(e.name), QString::fromStdString(e.site)));
      } else {
        plot_->set_offset(e.sync.offset_s);
      }
    }
    emit sync_changed(t, s);
  });
}

QMenu* TakesController::site_menu(int t, int s) {
  const Project& p = doc_->project();
  if (t < 0 || t >= static_cast<int>(p.takes.size()) || s < 0 || s >= static_cast<int>(p.takes[ix(t)].sensors.size()))
    return nullptr;
  const auto take = doc_->loaded_take(t);
  if (!take) {
    doc_->request_take(t);
    emit message(tr("Loading %1 to list its joints; right-click again in a moment")
                     .arg(QString::fromStdString(p.takes[ix(t)].name)));
    return nullptr;
  }
  auto* menu = new QMenu(tr("Site of %1").arg(QString::fromStdString(p.takes[ix(t)].sensors[ix(s)].name)), browser_);
  menu->setAttribute(Qt::WA_DeleteOnClose);
  menu->addSection(tr("Worn at"));
  const std::string current = p.takes[ix(t)].sensors[ix(s)].site;
  for (const std::string& site : sensor_sites(*take)) {
    QAction* a = menu->addAction(QString::fromStdString(site));
    a->setCheckable(true);
    a->setChecked(site == current);
    connect(a, &QAction::triggered, this, [this, t, s, site]() { doc_->set_sensor_site(t, s, site); });
  }
  if (menu->actions().size() <= 1) {
    menu->addAction(tr("(the take has no joints or markers)"))->setEnabled(false);
  } else if (take->skeleton) {
    menu->addSeparator();
    menu->addAction(tr("Click the joint in the viewport..."), this, [this, t, s]() { emit pick_site_requested(t, s); });
  }
  return menu;
}

std::vector<int> TakesController::selected_takes() const {
  std::set<int> takes;
  for (const QTreeWidgetItem* item : browser_->selectedItems()) takes.insert(item->data(0, Qt::UserRole).toInt());
  return {takes.begin(), takes.end()};
}

void TakesController::update_actions() {
  const bool idle = doc_->is_open() && !sync_job_->running();
  bool any_sensor = false;
  for (const auto& t : doc_->project().takes) any_sensor = any_sensor || !t.sensors.empty();
  sync_all_->setEnabled(idle && any_sensor);
  sync_selected_->setEnabled(idle && !selected_takes().empty());
  attach_->setEnabled(doc_->is_open() && selected_takes().size() == 1);
}

bool TakesController::synchronise(std::vector<int> takes) {
  if (sync_job_->running()) {
    emit message(tr("A synchronisation is running; wait for it or cancel it"));
    return false;
  }
  std::erase_if(takes, [this](int t) {
    return t < 0 || t >= static_cast<int>(doc_->project().takes.size()) || doc_->project().takes[ix(t)].sensors.empty();
  });
  if (takes.empty()) {
    emit message(tr("Nothing to synchronise: no sensor in the takes chosen (attach a sensor file first)"));
    return false;
  }
  const int n = static_cast<int>(takes.size());
  sync_job_->start(doc_->project(), std::move(takes));
  if (dialogs_) {
    progress_ =
        new QProgressDialog(tr("Synchronising the sensors of %1 takes").arg(n), tr("Cancel"), 0, n, browser_->window());
    progress_->setWindowTitle(tr("Synchronise"));
    progress_->setMinimumDuration(300);
    progress_->setWindowModality(Qt::WindowModal);
    connect(progress_, &QProgressDialog::canceled, sync_job_, &SyncJob::cancel);
  }
  emit message(tr("Synchronising the sensors of %1 takes...").arg(n));
  update_actions();
  return true;
}

void TakesController::end_sync() {
  if (progress_) progress_->deleteLater();
  progress_ = nullptr;
  update_actions();
}

void TakesController::choose_sensor_file(int t) {
  if (t < 0 || t >= static_cast<int>(doc_->project().takes.size())) return;
  const TakeEntry& e = doc_->project().takes[ix(t)];
  const QString path = QFileDialog::getOpenFileName(
      browser_->window(), tr("Attach sensor file to %1").arg(QString::fromStdString(e.name)),
      QString::fromStdString(e.motion.parent_path().string()), tr("Accelerometer CSV (*.csv);;All files (*)"));
  if (!path.isEmpty()) attach_sensor(t, path);
}

void TakesController::attach_sensor(int t, const QString& file) {
  emit message(tr("Reading %1...").arg(QFileInfo(file).fileName()));
  doc_->attach_sensor(t, file.toStdString());
}

void TakesController::fill() {
  const QSignalBlocker block(browser_);
  browser_->clear();
  const Project& p = doc_->project();
  for (std::size_t t = 0; t < p.takes.size(); ++t) {
    auto* item = new QTreeWidgetItem(browser_, {QString::fromStdString(p.takes[t].name)});
    item->setText(1, label_names(p.takes[t]));
    item->setData(0, Qt::UserRole, static_cast<int>(t));
    item->setData(0, Qt::UserRole + 1, -1);
    for (std::size_t s = 0; s < p.takes[t].sensors.size(); ++s) {
      auto* child = new QTreeWidgetItem(item);
      child->setData(0, Qt::UserRole, static_cast<int>(t));
      child->setData(0, Qt::UserRole + 1, static_cast<int>(s));
      update_sensor_item(static_cast<int>(t), static_cast<int>(s));
    }
  }
  browser_->expandAll();
  update_actions();
}

void TakesController::update_sensor_item(int t, int s) {
  QTreeWidgetItem* take_item = browser_->topLevelItem(t);
  if (!take_item || s < 0 || s >= take_item->childCount()) return;
  const SensorEntry& e = doc_->project().takes[ix(t)].sensors[ix(s)];
  QTreeWidgetItem* item = take_item->child(s);
  item->setText(0, e.site.empty()
                       ? tr("%1 (no site: right-click to set)").arg(QString::fromStdString(e.name))
                       : QStringLiteral("%1 @ %2").arg(QString::fromStdString(e.name), QString::fromStdString(e.site)));
  const char* source = e.sync.source == SensorSync::Source::manual      ? "manual"
                       : e.sync.source == SensorSync::Source::automatic ? "auto"
                                                                        : "not synchronised";
  item->setText(1, tr("%1 s (%2, confidence %3)")
                       .arg(e.sync.offset_s, 0, 'f', 3)
                       .arg(QString::fromLatin1(source))
                       .arg(e.sync.confidence, 0, 'f', 2));
}

void TakesController::show_sensor(int t, int s) {
  const auto take = doc_->loaded_take(t);
  const Project& p = doc_->project();
  take_ = take ? t : -1;
  sensor_ = take && s >= 0 && s < static_cast<int>(p.takes[ix(t)].sensors.size()) ? s : -1;
  if (sensor_ < 0) {
    plot_->clear();
    return;
  }
  const SensorEntry& se = p.takes[ix(t)].sensors[ix(sensor_)];
  shown_site_ = se.site;
  if (se.site.empty()) {
    plot_->clear();
    emit message(tr("Sensor %1 has no site yet: right-click it in the take list to choose the joint it was worn at")
                     .arg(QString::fromStdString(se.name)));
    return;
  }
  const SensorStream* measured = nullptr;
  for (const auto& stream : take->sensors)
    if (stream.name == se.name) measured = &stream;
  try {
    const auto reference = doc_->virtual_sensor(t, sensor_);
    if (measured && reference)
      plot_->set_signals(*measured, *reference, se.sync.offset_s, se.sync.rate_ratio);
    else
      plot_->clear();
  } catch (const std::exception& e) {
    plot_->clear();
    emit message(QString::fromUtf8(e.what()));
  }
}

}  // namespace mg::editor
