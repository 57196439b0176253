#pragma once
// The evaluation protocol (docs/evaluation-protocol.md): build a database and a graph from the
// train takes, play the test takes as one live stream through a search mode, and score what the
// avatar played.
//
// Scoring, per test take (stream frames [s, e), grace G after its end):
// - the clips the avatar *entered* at or after s and before e + G count for the take; a stretch
//   of frames showing one action label that began before s (the previous motion finishing) does
//   not;
// - CR when the label shown most (in frames) among those is the take's, IR when it is another
//   action, NR when no action was shown (the avatar stayed at rest);
// - lag: from s to the first frame of a stretch with the take's label (CR takes);
// - an unknown action's take is a Type II error when any action was shown for it; its wrong_s
//   is how long actions were shown for it (the frames counted for the take, in seconds);
// - a rest segment is a Type I error when an action stretch begins inside it, from G after the
//   previous take's end (earlier ones belong to that take) to its end.
// Frames of default-pose rings and unlabelled frames are rest.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/database/database.h"
#include "core/database/manifest.h"
#include "core/eval/test_stream.h"
#include "core/graph/graph_build.h"
#include "core/runtime/local_search.h"

namespace mg {

/// Selects manifest rows by column values: "subject=1;trial=1,2" (every term must hold; a term
/// holds when the row's column equals one of the values; numbers compare as numbers).
struct RowFilter {
  std::vector<std::pair<std::string, std::vector<std::string>>> terms;
  bool matches(const ManifestRow& row) const;
};
/// Throws InvalidArgument naming the bad term.
RowFilter parse_row_filter(std::string_view text);

struct EvalOptions {
  std::vector<std::string> actions;
  std::vector<std::string> unknown;
  SearchSettings settings;  ///< the search mode and its parameters (with the match mode's fillers)
  /// Row filter the fillers' takes are chosen by (parse_row_filter); empty: the train filter.
  /// Filler takes are never played, so they may come from trials the test filter selects.
  std::string filler_train;
  std::uint64_t seed = 1;
  double rest_s = 3.0;
  double grace_s = 1.0;
  /// The database and graph the protocol builds from the train takes (a project's own, in the
  /// editor; mgtool eval's defaults otherwise). The graph's default pose is always the protocol's
  /// (the still start of a train take), whatever graph.default_poses says.
  DatabaseParams database;
  GraphParams graph;
  StillParams still;
};

enum class Outcome { cr, ir, nr };

struct TakeResult {
  std::string take, label;
  SegmentKind kind = SegmentKind::action;
  Outcome outcome = Outcome::nr;
  std::string shown;          ///< label shown most ("" for none)
  double lag_s = -1;          ///< -1 when the take's label was never shown
  double wrong_s = 0;         ///< unknown takes: seconds an action was shown for it
  int first = 0, frames = 0;  ///< in the stream
};

struct ActionScore {
  std::string action;
  int n = 0;
  double cr = 0, ir = 0, nr = 0;  ///< fractions of n
};

/// What the avatar showed at each stream frame.
struct Walk {
  std::vector<int> clip, frame;  ///< per stream frame
  std::vector<double> d_min, threshold;
  std::vector<char> transition;
};

struct EvalResult {
  std::string mode;
  int frames = 0;
  double rate_hz = 60;
  std::vector<ActionScore> actions;
  double accuracy = 0;  ///< mean CR over the actions
  double type1_error = 0;
  int rest_segments = 0;
  std::map<std::string, double> type2_error;  ///< per unknown action
  /// Over the unknown takes: seconds of wrong action shown per take (none without unknown takes).
  std::optional<double> wrong_median_s, wrong_p90_s;
  /// Seconds from an action's start to its first frame shown; none when nothing was recognised.
  std::optional<double> lag_median_s, lag_p90_s;
  double search_us_per_frame = 0;
  std::vector<TakeResult> takes;
  std::map<std::string, std::map<std::string, int>> confusion;  ///< take label -> shown ("" none) -> count
};

/// Runs the search the settings name over the stream (one step per frame) and scores it.
EvalResult run_evaluation(const MotionGraph& graph, const Database& db, const TestStream& stream,
                          const SearchSettings& settings, const std::vector<std::string>& actions, double grace_s,
                          Walk* walk = nullptr);

/// Scores a walk (see the rules above). `actions` are the labels that count as actions.
EvalResult score_walk(const MotionGraph& graph, const Database& db, const TestStream& stream, const Walk& walk,
                      const std::vector<std::string>& actions, double grace_s);

struct Protocol {
  Database db;
  MotionGraph graph;
  BuildStats build;
  TestStream stream;
  std::vector<std::string> train_takes, test_takes;
};

/// Everything before the search: reads the manifest, imports and synchronises the train takes
/// (their labels cut to the moving part: the still start and end are rest), builds the database
/// and the graph with the default parameters (the default pose: the still start of a train take,
/// see choose_default_pose), and the test stream. `progress(stage, fraction)` may return false
/// to cancel (throws Cancelled).
Protocol prepare_protocol(const std::filesystem::path& manifest, const RowFilter& train, const RowFilter& test,
                          const EvalOptions& options,
                          const std::function<bool(std::string_view, double)>& progress = {});
/// The protocol's options as a project stores them: its evaluation setup and search settings,
/// its database parameters, and the graph parameters of `graph` (the project's graph; null:
/// the defaults).
EvalOptions evaluation_options(const Project& project, const MotionGraph* graph);
/// The same on a project's takes: a take's columns are its metadata (the manifest's extra
/// columns), `take` (its name) and `action` (its first label).
Protocol prepare_protocol(const Project& project, const RowFilter& train, const RowFilter& test,
                          const EvalOptions& options,
                          const std::function<bool(std::string_view, double)>& progress = {});

}  // namespace mg
