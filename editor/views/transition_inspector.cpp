#include "editor/views/transition_inspector.h"

#include <numeric>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPushButton>
#include <QTableView>
#include <QVBoxLayout>
#include <cmath>

#include "core/base/index.h"

namespace mg::editor {

// ---- the model ----

void TransitionTableModel::set_graph(std::shared_ptr<const MotionGraph> graph, std::vector<TransitionQuality> quality,
                                     std::vector<bool> measured, const std::vector<TransitionReview>& reviews) {
  beginResetModel();
  graph_ = std::move(graph);
  edges_.clear();
  node_labels_.clear();
  quality_ = std::move(quality);
  measured_ = std::move(measured);
  if (graph_) {
    // Joined once per node: a graph has far fewer nodes than transitions.
    const auto after = labels_into(*graph_);
    node_labels_.resize(after.size());
    for (std::size_t v = 0; v < after.size(); ++v)
      for (const auto& l : after[v]) node_labels_[v] += (node_labels_[v].empty() ? "" : ", ") + l;
    for (int e = 0; e < static_cast<int>(graph_->edges.size()); ++e)
      if (graph_->edge(e).kind == EdgeKind::transition) edges_.push_back(e);
  }
  reviews_ = reviews;
  match_reviews();
  order_rows();
  endResetModel();
}

void TransitionTableModel::set_reviews(const std::vector<TransitionReview>& reviews) {
  reviews_ = reviews;
  match_reviews();
  if (!edges_.empty()) emit dataChanged(index(0, 0), index(rowCount() - 1, kColumns - 1));
}

void TransitionTableModel::match_reviews() {
  review_.assign(edges_.size(), -1);
  if (!graph_) return;
  const std::vector<int> by_edge = reviews_by_edge(*graph_, reviews_);
  for (std::size_t r = 0; r < edges_.size(); ++r) review_[r] = by_edge[ix(edges_[r])];
}

int TransitionTableModel::row_of(int edge) const {
  return edge >= 0 && static_cast<std::size_t>(edge) < row_of_edge_.size() ? row_of_edge_[ix(edge)] : -1;
}

void TransitionTableModel::order_rows() {
  const std::size_t n = edges_.size();
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  if (graph_ && sort_column_ >= 0) {
    // Keys once per row, then one stable sort of the row numbers: the proxy's sort, asking for a
    // QVariant (or even a number) through model indices at every comparison, froze the window
    // for seconds on a graph of 500,000 transitions.
    const bool up = sort_order_ == Qt::AscendingOrder;
    double x = 0;
    if (n > 0 && sort_number(0, sort_column_, &x)) {
      std::vector<double> key(n);
      for (std::size_t r = 0; r < n; ++r) sort_number(static_cast<int>(r), sort_column_, &key[r]);
      std::stable_sort(perm.begin(), perm.end(),
                       [&](int a, int b) { return up ? key[ix(a)] < key[ix(b)] : key[ix(b)] < key[ix(a)]; });
    } else {
      std::vector<QString> key(n);
      for (std::size_t r = 0; r < n; ++r)
        key[r] = data(index(static_cast<int>(r), sort_column_), Qt::DisplayRole).toString();
      std::stable_sort(perm.begin(), perm.end(),
                       [&](int a, int b) { return up ? key[ix(a)] < key[ix(b)] : key[ix(b)] < key[ix(a)]; });
    }
  }
  const auto permute = [&](auto& v) {
    auto old = v;
    for (std::size_t r = 0; r < n; ++r) v[r] = old[ix(perm[r])];
  };
  permute(edges_);
  permute(review_);
  row_of_edge_.assign(graph_ ? graph_->edges.size() : 0, -1);
  for (std::size_t r = 0; r < n; ++r) row_of_edge_[ix(edges_[r])] = static_cast<int>(r);
}

void TransitionTableModel::sort(int column, Qt::SortOrder order) {
  sort_column_ = column;
  sort_order_ = order;
  emit layoutAboutToBeChanged({}, QAbstractItemModel::VerticalSortHint);
  const QModelIndexList before = persistentIndexList();
  std::vector<int> edge_of_before;
  edge_of_before.reserve(static_cast<std::size_t>(before.size()));
  for (const QModelIndex& i : before) edge_of_before.push_back(edges_[ix(i.row())]);
  order_rows();
  QModelIndexList after;
  after.reserve(before.size());
  for (qsizetype k = 0; k < before.size(); ++k)
    after.push_back(index(row_of(edge_of_before[ix(k)]), before[k].column()));
  changePersistentIndexList(before, after);
  emit layoutChanged({}, QAbstractItemModel::VerticalSortHint);
}

const TransitionReview* TransitionTableModel::review_at(int row) const {
  const int r = review_.at(ix(row));
  return r >= 0 ? &reviews_[ix(r)] : nullptr;
}

bool TransitionTableModel::measured(int row) const {
  const auto e = static_cast<std::size_t>(edges_.at(ix(row)));
  return e < measured_.size() && measured_[e];
}

TransitionTableModel::Progress TransitionTableModel::progress() const {
  Progress p;
  for (std::size_t r = 0; r < edges_.size(); ++r) {
    const GraphEdge& e = graph_->edge(edges_[r]);
    if (!e.alive() && e.removed != Removal::rejected) continue;
    ++p.total;
    if (review_[r] >= 0) {
      ++p.reviewed;
      p.rejected += reviews_[ix(review_[r])].mark == TransitionReview::Mark::rejected;
    }
  }
  return p;
}

std::string TransitionTableModel::take_of(int row, bool destination) const {
  const GraphEdge& e = graph_->edge(edges_.at(ix(row)));
  return graph_->takes[ix(graph_->node(destination ? e.to : e.from).take)].name;
}

int TransitionTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(edges_.size());
}
int TransitionTableModel::columnCount(const QModelIndex& parent) const { return parent.isValid() ? 0 : kColumns; }

