#pragma once
// The open project and its undo history. Views read the project through the document and change
// it only through commands pushed on the undo stack; every command emits a typed change signal.
#include <QFuture>
#include <QObject>
#include <QString>
#include <QStringList>
#include <QUndoStack>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "core/database/project.h"
#include "core/graph/motion_graph.h"
#include "core/sensors/sensor_stream.h"
#include "editor/jobs/build_graph_job.h"

namespace mg::editor {

/// What changed when graph_changed is emitted.
enum class GraphChange : unsigned {
  graph = 1,      ///< the graph (an edit, an undo or redo of one)
  distances = 2,  ///< the database, distance engine and scan (a build, a loaded graph's preparation)
  all = 3,
};
inline bool has(GraphChange set, GraphChange bit) {
  return (static_cast<unsigned>(set) & static_cast<unsigned>(bit)) != 0;
}

class Document : public QObject {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);
  ~Document() override;  ///< waits for takes still being imported

  /// Asked, with the files, before a project that reads files outside its folder is opened
  /// (nothing of it has been read but the project file); false: it is not opened.
  using ApproveOutside = std::function<bool(const std::vector<ReferencedFile>& outside)>;
  /// Reads a project file; on failure (or when `approve` declines) returns false with the
  /// reader's message (empty when declined) and keeps the project that was open.
  bool open(const QString& path, QString* error, const ApproveOutside& approve = {});
  /// Starts a new, empty project at `path` and writes it there at once (atomically), replacing
  /// the project open (the caller asks about unsaved changes first). Refuses a path that holds
  /// a file other than a project, and keeps the open project then.
  bool create(const QString& path, QString* error);
  /// Saves atomically to the file it came from.
  bool save(QString* error);
  bool is_open() const { return open_; }
  /// Whether the open project's graph file is still being read (on a worker, after open());
  /// graph_changed or graph_error follows.
  bool graph_loading() const { return graph_loading_; }

  const Project& project() const { return project_; }
  QUndoStack* undo_stack() { return &undo_; }
  /// The take with its sensors once imported (and kept), else null: request_take imports it.
  std::shared_ptr<const Take> loaded_take(int index) const;
  /// Imports take `index` on a worker unless it is loaded or being imported; take_ready or
  /// take_failed follows on the GUI thread (never for a project opened over this one since).
  void request_take(int index);
  bool take_loading(int index) const { return loading_.count(index) != 0; }
  /// The virtual accelerometer at a sensor's site (computed on first use and kept), or null
  /// while its take is not loaded or the sensor has no site yet.
  std::shared_ptr<const SensorStream> virtual_sensor(int take, int sensor);

  /// Adds imported takes (an ImportJob's) at the end of the project as one undoable step
  /// ("Import 3 takes"); their imported data is kept, so showing one reads nothing again.
  void add_takes(const std::vector<std::pair<std::shared_ptr<const Take>, TakeEntry>>& takes);

  /// Pushes an undoable change of the site a sensor was worn at (a joint or marker of its take);
  /// its virtual signal is made anew. Emits sync_changed for that sensor.
  void set_sensor_site(int take, int sensor, const std::string& site);

  /// One take's entry as an edit leaves it, with its imported data when the edit read it anew
  /// (a sensor file attached); null keeps what is loaded.
  struct TakeEdit {
    int take = -1;
    TakeEntry entry;
    std::shared_ptr<const Take> loaded;
  };
  /// Replaces the entries of the takes listed as one undoable step named `text` (nothing is
  /// pushed when no entry changes). Emits labels_changed and sync_changed for what moved, and
  /// takes_changed when a take's sensors are other ones.
  void edit_takes(const QString& text, std::vector<TakeEdit> edits);
  /// Replaces the labels of take `take` undoably. Every label needs a name and 0 <= begin < end
  /// (and end within the take once it is loaded); false with a message otherwise.
  bool set_labels(int take, std::vector<Label> labels, const QString& text, QString* error);
  /// The distinct label names of the project, sorted (what naming a label completes from).
  QStringList label_names() const;
  /// Reads `file` as the accelerometer CSV of take `take` on a worker (its streams replace the
  /// take's sensors; their sites are kept where a stream's name is the same), then pushes one
  /// undoable step. sensor_attached or attach_failed (naming the file and the place) follows.
  void attach_sensor(int take, const std::filesystem::path& file);

  /// Pushes an undoable change of a sensor's offset (source becomes manual). Consecutive
  /// changes of the same sensor (a drag) merge into one undo step.
  void set_sync_offset(int take, int sensor, double offset_s);

  /// Undoable changes of the search settings and the evaluation setup stored in the project
  /// (nothing is pushed when they are what the project holds). Emit settings_changed.
  void set_search_settings(const SearchSettings& settings);
  void set_evaluation(const EvaluationSetup& setup);

  /// The project as it would be saved: what undo tests compare.
  std::string serialised() const;

