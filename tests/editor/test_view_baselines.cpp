// The graph docks' views drawn at a fixed size and compared with reviewed baseline images
// (tests/editor/baselines; a missing or different image is written to build/.../actual for
// review): the motion graph and the distance matrix of the demo performer's graph, and the
// evaluation report (in test_graph_editor.cpp, where the evaluation runs).
#include <gtest/gtest.h>

#include <QApplication>
#include <cmath>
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
  std::vector<std::string> names;
  for (const auto& t : test::demo_database().takes) names.push_back(t.name);
  view.set_takes(names, test::demo_database().rate_hz);
  view.set_quantile(0.02);
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("distance_view_demo"));
  // Zoomed onto the first takes at full resolution.
  view.canvas()->set_view(QRectF(0, 0, 400, 400));
  ASSERT_TRUE(view.canvas()->full_resolution());
  expect_matches_baseline(view.grab().toImage(), QStringLiteral("distance_view_demo_zoomed"));
}

// The legend says what the matrix shows: at sampled pairs of a full-resolution view, the
// matrix's pixel is the colour the legend's bar has at that pair's distance (computed anew by
// the engine), and the threshold line lies where the threshold's distance is on the bar.
TEST(DistanceLegend, ItsColoursAreTheMatrixsAtTheDistancesShown) {
  const auto& b = demo_build();
  DistanceView view;
  view.resize(520, 560);
  view.set_data(b.scan, b.engine, b.starts);
  view.set_quantile(0.05);
  view.canvas()->set_view(QRectF(100, 100, 300, 300));
  ASSERT_TRUE(view.canvas()->full_resolution());
  const QImage matrix = view.canvas()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const QImage legend = view.legend()->grab().toImage().convertToFormat(QImage::Format_RGB32);
  const auto close = [](QRgb a, QRgb c, int tolerance) {
    return std::abs(qRed(a) - qRed(c)) + std::abs(qGreen(a) - qGreen(c)) + std::abs(qBlue(a) - qBlue(c)) <= tolerance;
  };
  int checked = 0;
  for (int k = 0; k < 40; ++k) {
    // Pairs in the view's lower half (below the take-name band), away from the candidates.
    const int i = 260 + (k * 37) % 130, j = 150 + (k * 53) % 240;  // clear of the name bands
    const double d = b.engine->pair(i, j).distance;
    if (!std::isfinite(d)) continue;
    bool near_candidate = false;
    for (const auto& m : b.scan->minima)
      near_candidate =
          near_candidate || (std::abs(m.i - i) + std::abs(m.j - j) < 4) || (std::abs(m.j - i) + std::abs(m.i - j) < 4);
    if (near_candidate) continue;
    const QPointF at = view.canvas()->to_widget(i + 0.5, j + 0.5);
    const QRgb shown = matrix.pixel(at.toPoint());
    // The view is scaled to the widget: the pixel shows this pair or a neighbour.
    bool matches = false;
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        matches = matches ||
                  close(shown, view.canvas()->colour(static_cast<float>(b.engine->pair(i + di, j + dj).distance)), 6);
    EXPECT_TRUE(matches) << i << "," << j << std::hex << " shown " << shown;
    const int y = static_cast<int>(std::lround(view.legend()->y_of(d)));
    const QRgb bar = legend.pixel(view.legend()->bar_left() + view.legend()->bar_width() / 2, y);
    EXPECT_TRUE(close(bar, shown, 24)) << "pair " << i << "," << j << " D=" << d << ": bar " << std::hex << bar
                                       << " matrix " << shown;
    ++checked;
  }
  EXPECT_GE(checked, 20);
  // The threshold line, in the candidates' red, at the threshold's place on the bar.
  const int ty = static_cast<int>(std::lround(view.legend()->y_of(view.canvas()->threshold())));
  const QRgb line = legend.pixel(legend.width() - 3, ty);
  EXPECT_GT(qRed(line), 200);
  EXPECT_LT(qGreen(line), 120);
}

}  // namespace
}  // namespace mg::editor
