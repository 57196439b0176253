#pragma once
// The interface of every online search mode: one input sensor frame in, one database frame of
// the graph out, at the database rate. Modes: `paper` (OnlineSearch, Cao and Kumar as
// published) and `match` (MatchSearch, ours); make_search builds one by name.
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/database/database.h"
#include "core/graph/motion_graph.h"

namespace mg {

struct SearchStep {
  int clip = -1;    ///< clip edge playing
  int frame = -1;   ///< global database frame shown
  int node = -1;    ///< node the clip ends at
  bool decided = false;  ///< a decision was taken this step: `chosen` is the way on
  int chosen = -1;       ///< edge to follow at the clip's end (transition or self loop)
  double d_min = std::numeric_limits<double>::infinity();  ///< best distance of the search so far
  double threshold = 0;  ///< the mode's acceptance threshold on d_min
  int best = -1;         ///< edge of d_min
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
/// ways out (transitions and self loops).
struct GraphWays {
  std::vector<int> clip_out;
  std::vector<std::vector<int>> ways;
};
/// Throws InvalidArgument when the graph was not built from this database or the database has
/// no sensor frames to search with.
GraphWays search_ways(const MotionGraph& graph, const Database& db);

/// Names make_search accepts.
const std::vector<std::string>& search_modes();
/// Parameters by name, as text ("hold" -> "10"); see MatchParams and SearchParams for the keys.
using SearchSettings = std::vector<std::pair<std::string, std::string>>;
/// KEY=VALUE texts (as given on a command line) as settings; throws InvalidArgument for one
/// without a key or '='.
SearchSettings parse_search_settings(const std::vector<std::string>& key_values);
/// Throws InvalidArgument for an unknown mode, key or value.
void check_search_settings(std::string_view mode, const SearchSettings& settings);
/// The keys a mode accepts.
std::vector<std::string> search_setting_keys(std::string_view mode);
/// The filler labels the settings name (`match`'s `fillers`; none for other modes): motions the
/// database holds as rivals that are never started.
std::vector<std::string> search_fillers(std::string_view mode, const SearchSettings& settings);
/// Throws InvalidArgument for an unknown mode, an unknown key or a bad value, or a graph that
/// does not fit the database.
std::unique_ptr<LocalSearch> make_search(std::string_view mode, const MotionGraph& graph, const Database& db,
                                         const SearchSettings& settings = {});

}  // namespace mg
