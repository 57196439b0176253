#pragma once
// The interface of every online search mode: one input sensor frame in, one database frame of
// the graph out, at the database rate. Modes: `paper` (PaperSearch, Cao and Kumar as
// published) and `match` (MatchSearch, ours); make_search builds the one the settings name.
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/base/index.h"
#include "core/database/database.h"
#include "core/graph/motion_graph.h"
#include "core/runtime/search_settings.h"

namespace mg {

struct SearchStep {
  int clip = -1;         ///< clip edge playing
  int frame = -1;        ///< global database frame shown
  int node = -1;         ///< node the clip ends at
  bool decided = false;  ///< a decision was taken this step: `chosen` is the way on
  int chosen = -1;       ///< edge to follow at the clip's end (transition or self loop)
  double d_min = std::numeric_limits<double>::infinity();  ///< best distance of the search so far
  double threshold = 0;                                    ///< the mode's acceptance threshold on d_min
  int best = -1;                                           ///< edge of d_min
  bool transition = false;  ///< the next frame shown starts a clip reached through a transition
};

class LocalSearch {
 public:
  virtual ~LocalSearch() = default;
  /// Starts at a node; -1: the first default ring's gateway, or the first alive clip.
  virtual void reset(int node = -1) = 0;
  /// Takes one input frame (db.sensor_count() accelerations, g, and when the input has
  /// gyroscopes as many angular rates, rad/s, in the same sensor frames) and plays one frame.
  virtual SearchStep step(const Eigen::Vector3f* input, const Eigen::Vector3f* gyro = nullptr) = 0;
  virtual std::string_view mode() const = 0;
};

/// What every mode needs of the graph: per node its alive clip out (or -1) and its alive other
/// ways out (transitions and self loops), and where a walk starts.
struct GraphWays {
  std::vector<int> clip_out;
  std::vector<std::vector<int>> ways;
  /// The alive clip out of `node` (-1 for none, or for node -1).
  int clip_leaving(int node) const { return node < 0 ? -1 : clip_out[ix(node)]; }
  /// Where a walk starts when it is given no node: the clip out of the first default ring's
  /// gateway, else the first alive clip. Throws InvalidArgument when the graph has no clip.
  int start_clip(const MotionGraph& graph) const;
};
/// Throws InvalidArgument when the graph was not built from this database or the database has
/// no sensor frames to search with.
GraphWays search_ways(const MotionGraph& graph, const Database& db);

/// The search of `settings.mode` with its parameters. Throws InvalidArgument for parameters out
/// of range, or a graph that does not fit the database.
std::unique_ptr<LocalSearch> make_search(const MotionGraph& graph, const Database& db,
                                         const SearchSettings& settings = {});

}  // namespace mg
