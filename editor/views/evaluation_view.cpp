#include "editor/views/evaluation_view.h"

#include <QFile>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTextStream>
#include <QVBoxLayout>
#include <set>

#include "core/base/text.h"
#include "editor/views/search_settings_edit.h"

namespace mg::editor {

namespace {

std::vector<std::string> split_list(const QString& text) { return text::split_list(text.toStdString()); }

QTableWidgetItem* cell(const QString& text, Qt::Alignment align = Qt::AlignRight | Qt::AlignVCenter) {
  auto* item = new QTableWidgetItem(text);
  item->setTextAlignment(align);
  item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
  return item;
}

}  // namespace

EvaluationView::EvaluationView(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout();
  train_ = new QLineEdit(this);
  train_->setPlaceholderText(QStringLiteral("subject=1;trial=1,2"));
  test_ = new QLineEdit(this);
  test_->setPlaceholderText(QStringLiteral("subject=1;trial=3,4"));
  actions_ = new QLineEdit(this);
  unknown_ = new QLineEdit(this);
  fillers_ = new QLineEdit(this);
  fillers_->setToolTip(
      tr("Labels of other motions the database holds as rivals that are never played (match mode): "
         "their train takes join the database, their test takes are not played"));
  form->addRow(tr("Train takes"), train_);
  form->addRow(tr("Test takes"), test_);
  form->addRow(tr("Actions"), actions_);
  form->addRow(tr("Unknown actions"), unknown_);
  form->addRow(tr("Filler actions"), fillers_);
  filler_train_ = new QLineEdit(this);
  filler_train_->setPlaceholderText(tr("the train takes"));
  filler_train_->setToolTip(
      tr("Which takes of the filler actions join the database, as a filter over the takes' columns "
         "(empty: the train takes). Filler takes are never played, so they may be any trial"));
  form->addRow(tr("Filler takes"), filler_train_);
  settings_ = new SearchSettingsEdit(form, this);
  layout->addLayout(form);
  auto* buttons = new QHBoxLayout();
  run_ = new QPushButton(tr("Run evaluation"), this);
  csv_ = new QPushButton(tr("Export CSV..."), this);
  png_ = new QPushButton(tr("Export PNG..."), this);
  csv_->setEnabled(false);
  png_->setEnabled(false);
  buttons->addWidget(run_);
  buttons->addStretch(1);
  buttons->addWidget(csv_);
  buttons->addWidget(png_);
  layout->addLayout(buttons);
  bar_ = new QProgressBar(this);
  bar_->setRange(0, 100);
  bar_->hide();
  layout->addWidget(bar_);

  report_ = new QWidget(this);
  auto* rl = new QVBoxLayout(report_);
  summary_ = new QLabel(tr("Choose the train and test takes (filters over the takes' columns), then Run."), report_);
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  rl->addWidget(summary_);
  auto* legend = new QLabel(tr("Per action, over its n test takes: CR the action was recognised, IR another "
                               "action was shown most, NR none was shown."),
                            report_);
  legend->setWordWrap(true);
  rl->addWidget(legend);
  table_ = new QTableWidget(0, 5, report_);
  table_->setHorizontalHeaderLabels({tr("action"), tr("n"), tr("CR"), tr("IR"), tr("NR")});
  table_->horizontalHeaderItem(2)->setToolTip(tr("correct recognition: the take's action is shown most"));
  table_->horizontalHeaderItem(3)->setToolTip(tr("incorrect recognition: another action is shown most"));
  table_->horizontalHeaderItem(4)->setToolTip(tr("not recognised: no action is shown"));
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  rl->addWidget(table_, 1);
  rl->addWidget(new QLabel(tr("Confusion: take's action (rows) against the action shown most (columns)"), report_));
  confusion_ = new QTableWidget(0, 0, report_);
  confusion_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  rl->addWidget(confusion_, 1);
  layout->addWidget(report_, 1);

  connect(run_, &QPushButton::clicked, this, [this]() { busy_ ? emit cancel_requested() : emit run_requested(); });
  connect(csv_, &QPushButton::clicked, this, [this]() {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export the evaluation as CSV"), QString(), tr("CSV (*.csv)"));
    QString error;
    if (!path.isEmpty() && !export_csv(path, &error)) show_error(error);
  });
  connect(png_, &QPushButton::clicked, this, [this]() {
    const QString path =
        QFileDialog::getSaveFileName(this, tr("Export the evaluation as PNG"), QString(), tr("PNG (*.png)"));
    QString error;
    if (!path.isEmpty() && !export_png(path, &error)) show_error(error);
  });
}

namespace {
QString joined(const std::vector<std::string>& items) {
  QStringList l;
  for (const auto& s : items) l << QString::fromStdString(s);
  return l.join(QStringLiteral(","));
}
}  // namespace

void EvaluationView::set_setup(const EvaluationSetup& setup, const SearchSettings& search) {
  train_->setText(QString::fromStdString(setup.train));
  test_->setText(QString::fromStdString(setup.test));
  actions_->setText(joined(setup.actions));
  unknown_->setText(joined(setup.unknown));
  filler_train_->setText(QString::fromStdString(setup.filler_train));
  fillers_->setText(joined(search.match.fillers));
  settings_->set_settings(search);
  seed_ = setup.seed;
  rest_s_ = setup.rest_s;
}

EvaluationSetup EvaluationView::setup() const {
  EvaluationSetup s;
  s.train = train_filter();
  s.test = test_filter();
  s.actions = split_list(actions_->text());
  s.unknown = split_list(unknown_->text());
  s.filler_train = filler_train_->text().trimmed().toStdString();
  s.seed = seed_;
  s.rest_s = rest_s_;
  return s;
}

std::string EvaluationView::train_filter() const { return train_->text().trimmed().toStdString(); }
std::string EvaluationView::test_filter() const { return test_->text().trimmed().toStdString(); }

bool EvaluationView::search_settings(SearchSettings* out, QString* error, const SearchSettings& base) const {
  if (!settings_->settings(out, error, base)) return false;
  out->match.fillers = split_list(fillers_->text());
  if (!out->match.fillers.empty() && out->mode != SearchMode::match) {
    if (error) *error = tr("Filler actions: fillers are for the match search (choose it, or clear the fillers)");
    return false;
  }
  return true;
}

void EvaluationView::set_busy(bool busy, const QString& stage, double fraction) {
  busy_ = busy;
  bar_->setVisible(busy);
  bar_->setValue(static_cast<int>(100 * fraction));
  bar_->setFormat(stage.isEmpty() ? QStringLiteral("%p %") : stage + QStringLiteral(" %p %"));
  run_->setText(busy ? tr("Cancel") : tr("Run evaluation"));
}

void EvaluationView::show_error(const QString& message) { summary_->setText(message); }

QString EvaluationView::summary() const { return summary_->text(); }

void EvaluationView::show_result(std::shared_ptr<const EvalResult> result) {
  result_ = std::move(result);
  const EvalResult& r = *result_;
  table_->setRowCount(static_cast<int>(r.actions.size()));
  for (std::size_t i = 0; i < r.actions.size(); ++i) {
    const auto& a = r.actions[i];
    const int row = static_cast<int>(i);
    table_->setItem(row, 0, cell(QString::fromStdString(a.action), Qt::AlignLeft | Qt::AlignVCenter));
    table_->setItem(row, 1, cell(QString::number(a.n)));
    table_->setItem(row, 2, cell(QString::number(a.cr, 'f', 2)));
    table_->setItem(row, 3, cell(QString::number(a.ir, 'f', 2)));
    table_->setItem(row, 4, cell(QString::number(a.nr, 'f', 2)));
  }
  QStringList type2;
  for (const auto& [u, e] : r.type2_error) type2 << tr("%1 %2").arg(QString::fromStdString(u)).arg(e, 0, 'f', 2);
  const QString lag =
      r.lag_median_s
          ? tr("lag median %1 s, p90 %2 s").arg(*r.lag_median_s, 0, 'f', 2).arg(r.lag_p90_s.value_or(0), 0, 'f', 2)
          : tr("lag not measured (no action recognised)");
  summary_->setText(tr("Mode %1: accuracy %2, Type I %3 (%4 rest segments), Type II %5, %6, search %7 us/frame")
                        .arg(QString::fromStdString(r.mode))
                        .arg(r.accuracy, 0, 'f', 3)
                        .arg(r.type1_error, 0, 'f', 3)
                        .arg(r.rest_segments)
                        .arg(type2.isEmpty() ? tr("not measured") : type2.join(QStringLiteral(", ")))
                        .arg(lag)
                        .arg(r.search_us_per_frame, 0, 'f', 1));
  // Confusion: rows the takes' labels, columns every label shown plus "none".
  std::vector<std::string> rows, cols;
  std::set<std::string> seen;
  for (const auto& [label, shown] : r.confusion) {
    rows.push_back(label);
    for (const auto& [s, n] : shown)
      if (!s.empty() && seen.insert(s).second) cols.push_back(s);
  }
  cols.push_back({});
  confusion_->clear();
  confusion_->setRowCount(static_cast<int>(rows.size()));
  confusion_->setColumnCount(static_cast<int>(cols.size()));
  QStringList headers;
  for (const auto& c : cols) headers << (c.empty() ? tr("none") : QString::fromStdString(c));
  confusion_->setHorizontalHeaderLabels(headers);
  QStringList vheaders;
  for (const auto& rr : rows) vheaders << QString::fromStdString(rr);
  confusion_->setVerticalHeaderLabels(vheaders);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& shown = r.confusion.at(rows[i]);
    int total = 0;
    for (const auto& [s, n] : shown) total += n;
    for (std::size_t j = 0; j < cols.size(); ++j) {
      const auto it = shown.find(cols[j]);
      const int n = it == shown.end() ? 0 : it->second;
      auto* item = cell(QString::number(n), Qt::AlignCenter);
      const double f = total ? static_cast<double>(n) / total : 0;
      const bool right = cols[j] == rows[i];
      item->setBackground(n == 0  ? QColor(250, 250, 250)
                          : right ? QColor::fromRgbF(1 - 0.6 * f, 1 - 0.2 * f, 1 - 0.6 * f)
                                  : QColor::fromRgbF(1, 1 - 0.6 * f, 1 - 0.6 * f));
      confusion_->setItem(static_cast<int>(i), static_cast<int>(j), item);
    }
  }
  csv_->setEnabled(true);
  png_->setEnabled(true);
}

