#include "editor/views/build_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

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
    static const QStringList order{QStringLiteral("takes"),   QStringLiteral("distance"), QStringLiteral("candidates"),
                                   QStringLiteral("graph"),   QStringLiteral("prune"),    QStringLiteral("merge"),
                                   QStringLiteral("default"), QStringLiteral("done")};
    // Loading the takes and the distances are most of the work; the rest shares the last tenth.
    const int k = static_cast<int>(order.indexOf(stage));
    const double overall = k <= 0 ? 0.2 * f : k == 1 ? 0.2 + 0.7 * f : 0.9 + 0.1 * (k - 2) / 6.0;
    bar_->setValue(static_cast<int>(1000 * overall));
    stage_->setText(tr("Building: %1 (%2 %)").arg(stage).arg(static_cast<int>(100 * f)));
  });
  connect(job_, &BuildGraphJob::finished, this, [this](const std::shared_ptr<const BuiltGraph>& b) {
    doc_->take_build(b);
    stage_->setText(tr("Built: %1 nodes, %2 transitions").arg(b->stats.nodes).arg(b->stats.transitions));
    bar_->setValue(1000);
    build_->setEnabled(true);
    emit built();
    accept();
  });
  connect(job_, &BuildGraphJob::failed, this, [this](const QString& m) {
    stage_->setText(tr("Failed: %1").arg(m));
    build_->setEnabled(true);
  });
  connect(job_, &BuildGraphJob::cancelled, this, [this]() {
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

void BuildDialog::start() {
  if (job_->running() || !doc_->is_open()) return;
  build_->setEnabled(false);
  stage_->setText(tr("Starting"));
  job_->start(doc_->project(), params());
}

}  // namespace mg::editor