QVariant TransitionTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const char* names[] = {"Source",     "Destination", "Leads into", "Distance", "Turn",
                                "Skate (cm)", "Jump (°/s)",  "Root (m/s)", "Status",   "Review"};
  return tr(names[section]);
}

bool TransitionTableModel::sort_number(int row, int column, double* value) const {
  const int edge = edges_[ix(row)];
  const GraphEdge& e = graph_->edge(edge);
  const bool have = measured(row);
  const TransitionQuality* q = have ? &quality_[ix(edge)] : nullptr;
  switch (column) {
    case kDistance:
      *value = e.distance;
      return true;
    case kTurn:
      *value = std::abs(e.alignment.theta * 180 / M_PI);
      return true;
    case kSkate:
      *value = q ? q->foot_skate_cm : -1.0;
      return true;
    case kJump:
      *value = q ? q->max_angular_velocity_jump_dps : -1.0;
      return true;
    case kRoot:
      *value = q ? q->root_speed_change_mps : -1.0;
      return true;
    default:
      return false;
  }
}

QVariant TransitionTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || !graph_) return {};
  const int row = index.row();
  const int edge = edges_[ix(row)];
  const GraphEdge& e = graph_->edge(edge);
  if (role == kEdgeRole) return edge;
  const bool have = measured(row);
  const TransitionQuality q = have ? quality_[ix(edge)] : TransitionQuality{};
  const TransitionReview* rv = review_at(row);
  const auto cut = [this](int node) {
    const GraphNode& n = graph_->node(node);
    const GraphTake& t = graph_->takes[ix(n.take)];
    return QStringLiteral("%1:%2").arg(QString::fromStdString(t.name)).arg(n.frame - t.first);
  };
  const double turn = e.alignment.theta * 180 / M_PI;
  if (role == kSortRole) {
    double x = 0;
    if (sort_number(row, index.column(), &x)) return x;
    return data(index, Qt::DisplayRole);
  }
  if (role == Qt::ForegroundRole && !e.alive()) return QColor(140, 140, 140);
  if (role == Qt::TextAlignmentRole && index.column() >= kDistance && index.column() <= kRoot)
    return QVariant(Qt::AlignRight | Qt::AlignVCenter);
  if (role == Qt::ToolTipRole && index.column() == kReview && rv && !rv->note.empty())
    return QString::fromStdString(rv->note);
  if (role != Qt::DisplayRole) return {};
  const QLocale c = QLocale::c();
  switch (index.column()) {
    case kSource:
      return cut(e.from);
    case kDestination:
      return cut(e.to);
    case kLabels:
      return QString::fromStdString(node_labels_[ix(e.to)]);
    case kDistance:
      return c.toString(e.distance, 'g', 4);
    case kTurn:
      return c.toString(turn, 'f', 1);
    case kSkate:
      return have ? c.toString(q.foot_skate_cm, 'f', 2) : QStringLiteral("...");
    case kJump:
      return have ? c.toString(q.max_angular_velocity_jump_dps, 'f', 0) : QStringLiteral("...");
    case kRoot:
      return have ? c.toString(q.root_speed_change_mps, 'f', 3) : QStringLiteral("...");
    case kStatus:
      return e.alive()                        ? tr("kept")
             : e.removed == Removal::rejected ? tr("rejected by review")
                                              : tr("removed: %1").arg(QString::fromLatin1(to_string(e.removed)));
    case kReview:
      return !rv ? QString()
                 : QString::fromLatin1(to_string(rv->mark)) + (rv->note.empty() ? QString() : QStringLiteral(" *"));
    default:
      return {};
  }
}

