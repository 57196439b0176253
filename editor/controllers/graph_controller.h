#pragma once
// The graph docks' controller: it owns the motion-graph panel and the distance matrix, shows the
// document's graph and distances in them, turns the views' edit requests (delete a transition,
// merge nodes, add a default pose, rebuild the rings) into the document's undoable edits, and
// asks the window, by signal, to show what a click selects.
#include <QObject>
#include <QString>

class QWidget;

namespace mg::editor {

class DistanceView;
class Document;
class GraphPanel;
class GraphView;
enum class GraphChange : unsigned;

class GraphController : public QObject {
  Q_OBJECT
 public:
  /// The views are made with `view_parent` as their parent (the main window, which docks them).
  GraphController(Document* doc, QWidget* view_parent);
  /// The graph dock's contents: the view with its bar and pruning summary.
  GraphPanel* graph_panel() const { return graph_panel_; }
  GraphView* graph_view() const { return graph_view_; }
  DistanceView* distance_view() const { return distance_view_; }
  /// The global frame on screen (-1: none), marked in the graph view; a default pose asked for
  /// is this frame.
  void set_cursor(int frame);

 signals:
  /// Show global frame `frame` in its take (a node or clip was selected).
  void frame_requested(int frame);
  /// Show the windows starting at global frames i and j aligned (a transition or candidate).
  void pair_requested(int i, int j);
  /// What was selected, or why an edit did not apply.
  void message(const QString& text);
  void edit_failed(const QString& message);

 private:
  void on_graph_changed(GraphChange what);
  void fail_unless(bool applied, const QString& error);

  Document* doc_;
  GraphPanel* graph_panel_;
  GraphView* graph_view_;
  DistanceView* distance_view_;
  int cursor_ = -1;
};

}  // namespace mg::editor