QString EvaluationView::csv() const {
  QString out;
  QTextStream s(&out);
  if (!result_) return out;
  const EvalResult& r = *result_;
  s << "action,n,cr,ir,nr\n";
  for (const auto& a : r.actions)
    s << QString::fromStdString(a.action) << ',' << a.n << ',' << a.cr << ',' << a.ir << ',' << a.nr << '\n';
  s << "\nmeasure,value\n";
  s << "mode," << QString::fromStdString(r.mode) << '\n';
  s << "accuracy," << r.accuracy << '\n' << "type1_error," << r.type1_error << '\n';
  for (const auto& [u, e] : r.type2_error) s << "type2_error " << QString::fromStdString(u) << ',' << e << '\n';
  // An empty cell when nothing was recognised: no made-up number for a spreadsheet to average.
  const auto cell = [](const std::optional<double>& v) { return v ? QString::number(*v) : QString(); };
  s << "lag_median_s," << cell(r.lag_median_s) << '\n' << "lag_p90_s," << cell(r.lag_p90_s) << '\n';
  s << "search_us_per_frame," << r.search_us_per_frame << '\n' << "frames," << r.frames << '\n';
  s << "\nconfusion (take's action; action shown most)";
  for (int j = 0; j < confusion_->columnCount(); ++j) s << ',' << confusion_->horizontalHeaderItem(j)->text();
  s << '\n';
  for (int i = 0; i < confusion_->rowCount(); ++i) {
    s << confusion_->verticalHeaderItem(i)->text();
    for (int j = 0; j < confusion_->columnCount(); ++j) s << ',' << confusion_->item(i, j)->text();
    s << '\n';
  }
  return out;
}

