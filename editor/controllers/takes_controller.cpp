#include "editor/controllers/takes_controller.h"

#include <QHeaderView>
#include <QMenu>
#include <QSignalBlocker>
#include <QTreeWidget>

#include "core/base/index.h"
#include "core/database/take_sync.h"
#include "editor/document/document.h"
#include "editor/views/signal_plot.h"

namespace mg::editor {

TakesController::TakesController(Document* doc, QWidget* view_parent)
    : QObject(view_parent), doc_(doc), browser_(new QTreeWidget(view_parent)), plot_(new SignalPlot(view_parent)) {
  browser_->setHeaderLabels({tr("Take / sensor"), tr("Sync")});
  browser_->header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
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
    if (!item || item->data(0, Qt::UserRole + 1).toInt() < 0) return;  // a take's own line
    if (QMenu* menu = site_menu(item->data(0, Qt::UserRole).toInt(), item->data(0, Qt::UserRole + 1).toInt()))
      menu->popup(browser_->viewport()->mapToGlobal(at));
  });
  connect(browser_, &QTreeWidget::itemSelectionChanged, this, [this]() {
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
  if (menu->actions().size() <= 1) menu->addAction(tr("(the take has no joints or markers)"))->setEnabled(false);
  return menu;
}

void TakesController::fill() {
  const QSignalBlocker block(browser_);
  browser_->clear();
  const Project& p = doc_->project();
  for (std::size_t t = 0; t < p.takes.size(); ++t) {
    auto* item = new QTreeWidgetItem(browser_, {QString::fromStdString(p.takes[t].name)});
    QStringList labels;
    for (const auto& l : p.takes[t].labels)
      if (!labels.contains(QString::fromStdString(l.name))) labels << QString::fromStdString(l.name);
    item->setText(1, labels.join(QStringLiteral(", ")));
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
