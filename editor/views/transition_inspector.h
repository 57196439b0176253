#pragma once
// The transition inspector: every transition of the graph in a table (source and destination as
// take:frame, the labels it leads into, distance, alignment turn, the quality measures, kept or
// removed with the reason, the review mark), sortable, filtered by take, label, distance range,
// kept or removed and unreviewed; a line telling how far the review has come, the play speed,
// and the note of the transition selected. It shows what it is given; the ReviewController
// fills it and acts on what is chosen.
#include <QAbstractTableModel>
#include <QSortFilterProxyModel>
#include <QWidget>
#include <memory>
#include <vector>

#include "core/database/project.h"
#include "core/graph/motion_graph.h"
#include "core/review/transition_quality.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QTableView;

namespace mg::editor {

/// One row per transition edge of the graph.
class TransitionTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { kSource, kDestination, kLabels, kDistance, kTurn, kSkate, kJump, kRoot, kStatus, kReview, kColumns };
  /// Sort and filter values: numbers for the numeric columns, the text otherwise.
  static constexpr int kSortRole = Qt::UserRole + 1;
  static constexpr int kEdgeRole = Qt::UserRole + 2;

  using QAbstractTableModel::QAbstractTableModel;
  /// A new graph (null: none): every transition of it, with its measures (may be empty while
  /// they are computed) and the project's reviews.
  void set_graph(std::shared_ptr<const MotionGraph> graph, std::vector<TransitionQuality> quality,
                 std::vector<bool> measured, const std::vector<TransitionReview>& reviews);
  void set_reviews(const std::vector<TransitionReview>& reviews);
  int edge_at(int row) const { return edges_.at(static_cast<std::size_t>(row)); }
  int row_of(int edge) const;
  const MotionGraph* graph() const { return graph_.get(); }
  /// The review of row `row`, or null.
  const TransitionReview* review_at(int row) const;
  bool measured(int row) const;
  /// Transitions counted for the review: those kept, and those rejected by it.
  struct Progress {
    int total = 0, reviewed = 0, rejected = 0;
  };
  Progress progress() const;
  std::string take_of(int row, bool destination) const;
  /// The value row `row` sorts by in a numeric column (false for the text columns).
  bool sort_number(int row, int column, double* value) const;

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
  /// Orders the rows by a column (kept for the next graph); the persistent indices follow.
  void sort(int column, Qt::SortOrder order) override;

 private:
  void match_reviews();  ///< review_ from reviews_
  void order_rows();     ///< edges_ and review_ in the sort order, and row_of_edge_
  std::shared_ptr<const MotionGraph> graph_;
  std::vector<int> edges_;
  std::vector<TransitionQuality> quality_;
  std::vector<bool> measured_;
  std::vector<int> review_;  ///< per row: index into reviews_, -1 for none
  std::vector<TransitionReview> reviews_;
  std::vector<std::string> node_labels_;  ///< per node: the labels of the clips it leads into, joined
  std::vector<int> row_of_edge_;          ///< per edge of the graph: its row, -1 for none
  int sort_column_ = -1;
  Qt::SortOrder sort_order_ = Qt::AscendingOrder;
};

/// The inspector's filters over the table.
class TransitionFilter : public QSortFilterProxyModel {
  Q_OBJECT
 public:
  using QSortFilterProxyModel::QSortFilterProxyModel;
  enum class Status { all, kept, removed };
  void set_take(const QString& take);  ///< "" for every take
  void set_label(const QString& text);
  void set_distance(double lo, double hi);
  void set_status(Status s);
  void set_unreviewed_only(bool on);
  /// Sorting is the model's (one sort of row numbers by precomputed keys): forwarded to it.
  void sort(int column, Qt::SortOrder order) override;

 protected:
  bool filterAcceptsRow(int row, const QModelIndex& parent) const override;

 private:
  QString take_, label_;
  double lo_ = 0, hi_ = 1e300;
  Status status_ = Status::all;
  bool unreviewed_ = false;
};

class TransitionInspector : public QWidget {
  Q_OBJECT
 public:
  explicit TransitionInspector(QWidget* parent = nullptr);
  TransitionTableModel* model() const { return model_; }
  TransitionFilter* filter() const { return filter_; }
  QTableView* table() const { return table_; }
  QComboBox* take_box() const { return take_; }
  QComboBox* speed_box() const { return speed_; }
  QLineEdit* note_edit() const { return note_; }
  /// Refills the take box from the graph and the progress line; keeps the filters.
  void refresh();
  void show_status(const QString& text);
  QString progress_text() const;
  /// The play speed chosen (1/4 to 1).
  double speed() const;
  /// The edge selected, or -1.
  int selected_edge() const;
  /// Selects the row of `edge` (scrolled to); false when the filters hide it.
  bool select_edge(int edge);
  /// Moves the selection by `step` rows of the table as sorted and filtered.
  void step(int step);

 signals:
  void edge_selected(int edge);
  void accept_requested(int edge);
  void reject_requested(int edge);
  void clear_requested(int edge);
  void note_edited(int edge, const QString& note);
  void speed_changed(double speed);

 private:
  TransitionTableModel* model_;
  TransitionFilter* filter_;
  QTableView* table_;
  QComboBox *take_, *status_, *speed_;
  QLineEdit *label_, *note_;
  QDoubleSpinBox *lo_, *hi_;
  QCheckBox* unreviewed_;
  QLabel *progress_, *status_line_;
  const MotionGraph* sized_for_ = nullptr;  ///< the graph the columns were last sized to
  QPushButton *accept_, *reject_, *previous_, *next_;
};

}  // namespace mg::editor
