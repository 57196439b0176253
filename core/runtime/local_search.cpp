#include "core/runtime/local_search.h"

#include <algorithm>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/runtime/match_search.h"
#include "core/runtime/paper_search.h"

namespace mg {

const char* to_string(SearchRule rule) {
  switch (rule) {
    case SearchRule::warming_up:
      return "warming_up";
    case SearchRule::play_on:
      return "play_on";
    case SearchRule::still:
      return "still";
    case SearchRule::playing:
      return "playing";
    case SearchRule::above_threshold:
      return "above_threshold";
    case SearchRule::no_margin:
      return "no_margin";
    case SearchRule::novel:
      return "novel";
    case SearchRule::unstable:
      return "unstable";
    case SearchRule::off_time:
      return "off_time";
    case SearchRule::holding:
      return "holding";
    case SearchRule::early:
      return "early";
    case SearchRule::started:
      return "started";
    case SearchRule::continued:
      return "continued";
    case SearchRule::to_rest:
      return "to_rest";
    case SearchRule::to_closest:
      return "to_closest";
    case SearchRule::restarted:
      return "restarted";
    case SearchRule::searching:
      return "searching";
    case SearchRule::chose:
      return "chose";
    case SearchRule::fell_back:
      return "fell_back";
    case SearchRule::left:
      return "left";
  }
  return "?";
}

void SearchWhy::offer(const TraceCandidate& c) {
  if (!(c.d < std::numeric_limits<double>::infinity())) return;
  int at = count;
  while (at > 0 && c.d < top[static_cast<std::size_t>(at - 1)].d) --at;
  if (at >= kTraceCandidates) return;
  for (int k = std::min(count, kTraceCandidates - 1); k > at; --k)
    top[static_cast<std::size_t>(k)] = top[static_cast<std::size_t>(k - 1)];
  top[static_cast<std::size_t>(at)] = c;
  count = std::min(count + 1, kTraceCandidates);
}

GraphWays search_ways(const MotionGraph& g, const Database& db) {
  if (db.sensor_count() < 1) throw InvalidArgument("the database has no sensor frames to search with");
  int frames = 0;
  for (const auto& t : g.takes) frames = std::max(frames, t.first + t.frames);
  if (frames != db.frames || g.takes.size() != db.takes.size() || db.frames < 1)
    throw InvalidArgument("the graph was not built from this database (takes or frames differ)");
  GraphWays w;
  w.ways.assign(g.nodes.size(), {});
  w.clip_out.assign(g.nodes.size(), -1);
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    const auto& edge = g.edges[e];
    if (!edge.alive() || !g.node(edge.from).alive() || !g.node(edge.to).alive()) continue;
    if (edge.kind == EdgeKind::clip)
      w.clip_out[ix(edge.from)] = static_cast<int>(e);
    else
      w.ways[ix(edge.from)].push_back(static_cast<int>(e));
  }
  return w;
}

int GraphWays::start_clip(const MotionGraph& g) const {
  if (!g.rings.empty() && !g.rings.front().nodes.empty()) {
    const int clip = clip_leaving(g.rings.front().nodes.front());
    if (clip >= 0) return clip;
  }
  for (std::size_t e = 0; e < g.edges.size(); ++e)
    if (g.edges[e].alive() && g.edges[e].kind == EdgeKind::clip && g.node(g.edges[e].from).alive())
      return static_cast<int>(e);
  throw InvalidArgument("the graph has no clip to play");
}

std::unique_ptr<LocalSearch> make_search(const MotionGraph& graph, const Database& db, const SearchSettings& settings) {
  if (settings.mode == SearchMode::paper) return std::make_unique<PaperSearch>(graph, db, settings.paper);
  return std::make_unique<MatchSearch>(graph, db, settings.match);
}

}  // namespace mg
