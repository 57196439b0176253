#pragma once
// The interface of every online search mode: one input sensor frame in, one database frame of
// the graph out, at the database rate. Modes: `paper` (PaperSearch, Cao and Kumar as
// published) and `match` (MatchSearch, ours); make_search builds the one the settings name.
#include <array>
#include <cstdint>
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

/// The rule that decided a search step, for the trace (docs/motion-graph.md, "Search trace").
enum class SearchRule : std::uint8_t {
  warming_up,       ///< the input window is not full yet, or the tilt not yet calibrated
  play_on,          ///< no contest this frame: the clip plays on (an action playing, no interrupt)
  still,            ///< the input is below the onset level: nothing may start
  playing,          ///< the best match is the motion already playing
  above_threshold,  ///< the best match is above the threshold
  no_margin,        ///< ... not clearly better than its rival (d >= margin x rival)
  novel,            ///< ... does not explain the matched window's variance (fit)
  unstable,         ///< ... has not been the best often enough since the onset (stability)
  off_time,         ///< ... is at the wrong phase of its recording, or the onset is too long ago
  holding,          ///< the best match passes every gate; its streak is not long enough yet
  early,            ///< the streak is long enough but the commit delay has not passed
  started,          ///< the best match was started: a transition into it
  continued,        ///< the clip ended: on along the take
  to_rest,          ///< the clip ended (the action over): back to the default ring
  to_closest,       ///< the take ended: the destination closest to the input
  restarted,        ///< nowhere to go: restarted at the first default ring
  searching,        ///< paper: the first half of the clip, candidates collected
  chose,            ///< paper: the decision at the clip's middle, the best under the threshold
  fell_back,        ///< paper: the decision at the middle, nothing recognised: to a ring or on
  left,  ///< the input stopped matching the action playing (verify): to the default ring, no start until still
};
const char* to_string(SearchRule rule);

/// A candidate of a search step: a way out of the node searched and the database frame it was
/// matched at.
struct TraceCandidate {
  int way = -1;     ///< transition or self loop out of the node searched
  int clip = -1;    ///< the clip it leads into holding `frame`
  int frame = -1;   ///< the database frame matched (paper: the destination clip's first)
  int motion = -1;  ///< the search's motion class (match: per label, -1 rest); paper: -1
  double d = std::numeric_limits<double>::infinity();
};

/// Why a step did what it did, bounded (no allocation): the rule, the best candidates (at most
/// kTraceCandidates, best first: match mode one per motion class, paper mode one per way) and
/// what the best had to beat.
inline constexpr int kTraceCandidates = 5;
struct SearchWhy {
  SearchRule rule = SearchRule::play_on;
  double rival = std::numeric_limits<double>::infinity();  ///< match: what the best must beat by the margin
  double rest = std::numeric_limits<double>::infinity();   ///< match: the best still (rest) window's d
  double margin = 0;                                       ///< match: the mode's margin factor
  int streak = 0;                                          ///< match: frames the best has been sure in a row
  int count = 0;                                           ///< candidates in `top`
  std::array<TraceCandidate, kTraceCandidates> top{};
  /// Keeps `c` if it is among the best kTraceCandidates so far.
  void offer(const TraceCandidate& c);
};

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
  SearchWhy why;            ///< why, for the trace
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
