#include "editor/views/graph_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QSplitter>
#include <QToolButton>
#include <QTreeWidget>
#include <QVBoxLayout>
#include <cmath>

#include "core/base/index.h"
#include "core/review/review_report.h"

namespace mg::editor {
namespace {

constexpr int kRowRole = Qt::UserRole + 1;

QString count(std::size_t n, const QString& one, const QString& many) {
  return QStringLiteral("%1 %2").arg(QLocale().toString(static_cast<qulonglong>(n)), n == 1 ? one : many);
}

}  // namespace

GraphPanel::GraphPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(2);
  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(4, 2, 4, 0);
  scope_ = new QComboBox(this);
  scope_->addItems({tr("of the selection"), tr("of the selection, the rest faint"), tr("all")});
  scope_->setToolTip(
      tr("Which transitions are drawn: those of the selected nodes, arc or pruning row (with "
         "nothing selected, those of the take shown), the same with the rest faint, or all"));
  colour_ = new QComboBox(this);
  colour_->addItems(
      {tr("distance D"), tr("foot skate (cm)"), tr("angular velocity jump (deg/s)"), tr("root speed change (m/s)")});
  colour_->setToolTip(
      tr("What colours the transitions drawn (the measures once the Transitions dock has "
         "measured them)"));
  removed_ = new QCheckBox(tr("Show removed"), this);
  removed_->setChecked(true);
  summary_button_ = new QToolButton(this);
  summary_button_->setText(tr("Pruning summary"));
  summary_button_->setCheckable(true);
  summary_button_->setChecked(true);
  bar->addWidget(new QLabel(tr("Transitions:"), this));
  bar->addWidget(scope_);
  bar->addSpacing(8);
  bar->addWidget(new QLabel(tr("Colour by:"), this));
  bar->addWidget(colour_);
  bar->addSpacing(8);
  bar->addWidget(removed_);
  bar->addStretch(1);
  bar->addWidget(summary_button_);
  layout->addLayout(bar);

  auto* split = new QSplitter(Qt::Horizontal, this);
  view_ = new GraphView(split);
  pruning_ = new QTreeWidget(split);
  pruning_->setHeaderLabels({tr("What pruning removed")});
  pruning_->setToolTip(tr("Click a row to select those elements in the graph"));
  pruning_->setMinimumWidth(120);
  pruning_->setRootIsDecorated(true);
  split->addWidget(view_);
  split->addWidget(pruning_);
  split->setStretchFactor(0, 4);
  split->setStretchFactor(1, 1);
  split->setSizes({800, 260});
  layout->addWidget(split, 1);
  setMinimumSize(160, 100);
  set_measures({}, {});

  connect(scope_, &QComboBox::currentIndexChanged, this,
          [this](int i) { view_->set_scope(static_cast<GraphView::Scope>(i)); });
  connect(colour_, &QComboBox::currentIndexChanged, this, [this](int i) { set_colouring(static_cast<Colouring>(i)); });
  connect(removed_, &QCheckBox::toggled, view_, &GraphView::set_show_removed);
  connect(view_, &GraphView::show_removed_changed, removed_, &QCheckBox::setChecked);
  connect(summary_button_, &QToolButton::toggled, pruning_, &QWidget::setVisible);
  connect(pruning_, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* item) { select_row(item); });
}

void GraphPanel::set_graph(std::shared_ptr<const MotionGraph> graph) {
  const bool same_edges = graph && graph_ && graph->edges.size() == graph_->edges.size();
  graph_ = graph;
  if (!same_edges) quality_.clear(), measured_.clear();  // measures of another graph
  view_->set_graph(std::move(graph));
  apply_colouring();
  fill_pruning();
}

void GraphPanel::set_measures(std::vector<TransitionQuality> quality, std::vector<bool> measured) {
  quality_ = std::move(quality);
  measured_ = std::move(measured);
  const bool known = !quality_.empty() && quality_.size() == measured_.size();
  for (int i = 1; i < colour_->count(); ++i) {
    // Disabled entries of a combo's standard model: the item's flags.
    colour_->setItemData(i, known ? QVariant() : QVariant(0), Qt::UserRole - 1);
  }
  if (!known && colouring_ != Colouring::distance) colour_->setCurrentIndex(0);
  apply_colouring();
}