// ---- the filter ----

void TransitionFilter::set_take(const QString& take) {
  take_ = take;
  invalidateFilter();
}
void TransitionFilter::set_label(const QString& text) {
  label_ = text.trimmed();
  invalidateFilter();
}
void TransitionFilter::set_distance(double lo, double hi) {
  lo_ = lo;
  hi_ = hi;
  invalidateFilter();
}
void TransitionFilter::set_status(Status s) {
  status_ = s;
  invalidateFilter();
}
void TransitionFilter::set_unreviewed_only(bool on) {
  unreviewed_ = on;
  invalidateFilter();
}

void TransitionFilter::sort(int column, Qt::SortOrder order) {
  // The rows are sorted by the model (TransitionTableModel::sort); the filter keeps its order.
  sourceModel()->sort(column, order);
}

bool TransitionFilter::filterAcceptsRow(int row, const QModelIndex&) const {
  const auto* m = static_cast<const TransitionTableModel*>(sourceModel());
  const GraphEdge& e = m->graph()->edge(m->edge_at(row));
  if (status_ == Status::kept && !e.alive()) return false;
  if (status_ == Status::removed && e.alive()) return false;
  if (unreviewed_ && m->review_at(row)) return false;
  if (e.distance < lo_ || e.distance > hi_) return false;
  if (!take_.isEmpty() && QString::fromStdString(m->take_of(row, false)) != take_ &&
      QString::fromStdString(m->take_of(row, true)) != take_)
    return false;
  if (!label_.isEmpty() && !m->data(m->index(row, TransitionTableModel::kLabels), Qt::DisplayRole)
                                .toString()
                                .contains(label_, Qt::CaseInsensitive))
    return false;
  return true;
}

// ---- the widget ----

