#pragma once
// The motion graph drawn on the takes' timelines: one lane per take (time runs right, all
// lanes on one scale), nodes where the takes are cut, clips along the lanes, transitions as
// arcs between lanes, self loops as small loops over their node, each default ring as a circle
// to the right with its gateway marked. A graph has thousands of transitions: by default only
// those of the selection are drawn (the selected nodes' and edge's, the elements picked from the
// pruning summary; with nothing selected, those into or out of the take shown), coloured by
// distance or by a quality measure, with a colour bar in the legend (set_scope draws the rest
// faint, or all). The jumps into and out of a ring are drawn only when one of their nodes is
// selected. Removed elements are grey and dashed, their reason in the tooltip ("Show removed"
// hides them). Click selects a node or an edge (Ctrl adds nodes);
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
  /// Which transitions are drawn in full: those of the selection (see above), the same with the
  /// rest drawn faint, or all.
  enum class Scope { selection, selection_faint, all };

  explicit GraphView(QWidget* parent = nullptr);

  void set_graph(std::shared_ptr<const MotionGraph> graph);
  /// Why there is no graph to show (the project's graph file failed to load), drawn in the view
  /// until a graph is shown; empty: none.
  void set_problem(const QString& problem);
  const QString& problem() const { return problem_; }
  /// What the view is waiting for while it has no graph (the graph file being read), drawn in
  /// the view instead of the hint to build one; empty: nothing.
  void set_waiting(const QString& what);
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

  void set_scope(Scope scope);
  Scope scope() const { return scope_; }
  /// Colours transitions by `values` (one per edge; NaN: not known, drawn neutral), named
  /// `caption` with its unit in the legend; empty values colour by distance.
  void set_colours(const QString& caption, std::vector<double> values);
  const QString& colour_caption() const { return colour_caption_; }
  /// The values the colour bar spans (lowest to the 98th percentile of the alive transitions':
  /// higher ones get the top colour).
  double colour_lo() const { return colour_lo_; }
  double colour_hi() const { return colour_hi_; }
  /// The colour a transition of value v is drawn in, and transition `edge`'s value.
  static QColor value_colour(double t);
  QColor colour_of(double value) const;
  double value_of(int edge) const;

  void select_node(int node, bool add = false);
  void select_edge(int edge);
  /// Selects a set of elements (a row of the pruning summary): they are drawn highlighted,
  /// removed ones too (showing removed elements if they were hidden).
  void select_elements(const std::vector<int>& nodes, const std::vector<int>& edges);
  const std::set<int>& selected_nodes() const { return selected_nodes_; }
  int selected_edge() const { return selected_edge_; }
  const std::set<int>& selected_edges() const { return selected_edges_; }
  /// Whether transition `edge` is one of the selection's (drawn in full whatever the scope).
  bool in_selection(int edge) const;
  /// How many alive transitions are drawn in full (removed ones are drawn dashed besides), and
  /// what they are, as the view's caption says.
  int transitions_in_scope() const;
  QString scope_caption() const;

  /// Where a node is drawn (widget coordinates); for tests and tools.
  QPointF node_position(int node) const;
  /// A point on an edge's drawing (its middle), and the whole drawing.
  QPointF edge_point(int edge) const;
  std::vector<QPointF> edge_polyline(int edge) const;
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
  void show_removed_changed(bool on);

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
  bool visible(bool alive) const { return alive || show_removed_; }
  bool drawn(int edge) const;
  /// A transition (not of a ring) into or out of a default ring's node: it joins a pose, not
  /// a window of D (left out of the colour range, drawn in the ring's colour).
  bool ring_jump(int edge) const;
  void update_colour_range();
  void draw_colour_bar(QPainter& p, const QRectF& strip) const;

  std::shared_ptr<const MotionGraph> graph_;
  QString problem_;
  QString waiting_;
  bool show_removed_ = true;
  int cursor_ = -1;
  std::set<int> selected_nodes_;
  int selected_edge_ = -1;
  std::set<int> selected_edges_;  ///< picked from the pruning summary
  Scope scope_ = Scope::selection;
  QString colour_caption_;
  std::vector<double> values_;  ///< per edge; empty: distances
  double colour_lo_ = 0, colour_hi_ = 1;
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
  static constexpr double kMinLeft = 60, kLane = 30, kTop = 20, kRingSpace = 150, kLegendRow = 22,
                          kLegend = 2 * kLegendRow;
};

}  // namespace mg::editor