  // ---- the motion graph ----
  /// The graph, or null before one is built or loaded.
  std::shared_ptr<const MotionGraph> graph() const { return state_->graph; }
  /// The graph as it would be saved ("" without one).
  std::string serialised_graph() const;
  /// The graph with the database, distance engine and scan it was built from (of a loaded
  /// graph: prepared in the background, null fields until then). A build and everything derived
  /// from it is one undo state: undoing a rebuild brings back the old graph with its own
  /// database and engine, so an edit after it uses them.
  const BuiltGraph& built() const { return *state_; }
  /// Takes a finished build: it replaces the current graph and what it was built from through
  /// an undoable command.
  void take_build(const std::shared_ptr<const BuiltGraph>& built);
  /// Undoable graph edits; false with a message when the edit does not apply (nothing changes).
  bool delete_transition(int edge, QString* error);
  bool merge_nodes(const std::vector<int>& nodes, QString* error);
  /// The review of transition `edge` of the graph (null: not reviewed).
  const TransitionReview* review_of(int edge) const;
  /// Marks transition `edge` accepted or rejected with `note` (nullopt: not reviewed, the note
  /// dropped too), one undo
  /// step: a rejected transition is removed from the graph ("rejected" by review), and one no
  /// longer rejected is put back. False with a message when the graph cannot be edited yet.
  bool set_review(int edge, std::optional<TransitionReview::Mark> mark, const std::string& note, QString* error);
  /// Sets the default poses (global frames) and rebuilds the default rings.
  bool set_default_poses(const std::vector<int>& poses, QString* error);
  /// Where the graph is saved: the project's graph file, or PROJECT.mggraph beside the project.
  std::filesystem::path graph_path() const;

  /// Used by commands only.
  void apply_sync(int take, int sensor, const SensorSync& sync);
  void apply_site(int take, int sensor, const std::string& site);
  void apply_append_takes(const std::vector<std::pair<std::shared_ptr<const Take>, TakeEntry>>& takes);
  void apply_remove_last_takes(std::size_t count);
  void apply_settings(const SearchSettings& search, const EvaluationSetup& evaluation);
  void apply_takes(const std::vector<TakeEdit>& edits);
  void apply_reviews(const std::vector<TransitionReview>& reviews);
  void apply_state(std::shared_ptr<BuiltGraph> state, GraphChange what);

 signals:
  void project_opened();
  void take_ready(int take);
  void take_failed(int take, const QString& message);
  /// A sensor's synchronisation or site changed (an edit, undo or redo).
  void sync_changed(int take, int sensor);
  /// Takes were added or removed (an import, its undo or redo): the take list is to be shown anew.
  void takes_changed();
  /// The project's transition reviews changed (an edit, undo or redo).
  void reviews_changed();
  /// The labels of take `take` changed (an edit, undo or redo).
  void labels_changed(int take);
  void sensor_attached(int take);
  void attach_failed(int take, const QString& message);
  /// The project's search settings or evaluation setup changed (an edit, undo or redo).
  void settings_changed();
  void graph_changed(mg::editor::GraphChange what);
  /// The database of a loaded graph is ready: graph edits are possible.
  void database_ready();
  void graph_error(const QString& message);

 private:
  Project project_;
  bool open_ = false;
  QUndoStack undo_;
  std::map<int, std::shared_ptr<const Take>> takes_;
  std::map<int, QFuture<void>> loading_;  ///< takes being imported, by index
  std::map<int, quint64> load_serials_;   ///< which request each of them is (a removed take's is dropped)
  quint64 load_serial_ = 0;
  std::vector<QFuture<void>> abandoned_;  ///< imports for projects open before, waited for at the end
  std::vector<QFuture<void>> attaching_;  ///< sensor files being read (attach_sensor), waited for at the end
  quint64 generation_ = 0;                ///< counts opened projects: late imports are dropped
  std::map<std::pair<int, int>, std::shared_ptr<const SensorStream>> virtual_;
  /// The current graph state. Undo commands hold the states before and after them; a loaded
  /// graph's state is filled in place when its database is ready, so every command holding it
  /// sees the database.
  std::shared_ptr<BuiltGraph> state_ = std::make_shared<BuiltGraph>();
  BuildGraphJob* prepare_ = nullptr;  ///< builds the database for a graph loaded from a file
  QFuture<void> graph_read_;          ///< the open project's graph file being read
  bool graph_loading_ = false;
  /// What a newly opened or created project (already in project_) starts from: nothing of the
  /// one before (its imports, caches, undo history, graph).
  void forget_open_project();
  /// Drops take `index`'s imported data, its virtual signals and an import of it under way.
  void forget_loaded(int index);
  bool edit(const QString& text, const std::function<void(MotionGraph&)>& change, QString* error);
  /// Reads the project's graph file on a worker into `state` (the state the project opened
  /// with), then prepares its database.
  void read_graph(const std::shared_ptr<BuiltGraph>& state);
  /// Builds the database, engine and scan of the graph in `state` on a worker, filling them in.
  void prepare_database(const std::shared_ptr<BuiltGraph>& state, const GraphParams& params);
};

}  // namespace mg::editor
