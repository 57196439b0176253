// The graph docks' views drawn at a fixed size and compared with reviewed baseline images
// (tests/editor/baselines; a missing or different image is written to build/.../actual for
// review): the motion graph and the distance matrix of the demo performer's graph, and the
// evaluation report (in test_graph_editor.cpp, where the evaluation runs).
#include <gtest/gtest.h>

#include <QApplication>
#include <memory>

#include "core/graph/graph_build.h"
#include "editor/views/distance_view.h"
#include "editor/views/graph_view.h"
#include "tests/editor/editor_support.h"
#include "tests/unit/demo_support.h"

namespace mg::editor {
namespace {

using test::expect_matches_baseline;

struct DemoBuild {
  std::shared_ptr<const MotionGraph> graph;
  std::shared_ptr<const DistanceScan> scan;
  std::shared_ptr<const DistanceEngine> engine;
  std::vector<int> starts;
};

const DemoBuild& demo_build() {
  static const DemoBuild b = [] {
    const Database& db = test::demo_database();
    BuildResult r = build_motion_graph(db, GraphParams{});
    DemoBuild out;
    out.graph = std::make_shared<const MotionGraph>(std::move(r.graph));
    out.scan = std::make_shared<const DistanceScan>(std::move(r.scan));
    out.engine = r.engine;
    for (const auto& t : db.takes) out.starts.push_back(t.first);
    return out;
  }();
  return b;
}

TEST(ViewBaseline, MotionGraphOfTheDemoPerformer) {
  const auto& b = demo_build();
  GraphView view;
  view.resize(1000, 420);
  view.set_graph(b.graph);
  view.set_cursor(b.graph->takes[2].first + 60);
  // A selected transition and node, drawn highlighted.
  for (std::size_t e = 0; e < b.graph->edges.size(); ++e)
    if (b.graph->edges[e].alive() && b.graph->edges[e].kind == EdgeKind::transition) {
      view.select_edge(static_cast<int>(e));
      break;
    }
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("graph_view_demo"));
}

TEST(ViewBaseline, DistanceMatrixOfTheDemoPerformer) {
  const auto& b = demo_build();
  DistanceView view;
  view.resize(520, 560);
  view.set_data(b.scan, b.engine, b.starts);
  view.set_quantile(0.02);
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("distance_view_demo"));
  // Zoomed onto the first takes at full resolution.
  view.canvas()->set_view(QRectF(0, 0, 400, 400));
  ASSERT_TRUE(view.canvas()->full_resolution());
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("distance_view_demo_zoomed"));
}

}  // namespace
}  // namespace mg::editor
