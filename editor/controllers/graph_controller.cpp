#include "editor/controllers/graph_controller.h"

#include "editor/document/document.h"
#include "editor/views/distance_view.h"
#include "editor/views/graph_panel.h"
#include "editor/views/graph_view.h"

namespace mg::editor {

GraphController::GraphController(Document* doc, QWidget* view_parent)
    : QObject(view_parent),
      doc_(doc),
      graph_panel_(new GraphPanel(view_parent)),
      graph_view_(graph_panel_->view()),
      distance_view_(new DistanceView(view_parent)) {
  connect(doc_, &Document::graph_changed, this, &GraphController::on_graph_changed);
  connect(doc_, &Document::graph_error, graph_view_, &GraphView::set_problem);
  connect(distance_view_->canvas(), &DistanceCanvas::candidate_activated, this, &GraphController::pair_requested);
  connect(graph_panel_, &GraphPanel::message, this, &GraphController::message);
  connect(graph_view_, &GraphView::node_selected, this, [this](int v) {
    const auto g = doc_->graph();
    if (!g || v < 0) return;
    emit frame_requested(g->node(v).frame);
    emit message(graph_view_->describe_node(v));
  });
  connect(graph_view_, &GraphView::edge_selected, this, [this](int e) {
    const auto g = doc_->graph();
    if (!g || e < 0) return;
    const auto& edge = g->edge(e);
    emit message(graph_view_->describe_edge(e));  // a pair shown says more once drawn
    if (edge.kind == EdgeKind::transition)
      emit pair_requested(edge.source, edge.target);
    else
      emit frame_requested(edge.kind == EdgeKind::clip ? edge.first : g->node(edge.from).frame);
  });
  connect(graph_view_, &GraphView::delete_requested, this, [this](int e) {
    QString error;
    fail_unless(doc_->delete_transition(e, &error), error);
  });
  connect(graph_view_, &GraphView::merge_requested, this, [this](const std::vector<int>& nodes) {
    QString error;
    fail_unless(doc_->merge_nodes(nodes, &error), error);
  });
  connect(graph_view_, &GraphView::default_pose_requested, this, [this]() {
    const auto g = doc_->graph();
    if (!g || cursor_ < 0) return emit edit_failed(tr("Show a take of the graph first."));
    auto poses = g->params.default_poses;
    poses.push_back(cursor_);
    QString error;
    fail_unless(doc_->set_default_poses(poses, &error), error);
  });
  connect(graph_view_, &GraphView::rebuild_rings_requested, this, [this]() {
    const auto g = doc_->graph();
    QString error;
    if (g) fail_unless(doc_->set_default_poses(g->params.default_poses, &error), error);
  });
}

void GraphController::set_cursor(int frame) {
  cursor_ = frame;
  graph_view_->set_cursor(frame);
}

void GraphController::fail_unless(bool applied, const QString& error) {
  if (!applied) emit edit_failed(error);
}

void GraphController::on_graph_changed(GraphChange what) {
  if (has(what, GraphChange::graph)) {
    graph_view_->set_problem({});  // a new graph, or a new project whose graph error follows
    graph_view_->set_waiting(doc_->graph_loading()
                                 ? tr("Reading the motion graph from %1...")
                                       .arg(QString::fromStdString(doc_->project().graph.filename().string()))
                                 : QString());
    graph_panel_->set_graph(doc_->graph());
  }
  const auto& b = doc_->built();
  if (has(what, GraphChange::distances)) {
    if (b.scan && b.database) {
      std::vector<int> starts;
      for (const auto& t : b.database->takes) starts.push_back(t.first);
      std::vector<std::string> names;
      for (const auto& t : b.database->takes) names.push_back(t.name);
      distance_view_->set_takes(std::move(names), b.database->rate_hz);
      distance_view_->set_data(b.scan, b.engine, starts, b.sorted_minima);
    } else {
      distance_view_->clear();
    }
  }
  graph_view_->set_cursor(cursor_);
}

}  // namespace mg::editor
