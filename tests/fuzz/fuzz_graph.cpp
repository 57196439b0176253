// libFuzzer target for motion graph files (.mggraph, either version): any input must load or be
// refused with a ParseError naming the file. What loads must hold every invariant the searches
// and the editor index by without checking (restated here, independently of the reader), and
// must save (version 2) and reload to the same bytes, and to the same version-1 text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/graph/graph_file.h"

namespace {

void require(bool ok) {
  if (!ok) std::abort();
}

void check_invariants(const mg::MotionGraph& g) {
  using mg::ix;
  require(std::isfinite(g.rate_hz) && g.rate_hz > 0);
  require(std::isfinite(g.threshold) && g.threshold >= 0);
  std::int64_t frames = 0;
  for (const auto& t : g.takes) {
    require(t.first == frames && t.frames >= 1);
    frames += t.frames;
  }
  const auto n = static_cast<int>(g.nodes.size());
  for (int v = 0; v < n; ++v) {
    const mg::GraphNode& node = g.nodes[ix(v)];
    require(node.take >= 0 && node.take < static_cast<int>(g.takes.size()));
    const auto& t = g.takes[ix(node.take)];
    require(node.frame >= t.first && node.frame <= t.first + t.frames);
    require(node.ring >= -2 && node.ring < static_cast<int>(g.rings.size()));
    if (node.removed == mg::Removal::merged)
      require(node.merged_into >= 0 && node.merged_into < n && node.merged_into != v);
    for (int f : node.merged_frames) require(f >= 0 && f <= frames);
  }
  for (const mg::GraphEdge& e : g.edges) {
    require(e.from >= 0 && e.from < n && e.to >= 0 && e.to < n);
    if (e.kind == mg::EdgeKind::clip) require(e.first >= 0 && e.first < e.last && e.last <= frames);
    if (e.kind == mg::EdgeKind::transition) {
      require(e.blend >= 1 && e.source >= 0 && e.source <= frames && e.target >= 0 && e.target + e.blend <= frames);
      require(std::isfinite(e.distance) && e.distance >= 0);
    }
  }
  for (std::size_t r = 0; r < g.rings.size(); ++r) {
    const mg::DefaultRing& ring = g.rings[r];
    require(ring.length >= 1 && ring.first >= 0 && ring.first + ring.length <= frames);
    require(!ring.nodes.empty());
    for (int v : ring.nodes) require(v >= 0 && v < n && g.nodes[ix(v)].ring == static_cast<int>(r));
  }
  for (int f : g.params.default_poses) require(f >= 0 && f < frames);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mg::MotionGraph g = mg::parse_graph(text, "fuzz.mggraph");
    check_invariants(g);
    const std::string saved = mg::serialise_graph(g);
    const mg::MotionGraph back = mg::parse_graph(saved, "saved.mggraph");
    if (mg::serialise_graph(back) != saved || mg::graph_to_json(back) != mg::graph_to_json(g)) std::abort();
  } catch (const mg::ParseError&) {
  }
  return 0;
}
