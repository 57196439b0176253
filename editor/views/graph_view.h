#pragma once
// The motion graph drawn on the takes' timelines: one lane per take (time runs right, all
// lanes on one scale), nodes where the takes are cut, clips along the lanes, transitions as
// arcs between lanes, self loops as small loops over their node, each default ring as a circle
// to the right with its gateway marked (the jumps into and out of a ring are drawn when one of
// their nodes is selected: there are many). Removed elements are grey and dashed, their reason in
// the tooltip ("Show removed" hides them). Click selects a node or an edge (Ctrl adds nodes);
// the view reports selections and asks for edits through signals; the owner applies them
// (undoably) and hands the new graph back with set_graph().
#include <QWidget>
#include <memory>
#include <set>

#include "core/graph/motion_graph.h"

class QPainter;

namespace mg::editor {

class GraphView : public QWidget {
  Q_OBJECT
 public:
  explicit GraphView(QWidget* parent = nullptr);

  void set_graph(std::shared_ptr<const MotionGraph> graph);
  /// Why there is no graph to show (the project's graph file failed to load), drawn in the view
  /// until a graph is shown; empty: none.
  void set_problem(const QString& problem);
  const QString& problem() const { return problem_; }
  const MotionGraph* graph() const { return graph_.get(); }
  void set_show_removed(bool on);
  bool show_removed() const { return show_removed_; }
  /// The playback position (global database frame), drawn as a tick on its lane.
  void set_cursor(int frame);
  /// Edges a playback went through (drawn over everything in orange, `current` thicker); empty
  /// clears. Does not change the selection.
  void set_walk(std::vector<int> edges, int current = -1);
  const std::vector<int>& walk() const { return walk_; }
  int walk_current() const { return walk_current_; }

  void select_node(int node, bool add = false);
  void select_edge(int edge);
  const std::set<int>& selected_nodes() const { return selected_nodes_; }
  int selected_edge() const { return selected_edge_; }

  /// Where a node is drawn (widget coordinates); for tests and tools.
  QPointF node_position(int node) const;
  /// A point on an edge's drawing.
  QPointF edge_point(int edge) const;
  /// The element under a widget position: {node, -1}, {-1, edge} or {-1, -1}.
  std::pair<int, int> hit(const QPointF& pos) const;
  QString describe_node(int node) const;
  QString describe_edge(int edge) const;

 signals:
  void node_selected(int node);
  void edge_selected(int edge);
  void delete_requested(int edge);
  void merge_requested(std::vector<int> nodes);
  void default_pose_requested();
  void rebuild_rings_requested();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent*) override;
  void mouseMoveEvent(QMouseEvent*) override;
  void mouseReleaseEvent(QMouseEvent*) override;
  void wheelEvent(QWheelEvent*) override;
  void keyPressEvent(QKeyEvent*) override;
  void contextMenuEvent(QContextMenuEvent*) override;
  bool event(QEvent*) override;

 private:
  std::vector<int> walk_;  ///< edges a playback went through
  int walk_current_ = -1;
  double lane_y(int take) const;
  double frame_x(int take, int frame) const;
  QPointF ring_position(int node) const;
  std::vector<QPointF> edge_polyline(int edge) const;
  bool visible(bool alive) const { return alive || show_removed_; }
  bool drawn(int edge) const;

  std::shared_ptr<const MotionGraph> graph_;
  QString problem_;
  bool show_removed_ = true;
  int cursor_ = -1;
  std::set<int> selected_nodes_;
  int selected_edge_ = -1;
  int max_frames_ = 1;
  double zoom_ = 1.0, pan_x_ = 0, pan_y_ = 0;
  QPointF press_;
  double press_pan_x_ = 0, press_pan_y_ = 0;
  bool dragging_ = false;
  /// Width of the lane names' column: the longest name, between kMinLeft and a third of the view.
  double left() const;
  void draw_lane_names(QPainter& p) const;
  void draw_legend(QPainter& p) const;
  double names_width_ = 0;  ///< of the longest take name, in the view's font
  static constexpr double kMinLeft = 60, kLane = 30, kTop = 16, kRingSpace = 150, kLegend = 22;
};

}  // namespace mg::editor