void GraphPanel::set_colouring(Colouring c) {
  colouring_ = c;
  if (colour_->currentIndex() != static_cast<int>(c)) colour_->setCurrentIndex(static_cast<int>(c));
  apply_colouring();
}

void GraphPanel::apply_colouring() {
  const bool known =
      graph_ && !quality_.empty() && quality_.size() == graph_->edges.size() && measured_.size() == quality_.size();
  if (colouring_ == Colouring::distance || !known) return view_->set_colours({}, {});
  // The measures' colourings follow distance in report_measures()'s order.
  const ReportMeasure& measure = report_measures().at(static_cast<std::size_t>(colouring_) - 1);
  std::vector<double> values(quality_.size(), std::nan(""));
  for (std::size_t e = 0; e < quality_.size(); ++e)
    if (measured_[e]) values[e] = measure.value(quality_[e]);
  view_->set_colours(colour_->itemText(static_cast<int>(colouring_)), std::move(values));
}

void GraphPanel::fill_pruning() {
  pruning_->clear();
  rows_.clear();
  if (!graph_) return;
  const PruningSummary s = pruning_summary(*graph_);
  auto add = [&](QTreeWidgetItem* parent, const QString& text, Selection sel) {
    auto* item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(pruning_);
    item->setText(0, text);
    item->setToolTip(0, text);
    if (!sel.nodes.empty() || !sel.edges.empty()) {
      item->setData(0, kRowRole, static_cast<int>(rows_.size()));
      sel.what = text;
      rows_.push_back(std::move(sel));
    }
    return item;
  };
  add(nullptr,
      tr("Kept: %1, %2, %3")
          .arg(count(ix(s.kept_nodes), tr("node"), tr("nodes")), count(ix(s.kept_clips), tr("clip"), tr("clips")),
               count(ix(s.kept_transitions), tr("transition"), tr("transitions"))),
      {});
  for (const PruningGroup& g : s.reasons) {
    // Each kind of element the reason removed: a part of the row's text and a row of its own.
    const struct {
      const std::vector<int>* ids;
      bool nodes;
      QString one, many;
    } kinds[] = {{&g.nodes, true, tr("node"), tr("nodes")},
                 {&g.clips, false, tr("clip"), tr("clips")},
                 {&g.transitions, false, tr("transition"), tr("transitions")},
                 {&g.self_loops, false, tr("self loop"), tr("self loops")}};
    QStringList parts;
    Selection all;
    for (const auto& k : kinds)
      if (!k.ids->empty()) {
        parts << count(k.ids->size(), k.one, k.many);
        auto& into = k.nodes ? all.nodes : all.edges;
        into.insert(into.end(), k.ids->begin(), k.ids->end());
      }
    const QString reason = QString::fromLatin1(to_string(g.reason)).replace(QLatin1Char('_'), QLatin1Char(' '));
    auto* top = add(nullptr, tr("%1: %2").arg(reason, parts.join(QStringLiteral(", "))), std::move(all));
    for (const auto& k : kinds)
      if (!k.ids->empty())
        add(top, count(k.ids->size(), k.one, k.many), k.nodes ? Selection{*k.ids, {}, {}} : Selection{{}, *k.ids, {}});
  }
  const auto lost = s.labels_that_lost_clips();
  auto* labels =
      add(nullptr, lost.empty() ? tr("No label lost a clip") : tr("Labels that lost clips: %1").arg(lost.size()), {});
  for (const LabelLoss* l : lost)
    add(labels,
        tr("%1: %2 of %3 clips removed")
            .arg(QString::fromStdString(l->label))
            .arg(l->removed_clips.size())
            .arg(l->clips),
        {{}, l->removed_clips, {}});
  labels->setExpanded(true);
}

void GraphPanel::select_row(QTreeWidgetItem* item) {
  if (!item) return;
  const QVariant row = item->data(0, kRowRole);
  if (!row.isValid()) return;
  const Selection& sel = rows_.at(static_cast<std::size_t>(row.toInt()));
  view_->select_elements(sel.nodes, sel.edges);
  emit message(tr("Selected: %1").arg(sel.what));
}

}  // namespace mg::editor
