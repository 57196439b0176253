#pragma once
// The motion-graph dock: the graph view under a bar that picks which transitions are drawn
// (the selection's, the rest faint, or all) and what colours them (distance, or one of the
// quality measures once the transitions are measured), beside the pruning summary: what each
// reason removed (nodes, clips, transitions) and which labels lost clips; a click on a row
// selects those elements in the view.
#include <QWidget>
#include <memory>
#include <vector>

#include "core/review/pruning_summary.h"
#include "core/review/transition_quality.h"
#include "editor/views/graph_view.h"

class QCheckBox;
class QComboBox;
class QToolButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace mg::editor {

class GraphPanel : public QWidget {
  Q_OBJECT
 public:
  /// What colours the transitions (the colour combo's entries, in order).
  enum class Colouring { distance, foot_skate, angular_jump, root_speed };

  explicit GraphPanel(QWidget* parent = nullptr);
  GraphView* view() const { return view_; }
  QTreeWidget* pruning() const { return pruning_; }
  QComboBox* scope_box() const { return scope_; }
  QComboBox* colour_box() const { return colour_; }

  void set_graph(std::shared_ptr<const MotionGraph> graph);
  /// Per edge of the graph shown, the quality measures (measured[e] false: not measured); empty
  /// while none are known (the measures' colourings are then disabled).
  void set_measures(std::vector<TransitionQuality> quality, std::vector<bool> measured);
  void set_colouring(Colouring c);
  Colouring colouring() const { return colouring_; }
  /// Selects the elements of the pruning summary's row `item` in the view (what a click does).
  void select_row(QTreeWidgetItem* item);

 signals:
  /// What a pruning row selected, said in a sentence.
  void message(const QString& text);

 private:
  void fill_pruning();
  void apply_colouring();

  GraphView* view_;
  QComboBox* scope_;
  QComboBox* colour_;
  QCheckBox* removed_;
  QToolButton* summary_button_;
  QTreeWidget* pruning_;
  std::shared_ptr<const MotionGraph> graph_;
  std::vector<TransitionQuality> quality_;
  std::vector<bool> measured_;
  Colouring colouring_ = Colouring::distance;
  struct Selection {
    std::vector<int> nodes, edges;
    QString what;
  };
  std::vector<Selection> rows_;  ///< per pruning row (the item's data)
};

}  // namespace mg::editor