TransitionInspector::TransitionInspector(QWidget* parent)
    : QWidget(parent), model_(new TransitionTableModel(this)), filter_(new TransitionFilter(this)) {
  filter_->setSourceModel(model_);
  filter_->setSortRole(TransitionTableModel::kSortRole);
  auto* layout = new QVBoxLayout(this);
  auto* filters = new QHBoxLayout();
  take_ = new QComboBox(this);
  take_->setToolTip(tr("Only transitions leaving or entering this take"));
  label_ = new QLineEdit(this);
  label_->setPlaceholderText(tr("label"));
  label_->setToolTip(tr("Only transitions leading into clips with a label containing this"));
  lo_ = new QDoubleSpinBox(this);
  hi_ = new QDoubleSpinBox(this);
  for (QDoubleSpinBox* box : {lo_, hi_}) {
    box->setDecimals(4);
    box->setRange(0, 1e9);
    box->setSingleStep(0.001);
  }
  hi_->setSpecialValueText(tr("any"));  // 0: no upper limit
  lo_->setToolTip(tr("Least distance shown"));
  hi_->setToolTip(tr("Largest distance shown"));
  status_ = new QComboBox(this);
  status_->addItems({tr("kept and removed"), tr("kept"), tr("removed")});
  unreviewed_ = new QCheckBox(tr("unreviewed"), this);
  filters->addWidget(take_, 2);
  filters->addWidget(label_, 2);
  filters->addWidget(new QLabel(tr("distance"), this));
  filters->addWidget(lo_, 1);
  filters->addWidget(new QLabel(QStringLiteral("-"), this));
  filters->addWidget(hi_, 1);
  filters->addWidget(status_, 1);
  filters->addWidget(unreviewed_);
  layout->addLayout(filters);

  table_ = new QTableView(this);
  table_->setModel(filter_);
  table_->setSortingEnabled(true);
  table_->sortByColumn(TransitionTableModel::kDistance, Qt::AscendingOrder);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->hide();
  table_->verticalHeader()->setDefaultSectionSize(table_->fontMetrics().height() + 6);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->horizontalHeader()->setResizeContentsPrecision(200);  // sized from the first rows, not all
  table_->setAlternatingRowColors(true);
  layout->addWidget(table_, 1);

  auto* bar = new QHBoxLayout();
  previous_ = new QPushButton(tr("Previous"), this);
  previous_->setShortcut(QKeySequence(Qt::Key_BracketLeft));
  previous_->setToolTip(tr("The transition above ([)"));
  next_ = new QPushButton(tr("Next"), this);
  next_->setShortcut(QKeySequence(Qt::Key_BracketRight));
  next_->setToolTip(tr("The transition below (])"));
  accept_ = new QPushButton(tr("Accept"), this);
  accept_->setToolTip(tr("Mark the transition accepted (Ctrl+Return)"));
  accept_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Return));
  reject_ = new QPushButton(tr("Reject"), this);
  reject_->setToolTip(tr("Mark it rejected: it is removed from the graph, \"rejected by review\" (Ctrl+Backspace)"));
  reject_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_Backspace));
  auto* clear = new QPushButton(tr("Clear"), this);
  clear->setToolTip(tr("Forget the review of the transition (a rejected one returns to the graph)"));
  speed_ = new QComboBox(this);
  speed_->addItems({QStringLiteral("1/4"), QStringLiteral("1/2"), QStringLiteral("1")});
  speed_->setCurrentIndex(1);
  speed_->setToolTip(tr("Speed the selected transition plays at, looping"));
  bar->addWidget(previous_);
  bar->addWidget(next_);
  bar->addSpacing(12);
  bar->addWidget(accept_);
  bar->addWidget(reject_);
  bar->addWidget(clear);
  bar->addStretch(1);
  bar->addWidget(new QLabel(tr("speed"), this));
  bar->addWidget(speed_);
  layout->addLayout(bar);
  note_ = new QLineEdit(this);
  note_->setPlaceholderText(tr("note on the transition selected (Return keeps it)"));
  layout->addWidget(note_);
  progress_ = new QLabel(this);
  status_line_ = new QLabel(this);
  status_line_->setWordWrap(true);
  layout->addWidget(progress_);
  layout->addWidget(status_line_);

  connect(take_, &QComboBox::currentIndexChanged, this,
          [this](int i) { filter_->set_take(i <= 0 ? QString() : take_->itemText(i)); });
  connect(label_, &QLineEdit::textChanged, filter_, &TransitionFilter::set_label);
  const auto distance = [this]() { filter_->set_distance(lo_->value(), hi_->value() <= 0 ? 1e300 : hi_->value()); };
  connect(lo_, &QDoubleSpinBox::valueChanged, this, distance);
  connect(hi_, &QDoubleSpinBox::valueChanged, this, distance);
  connect(status_, &QComboBox::currentIndexChanged, this,
          [this](int i) { filter_->set_status(static_cast<TransitionFilter::Status>(i)); });
  connect(unreviewed_, &QCheckBox::toggled, filter_, &TransitionFilter::set_unreviewed_only);
  connect(table_->selectionModel(), &QItemSelectionModel::currentRowChanged, this, [this](const QModelIndex& now) {
    const int edge = now.isValid() ? now.data(TransitionTableModel::kEdgeRole).toInt() : -1;
    const int row = edge >= 0 ? model_->row_of(edge) : -1;
    const TransitionReview* r = row >= 0 ? model_->review_at(row) : nullptr;
    note_->setText(r ? QString::fromStdString(r->note) : QString());
    if (edge >= 0) emit edge_selected(edge);
  });
  connect(previous_, &QPushButton::clicked, this, [this]() { step(-1); });
  connect(next_, &QPushButton::clicked, this, [this]() { step(1); });
  connect(accept_, &QPushButton::clicked, this, [this]() {
    if (selected_edge() >= 0) emit accept_requested(selected_edge());
  });
  connect(reject_, &QPushButton::clicked, this, [this]() {
    if (selected_edge() >= 0) emit reject_requested(selected_edge());
  });
  connect(clear, &QPushButton::clicked, this, [this]() {
    if (selected_edge() >= 0) emit clear_requested(selected_edge());
  });
  connect(note_, &QLineEdit::returnPressed, this, [this]() {
    if (selected_edge() >= 0) emit note_edited(selected_edge(), note_->text());
  });
  connect(speed_, &QComboBox::currentIndexChanged, this, [this]() { emit speed_changed(speed()); });
  refresh();
}

