#include "editor/views/playback_panel.h"

#include <QComboBox>
#include <QFormLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QVBoxLayout>

#include "core/base/index.h"
#include "editor/views/search_settings_edit.h"

namespace mg::editor {

PlaybackPanel::PlaybackPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout();
  takes_ = new QComboBox(this);
  takes_->setToolTip(tr("A recorded take whose sensors drive the graph as if they arrived live"));
  form->addRow(tr("Sensor take"), takes_);
  settings_ = new SearchSettingsEdit(form, this);
  layout->addLayout(form);
  play_ = new QPushButton(tr("Play through the graph"), this);
  layout->addWidget(play_);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 100);
  bar_->hide();
  layout->addWidget(bar_);
  step_ = new QLabel(tr("Build or open a graph, then choose a take."), this);
  step_->setWordWrap(true);
  step_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(step_);
  layout->addStretch(1);
  connect(play_, &QPushButton::clicked, this, [this]() {
    if (busy_) {
      emit cancel_requested();
      return;
    }
    const int i = takes_->currentIndex();
    if (i < 0 || i >= static_cast<int>(indices_.size())) return;
    SearchSettings settings;
    QString error;
    if (!settings_->settings(&settings, &error, base_)) {
      show_step(error);
      return;
    }
    emit play_requested(indices_[ix(i)], settings);
  });
  set_ready(false);
}

void PlaybackPanel::set_takes(const QStringList& names, const std::vector<int>& indices) {
  takes_->clear();
  takes_->addItems(names);
  indices_ = indices;
  set_ready(ready_);
}

void PlaybackPanel::set_settings(const SearchSettings& settings) {
  base_ = settings;
  settings_->set_settings(settings);
}

void PlaybackPanel::set_ready(bool ready) {
  ready_ = ready;
  play_->setEnabled(busy_ || (ready_ && !indices_.empty()));
}

void PlaybackPanel::set_busy(bool busy, double fraction) {
  busy_ = busy;
  bar_->setVisible(busy);
  bar_->setValue(static_cast<int>(100 * fraction));
  play_->setText(busy ? tr("Cancel") : tr("Play through the graph"));
  set_ready(ready_);
}

void PlaybackPanel::show_step(const QString& text) { step_->setText(text); }

QString PlaybackPanel::step_text() const { return step_->text(); }

}  // namespace mg::editor
