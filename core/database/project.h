#pragma once
// The project: which takes make up the database and every decision the user made about them
// (sensor sites, synchronisation, labels, parameters). Stored as versioned JSON (.mgproj) with
// paths relative to the project file, saved atomically.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/database/import.h"
#include "core/database/manifest.h"
#include "core/database/take.h"
#include "core/runtime/search_settings.h"

namespace mg {

inline constexpr int kProjectFormatVersion = 1;

/// How a sensor of a take lines up with its motion: t_motion = rate_ratio * t_sensor + offset_s.
struct SensorSync {
  enum class Source { none, automatic, manual };
  Source source = Source::none;
  double offset_s = 0;
  double rate_ratio = 1;
  double confidence = 0;  ///< of the automatic estimate (kept when the user overrides it)
};

/// One sensor stream of a take: where it was worn and how it is synchronised.
struct SensorEntry {
  std::string name;                                                 ///< stream name as imported
  std::string site;                                                 ///< joint or marker name
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< on its segment (calibration)
  SensorSync sync;
};

struct TakeEntry {
  std::string name;
  std::filesystem::path motion;    ///< absolute in memory, relative to the project on disk
  std::filesystem::path skeleton;  ///< ASF for AMC takes (optional)
  std::filesystem::path sensor;    ///< accelerometer CSV (optional)
  std::vector<SensorEntry> sensors;
  std::vector<Label> labels;
  std::map<std::string, std::string> metadata;
  std::optional<double> amc_rate_hz;
  std::optional<double> bvh_metres_per_unit;
};

struct DatabaseParams {
  double rate_hz = 60.0;              ///< common frame rate of the database
  std::vector<std::string> points;    ///< joints or markers of the distance metric; empty: all shared
  std::vector<double> point_weights;  ///< parallel to points; empty: all 1
  bool fill_missing_sensors = true;   ///< use the virtual signal where a take has no sensor
};

/// How the project's recognition is evaluated (the editor's Evaluation dock, as mgtool eval
/// takes it): which takes train and test, and which actions count.
struct EvaluationSetup {
  std::string train, test;  ///< row filters over the takes' columns ("subject=1;trial=1,2")
  std::vector<std::string> actions, unknown;
  std::string filler_train;  ///< row filter of the fillers' takes ("": the train takes)
  std::uint64_t seed = 1;    ///< order of the test takes and of the rest pieces
  double rest_s = 3.0;       ///< seconds of rest before each test take
  bool operator==(const EvaluationSetup&) const = default;
};

/// A supervisor's verdict on one transition. The transition is named by its two cuts (take and
/// frame at the database rate), so the mark outlives a rebuild that numbers the graph anew.
struct TransitionReview {
  enum class Mark : std::uint8_t { accepted, rejected };
  std::string from_take;
  int from_frame = 0;
  std::string to_take;
  int to_frame = 0;
  Mark mark = Mark::accepted;
  std::string note;
  bool same_transition(const TransitionReview& o) const {
    return from_take == o.from_take && from_frame == o.from_frame && to_take == o.to_take && to_frame == o.to_frame;
  }
};
const char* to_string(TransitionReview::Mark m);

struct Project {
  std::filesystem::path path;  ///< where it was loaded from or saved to
  std::vector<TakeEntry> takes;
  DatabaseParams database;
  std::filesystem::path graph;  ///< the motion graph file, if built
  SearchSettings search;        ///< the search mode and its settings (playback, evaluation, live)
  EvaluationSetup evaluation;
  std::vector<TransitionReview> reviews;  ///< the transitions reviewed, in the order first marked

  const TakeEntry* find(const std::string& take) const;
  TakeEntry* find(const std::string& take);
};

/// A file a project reads, with what it is for ("take walk_01: motion").
struct ReferencedFile {
  std::filesystem::path path;  ///< absolute
  std::string role;
};
/// Every file the project refers to: each take's motion, skeleton and sensor, and the graph.
std::vector<ReferencedFile> referenced_files(const Project& project);
/// The referenced files that lie outside the project's folder once links are resolved (an
/// absolute or `../` path, or a link inside the folder to a file elsewhere): a project shared
/// with someone could otherwise make their tools read any file they can. Empty without a path.
std::vector<ReferencedFile> files_outside_folder(const Project& project);
/// The paths of referenced_files, for check_outputs' inputs; with the project file when it has one.
std::vector<std::filesystem::path> input_files(const Project& project);

/// What replacing `old_project` by `new_project` would lose, one phrase each ("4 sensor
/// synchronisations", "the graph demo.mggraph", "labels of 2 takes"); empty when nothing the
/// user could have edited differs.
std::vector<std::string> edits_lost(const Project& old_project, const Project& new_project);

/// One entry per manifest row (metadata, action label over the whole take, sensor site).
Project project_from_manifest(const std::filesystem::path& manifest);

/// The project entry of a take just imported from `motion` (and `sensor`, may be empty): the
/// files as absolute paths, the take's skeleton file, labels, and sensor names and sites with
/// no mounting rotation yet.
TakeEntry entry_of_import(const Take& take, const std::string& name, const std::filesystem::path& motion,
                          const std::filesystem::path& sensor);

/// Imports one row of `manifest` and makes its project entry (absolute paths, labels, sensor
/// names and sites). Throws ParseError naming the manifest, the row's line and the take.
std::pair<Take, TakeEntry> import_manifest_entry(const std::filesystem::path& manifest, const ManifestRow& row);

/// Imports a take of the project with its sensor streams (names and sites from the entry).
Take load_take(const TakeEntry& entry);

/// Reads a project. Throws ParseError naming the file (and the JSON position) when it is not
/// valid, and when its format_version is newer than this program's. Older versions are migrated.
Project load_project(const std::filesystem::path& path);
/// Writes atomically: a crash or a full disk leaves the previous file intact.
void save_project(Project& project, const std::filesystem::path& path);

/// Project JSON as stored (paths relative to `base_dir`), and back.
std::string project_to_json(const Project& project, const std::filesystem::path& base_dir);
Project project_from_json(const std::string& text, const std::string& file, const std::filesystem::path& base_dir);

}  // namespace mg