double TransitionInspector::speed() const {
  static const double speeds[] = {0.25, 0.5, 1.0};
  return speeds[std::clamp(speed_->currentIndex(), 0, 2)];
}

void TransitionInspector::refresh() {
  const QString keep = take_->currentText();
  {
    const QSignalBlocker block(take_);
    take_->clear();
    take_->addItem(tr("every take"));
    if (const MotionGraph* g = model_->graph())
      for (const auto& t : g->takes) take_->addItem(QString::fromStdString(t.name));
    const int at = take_->findText(keep);
    take_->setCurrentIndex(at > 0 ? at : 0);
    filter_->set_take(at > 0 ? keep : QString());
  }
  if (model_->graph() != sized_for_ && model_->rowCount() > 0) {  // once per graph, not per mark
    table_->resizeColumnsToContents();
    sized_for_ = model_->graph();
  }
  const auto p = model_->progress();
  const QLocale c = QLocale::c();
  progress_->setText(model_->graph() ? tr("%1 of %2 transitions reviewed, %3 rejected")
                                           .arg(c.toString(p.reviewed), c.toString(p.total), c.toString(p.rejected))
                                     : tr("Build or open a motion graph to review its transitions"));
}

void TransitionInspector::show_status(const QString& text) { status_line_->setText(text); }
QString TransitionInspector::progress_text() const { return progress_->text(); }

int TransitionInspector::selected_edge() const {
  const QModelIndex now = table_->currentIndex();
  return now.isValid() ? now.data(TransitionTableModel::kEdgeRole).toInt() : -1;
}

bool TransitionInspector::select_edge(int edge) {
  const int row = model_->row_of(edge);
  if (row < 0) return false;
  const QModelIndex at = filter_->mapFromSource(model_->index(row, 0));
  if (!at.isValid()) return false;
  table_->setCurrentIndex(at);
  table_->scrollTo(at);
  return true;
}

void TransitionInspector::step(int step) {
  const int rows = filter_->rowCount();
  if (rows == 0) return;
  const QModelIndex now = table_->currentIndex();
  const int row = now.isValid() ? std::clamp(now.row() + step, 0, rows - 1) : 0;
  const QModelIndex at = filter_->index(row, 0);
  table_->setCurrentIndex(at);
  table_->scrollTo(at);
}

}  // namespace mg::editor
