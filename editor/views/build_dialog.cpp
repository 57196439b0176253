#include "editor/views/build_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "core/base/index.h"
#include "editor/document/document.h"

namespace mg::editor {

BuildDialog::BuildDialog(Document* doc, QWidget* parent) : QDialog(parent), doc_(doc), job_(new BuildGraphJob(this)) {
  setWindowTitle(tr("Build motion graph"));
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout();
  const GraphParams defaults = doc->graph() ? doc->graph()->params : GraphParams{};
  window_ = new QSpinBox(this);
  window_->setRange(1, 240);
  window_->setValue(defaults.window);
  window_->setSuffix(tr(" frames"));
  window_->setToolTip(tr("Frames compared after each frame of a pair (and blended in a transition)"));
  form->addRow(tr("Window k"), window_);
  quantile_ = new QDoubleSpinBox(this);
  quantile_->setRange(0.01, 50);
  quantile_->setDecimals(2);
  quantile_->setValue(100 * defaults.threshold_quantile);
  quantile_->setSuffix(tr(" % of pairs"));
  form->addRow(tr("Threshold"), quantile_);
  use_absolute_ = new QCheckBox(tr("Absolute distance instead"), this);
  absolute_ = new QDoubleSpinBox(this);
  absolute_->setDecimals(6);
  absolute_->setRange(1e-6, 1e6);
  absolute_->setValue(defaults.threshold > 0 ? defaults.threshold : 0.01);
  absolute_->setEnabled(false);
  use_absolute_->setChecked(defaults.threshold > 0);
  connect(use_absolute_, &QCheckBox::toggled, this, [this](bool on) {
    absolute_->setEnabled(on);
    quantile_->setEnabled(!on);
  });
  form->addRow(use_absolute_, absolute_);
  per_label_ = new QCheckBox(tr("Keep the largest connected part of every label"), this);
  per_label_->setChecked(defaults.prune_per_label);
  form->addRow(tr("Pruning"), per_label_);
  keep_poses_ = new QCheckBox(tr("Keep the current default poses (else pick them from still frames)"), this);
  keep_poses_->setChecked(doc->graph() && !doc->graph()->params.default_poses.empty());
  keep_poses_->setEnabled(keep_poses_->isChecked());
  form->addRow(tr("Default poses"), keep_poses_);
  layout->addLayout(form);
  stage_ = new QLabel(tr("Ready"), this);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 1000);
  bar_->setValue(0);
  layout->addWidget(stage_);
  layout->addWidget(bar_);
  // Each stage on a row: waiting, its fraction and time left while it runs, the time it took.
  stage_rows_ = new QGridLayout();
  stage_rows_->setColumnStretch(1, 1);
  for (std::size_t k = 0; k < stages_.stages().size(); ++k) {
    auto* title = new QLabel(QString::fromStdString(stages_.stages()[k].title), this);
    auto* state = new QLabel(this);
    stage_rows_->addWidget(title, static_cast<int>(k), 0);
    stage_rows_->addWidget(state, static_cast<int>(k), 1);
    stage_labels_.emplace_back(title, state);
  }
  layout->addLayout(stage_rows_);
  show_stages();
  tick_.setInterval(500);
  connect(&tick_, &QTimer::timeout, this, [this]() {
    stages_.tick(static_cast<double>(clock_.elapsed()) / 1000);
    show_stages();
  });
  auto* buttons = new QDialogButtonBox(this);
  build_ = buttons->addButton(tr("Build"), QDialogButtonBox::AcceptRole);
  cancel_ = buttons->addButton(QDialogButtonBox::Cancel);
  layout->addWidget(buttons);
  connect(build_, &QPushButton::clicked, this, &BuildDialog::start);
  connect(cancel_, &QPushButton::clicked, this, [this]() {
    if (job_->running())
      job_->cancel();
    else
      reject();
  });
  connect(job_, &BuildGraphJob::progress, this, [this](const QString& stage, double f) {
    stages_.report(stage.toStdString(), f, static_cast<double>(clock_.elapsed()) / 1000);
    show_stages();
  });
  connect(job_, &BuildGraphJob::finished, this, [this](const std::shared_ptr<const BuiltGraph>& b) {
    tick_.stop();
    stages_.report("done", 1, static_cast<double>(clock_.elapsed()) / 1000);
    show_stages();
    doc_->take_build(b);
    stage_->setText(tr("Built: %1 nodes, %2 transitions").arg(b->stats.nodes).arg(b->stats.transitions));
    bar_->setValue(1000);
    build_->setEnabled(true);
    emit built();
    accept();
  });
  connect(job_, &BuildGraphJob::failed, this, [this](const QString& m) {
    tick_.stop();
    stage_->setText(tr("Failed: %1").arg(m));
    build_->setEnabled(true);
  });
  connect(job_, &BuildGraphJob::cancelled, this, [this]() {
    tick_.stop();
    stage_->setText(tr("Cancelled; the graph is unchanged"));
    bar_->setValue(0);
    build_->setEnabled(true);
  });
}

GraphParams BuildDialog::params() const {
  GraphParams p = doc_->graph() ? doc_->graph()->params : GraphParams{};
  p.window = window_->value();
  p.threshold = use_absolute_->isChecked() ? absolute_->value() : 0;
  p.threshold_quantile = quantile_->value() / 100;
  p.prune_per_label = per_label_->isChecked();
  if (!keep_poses_->isChecked()) p.default_poses.clear();
  return p;
}

void BuildDialog::set_quantile(double q) { quantile_->setValue(100 * q); }

QString BuildDialog::stage_text(int k) const {
  const auto& s = stages_.stages().at(ix(k));
  switch (s.state) {
    case BuildProgress::State::waiting:
      return tr("waiting");
    case BuildProgress::State::done:
      return tr("done in %1 s").arg(s.seconds, 0, 'f', 1);
    case BuildProgress::State::running:
      break;
  }
  const auto left = stages_.left_s();
  if (s.fraction <= 0) return tr("running for %1 s").arg(s.seconds, 0, 'f', 0);
  return left ? tr("%1 %, %2 left")
                    .arg(static_cast<int>(100 * s.fraction))
                    .arg(QString::fromStdString(BuildProgress::duration(*left)))
              : tr("%1 %, estimating the time left").arg(static_cast<int>(100 * s.fraction));
}

void BuildDialog::show_stages() {
  const int running = stages_.running();
  for (std::size_t k = 0; k < stage_labels_.size(); ++k) {
    auto [title, state] = stage_labels_[k];
    state->setText(stage_text(static_cast<int>(k)));
    QFont f = title->font();
    f.setBold(static_cast<int>(k) == running);
    title->setFont(f);
    state->setFont(f);
    const bool waiting = stages_.stages()[k].state == BuildProgress::State::waiting;
    title->setEnabled(!waiting);
    state->setEnabled(!waiting);
  }
  bar_->setValue(static_cast<int>(1000 * stages_.overall()));
  if (running >= 0)
    stage_->setText(tr("Building: %1").arg(QString::fromStdString(stages_.stages()[ix(running)].title)));
}

void BuildDialog::start() {
  if (job_->running() || !doc_->is_open()) return;
  build_->setEnabled(false);
  stage_->setText(tr("Starting"));
  stages_ = BuildProgress();
  clock_.start();
  tick_.start();
  show_stages();
  job_->start(doc_->project(), params());
}

}  // namespace mg::editor