bool EvaluationView::export_csv(const QString& path, QString* error) const {
  QFile f(path);
  if (!result_ || !f.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    if (error) *error = result_ ? tr("Cannot write %1: %2").arg(path, f.errorString()) : tr("Run an evaluation first.");
    return false;
  }
  f.write(csv().toUtf8());
  return true;
}

bool EvaluationView::export_png(const QString& path, QString* error) {
  // The whole report, not the part the dock shows: tables at their full size for the grab.
  auto full = [](QTableWidget* t) {
    int w = t->verticalHeader()->isVisible() ? t->verticalHeader()->width() : 0, h = t->horizontalHeader()->height();
    for (int j = 0; j < t->columnCount(); ++j) w += t->columnWidth(j);
    for (int i = 0; i < t->rowCount(); ++i) h += t->rowHeight(i);
    return QSize(w + 2 * t->frameWidth() + 2, h + 2 * t->frameWidth() + 2);
  };
  const QSize old = report_->size();
  const QSize a = table_->minimumSize(), b = confusion_->minimumSize();
  table_->setMinimumSize(full(table_));
  confusion_->setMinimumSize(full(confusion_));
  report_->resize(
      report_->sizeHint().expandedTo(QSize(std::max(full(table_).width(), full(confusion_).width()) + 24, 0)));
  report_->layout()->activate();
  const QPixmap shot = report_->grab();
  table_->setMinimumSize(a);
  confusion_->setMinimumSize(b);
  report_->resize(old);
  if (!result_ || !shot.save(path, "PNG")) {
    if (error) *error = result_ ? tr("Cannot write %1").arg(path) : tr("Run an evaluation first.");
    return false;
  }
  return true;
}

}  // namespace mg::editor
