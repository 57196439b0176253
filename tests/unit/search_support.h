#pragma once
// The demo performer's motion graph and helpers to play its own sensor frames through a search,
// shared by the search tests.
#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "core/base/index.h"
#include "core/graph/graph_build.h"
#include "core/runtime/local_search.h"
#include "tests/unit/demo_support.h"

namespace mg::test {

struct Demo {
  Database db;
  MotionGraph graph;
};

/// The demo database at 60 Hz and its graph with the default parameters, built once.
inline const Demo& demo() {
  static const Demo d = [] {
    Demo out;
    out.db = demo_database();
    out.graph = build_motion_graph(out.db, GraphParams{}).graph;
    return out;
  }();
  return d;
}

/// Plays a take's own sensor frames through the search; returns the labels played per frame.
inline std::vector<std::set<std::string>> play(LocalSearch& search, const Database& db, const MotionGraph& g,
                                               int take) {
  const auto& t = db.takes[ix(take)];
  std::vector<std::set<std::string>> played;
  for (int f = t.first; f < t.first + t.frames; ++f) {
    const SearchStep s = search.step(&db.sensor(f, 0));
    const auto& labels = g.edge(s.clip).labels;
    played.emplace_back(labels.begin(), labels.end());
  }
  return played;
}

struct Retrieval {
  int repetitions = 0, recognised = 0;
  int takes_shown = 0;  ///< action takes in which their own action was shown at least once
};

/// Plays each of the nine action takes (five repetitions each) through the search from its
/// start: a repetition is recognised when a clip with its label plays before it ends plus
/// `grace` frames.
inline Retrieval self_retrieval(LocalSearch& search, const Demo& d, int grace) {
  Retrieval r;
  for (std::size_t t = 0; t < 9; ++t) {
    search.reset();
    const auto played = play(search, d.db, d.graph, static_cast<int>(t));
    const auto& take = d.db.takes[t];
    bool shown = false;
    for (const auto& l : d.db.labels) {
      if (l.begin < take.first || l.end > take.first + take.frames) continue;
      ++r.repetitions;
      bool hit = false;
      for (int f = l.begin; f < std::min(take.first + take.frames, l.end + grace); ++f)
        hit |= played[ix(f - take.first)].count(l.name) > 0;
      r.recognised += hit;
      shown |= hit;
    }
    r.takes_shown += shown;
  }
  return r;
}

}  // namespace mg::test
