#pragma once
// The evaluation report: the protocol's settings for the open project (train and test filters
// over the takes' columns, the actions, the unknown actions, the filler actions and the takes they
// come from, the search mode and its settings), Run with progress and Cancel, then the
// per-action table (n, CR, IR, NR), the summary (accuracy, Type I and II, lag) and the confusion
// matrix (take label against the label shown most); both export as CSV and as a PNG of the report.
#include <QWidget>
#include <memory>

#include "core/eval/evaluation.h"

class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace mg::editor {

class SearchSettingsEdit;

class EvaluationView : public QWidget {
  Q_OBJECT
 public:
  explicit EvaluationView(QWidget* parent = nullptr);
  /// Shows a project's evaluation setup and search settings in the fields.
  void set_setup(const EvaluationSetup& setup, const SearchSettings& search);
  /// The setup as entered (filters trimmed, lists split at commas).
  EvaluationSetup setup() const;
  void set_busy(bool busy, const QString& stage = {}, double fraction = 0);
  void show_result(std::shared_ptr<const EvalResult> result);
  void show_error(const QString& message);
  const EvalResult* result() const { return result_.get(); }

  /// The settings as entered (throws nothing; empty fields stay empty).
  std::string train_filter() const;
  std::string test_filter() const;
  /// The search settings as entered (over `base`, the project's), with the Filler actions,
  /// checked for the chosen mode; false with a message.
  bool search_settings(SearchSettings* out, QString* error, const SearchSettings& base = {}) const;

  QLineEdit* train_edit() const { return train_; }
  QLineEdit* test_edit() const { return test_; }
  QLineEdit* actions_edit() const { return actions_; }
  QLineEdit* unknown_edit() const { return unknown_; }
  QLineEdit* fillers_edit() const { return fillers_; }
  QLineEdit* filler_train_edit() const { return filler_train_; }
  SearchSettingsEdit* settings_edit() const { return settings_; }
  QPushButton* run_button() const { return run_; }
  QTableWidget* action_table() const { return table_; }
  QTableWidget* confusion_table() const { return confusion_; }
  QString summary() const;

  /// The tables as CSV (actions, then the summary, then the confusion matrix).
  QString csv() const;
  bool export_csv(const QString& path, QString* error) const;
  bool export_png(const QString& path, QString* error);

 signals:
  void run_requested();
  void cancel_requested();

 private:
  QLineEdit *train_, *test_, *actions_, *unknown_, *fillers_, *filler_train_;
  SearchSettingsEdit* settings_;
  QPushButton *run_, *csv_, *png_;
  QProgressBar* bar_;
  QLabel* summary_;
  QTableWidget *table_, *confusion_;
  QWidget* report_;
  std::shared_ptr<const EvalResult> result_;
  bool busy_ = false;
  std::uint64_t seed_ = 1;  ///< kept from the project (no field yet)
  double rest_s_ = 3.0;
};

}  // namespace mg::editor
