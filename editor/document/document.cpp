#include "editor/document/document.h"

#include <QUndoCommand>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/output_guard.h"
#include "core/base/text.h"
#include "core/database/take_sync.h"
#include "core/graph/graph_build.h"
#include "core/graph/graph_file.h"
#include "core/review/transition_quality.h"
#include "editor/jobs/background.h"

namespace mg::editor {
namespace {

class SetSyncCommand : public QUndoCommand {
 public:
  SetSyncCommand(Document* doc, int take, int sensor, SensorSync before, SensorSync after)
      : doc_(doc), take_(take), sensor_(sensor), before_(before), after_(after) {
    setText(QObject::tr("Change sync offset"));
  }
  int id() const override { return 1; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = dynamic_cast<const SetSyncCommand*>(other);
    if (!o || o->take_ != take_ || o->sensor_ != sensor_) return false;
    after_ = o->after_;
    return true;
  }
  void redo() override { doc_->apply_sync(take_, sensor_, after_); }
  void undo() override { doc_->apply_sync(take_, sensor_, before_); }

 private:
  Document* doc_;
  int take_, sensor_;
  SensorSync before_, after_;
};

// The project's search settings and evaluation setup, before and after.
class SetSettingsCommand : public QUndoCommand {
 public:
  SetSettingsCommand(Document* doc, const QString& text, SearchSettings search_before, EvaluationSetup eval_before,
                     SearchSettings search_after, EvaluationSetup eval_after)
      : doc_(doc),
        search_before_(std::move(search_before)),
        search_after_(std::move(search_after)),
        eval_before_(std::move(eval_before)),
        eval_after_(std::move(eval_after)) {
    setText(text);
  }
  void redo() override { doc_->apply_settings(search_after_, eval_after_); }
  void undo() override { doc_->apply_settings(search_before_, eval_before_); }

 private:
  Document* doc_;
  SearchSettings search_before_, search_after_;
  EvaluationSetup eval_before_, eval_after_;
};

class SetSiteCommand : public QUndoCommand {
 public:
  SetSiteCommand(Document* doc, int take, int sensor, std::string before, std::string after)
      : doc_(doc), take_(take), sensor_(sensor), before_(std::move(before)), after_(std::move(after)) {
    setText(QObject::tr("Set sensor site to %1").arg(QString::fromStdString(after_)));
  }
  void redo() override { doc_->apply_site(take_, sensor_, after_); }
  void undo() override { doc_->apply_site(take_, sensor_, before_); }

 private:
  Document* doc_;
  int take_, sensor_;
  std::string before_, after_;
};

// Imported takes appended at the end of the project: undo removes them (the indices of the
// takes before them never move), redo appends them again with their imported data.
class AddTakesCommand : public QUndoCommand {
 public:
  AddTakesCommand(Document* doc, std::vector<std::pair<std::shared_ptr<const Take>, TakeEntry>> takes)
      : doc_(doc), takes_(std::move(takes)) {
    setText(takes_.size() == 1 ? QObject::tr("Import take %1").arg(QString::fromStdString(takes_.front().second.name))
                               : QObject::tr("Import %1 takes").arg(takes_.size()));
  }
  void redo() override { doc_->apply_append_takes(takes_); }
  void undo() override { doc_->apply_remove_last_takes(takes_.size()); }

 private:
  Document* doc_;
  std::vector<std::pair<std::shared_ptr<const Take>, TakeEntry>> takes_;
};

// Take entries before and after an edit (labels, a sensor file attached, a synchronisation),
// with the imported take of each side where the edit read one.
class EditTakesCommand : public QUndoCommand {
 public:
  EditTakesCommand(Document* doc, const QString& text, std::vector<Document::TakeEdit> before,
                   std::vector<Document::TakeEdit> after)
      : doc_(doc), before_(std::move(before)), after_(std::move(after)) {
    setText(text);
  }
  void redo() override { doc_->apply_takes(after_); }
  void undo() override { doc_->apply_takes(before_); }

 private:
  Document* doc_;
  std::vector<Document::TakeEdit> before_, after_;
};

bool same_sensors(const TakeEntry& a, const TakeEntry& b) {
  if (a.sensor != b.sensor || a.sensors.size() != b.sensors.size()) return false;
  for (std::size_t i = 0; i < a.sensors.size(); ++i)
    if (a.sensors[i].name != b.sensors[i].name) return false;
  return true;
}

// An entry as the project file stores it: what tells two entries apart.
std::string entry_json(const TakeEntry& e) {
  Project p;
  p.takes.push_back(e);
  return project_to_json(p, "/");
}

bool same_sensor(const SensorEntry& a, const SensorEntry& b) {
  return a.name == b.name && a.site == b.site && a.orientation.coeffs() == b.orientation.coeffs() &&
         a.sync.source == b.sync.source && a.sync.offset_s == b.sync.offset_s &&
         a.sync.rate_ratio == b.sync.rate_ratio && a.sync.confidence == b.sync.confidence;
}

bool same_labels(const std::vector<Label>& a, const std::vector<Label>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const Label& x, const Label& y) {
           return x.name == y.name && x.begin == y.begin && x.end == y.end;
         });
}

// The project's transition reviews before and after.
class SetReviewsCommand : public QUndoCommand {
 public:
  SetReviewsCommand(Document* doc, std::vector<TransitionReview> before, std::vector<TransitionReview> after,
                    QUndoCommand* parent)
      : QUndoCommand(parent), doc_(doc), before_(std::move(before)), after_(std::move(after)) {}
  void redo() override { doc_->apply_reviews(after_); }
  void undo() override { doc_->apply_reviews(before_); }

 private:
  Document* doc_;
  std::vector<TransitionReview> before_, after_;
};

// Graph changes keep both states: undo and redo swap them whole (the graph with the database,
// engine and scan it belongs to), so an undone edit is the graph as it was, byte for byte, and
// an undone rebuild brings back what the old graph was built from.
class GraphCommand : public QUndoCommand {
 public:
  GraphCommand(Document* doc, const QString& text, std::shared_ptr<BuiltGraph> before,
               std::shared_ptr<BuiltGraph> after, GraphChange what, QUndoCommand* parent = nullptr)
      : QUndoCommand(parent), doc_(doc), before_(std::move(before)), after_(std::move(after)), what_(what) {
    setText(text);
  }
  void redo() override { doc_->apply_state(after_, what_); }
  void undo() override { doc_->apply_state(before_, what_); }

 private:
  Document* doc_;
  std::shared_ptr<BuiltGraph> before_, after_;
  GraphChange what_;
};

}  // namespace

Document::Document(QObject* parent) : QObject(parent) {}

Document::~Document() {
  graph_read_.waitForFinished();
  for (auto& [index, future] : loading_) future.waitForFinished();
  for (auto& future : abandoned_) future.waitForFinished();
  for (auto& future : attaching_) future.waitForFinished();
}

void Document::read_graph(const std::shared_ptr<BuiltGraph>& state) {
  const std::weak_ptr<BuiltGraph> loaded = state;
  const quint64 generation = generation_;
  graph_loading_ = true;
  graph_read_ = run_in_background<MotionGraph>(
      this, [file = project_.graph]() { return std::make_shared<const MotionGraph>(load_graph(file)); },
      tr("cancelled"),
      [this, loaded, generation](std::shared_ptr<const MotionGraph> graph, const QString& error) {
        if (generation != generation_) return;  // another project was opened meanwhile
        graph_loading_ = false;
        const auto s = loaded.lock();
        if (!graph) {
          emit graph_error(error);
          return;
        }
        // Gone (closed), or given a graph already: a build finished first and replaced the
        // state, and undoing it comes back to this one, which is filled in.
        if (!s || s->graph) return;
        s->graph = std::move(graph);
        // Edits need the database the graph was built from: prepared in the background.
        prepare_database(s, s->graph->params);
        if (s == state_) emit graph_changed(GraphChange::all);
      });
}

void Document::prepare_database(const std::shared_ptr<BuiltGraph>& state, const GraphParams& params) {
  delete prepare_;  // a preparation for an earlier project is cancelled and waited for
  prepare_ = new BuildGraphJob(this);
  const std::weak_ptr<BuiltGraph> loaded = state;
  connect(prepare_, &BuildGraphJob::finished, this, [this, loaded](const std::shared_ptr<const BuiltGraph>& b) {
    const auto s = loaded.lock();
    if (!s) return;  // the project was closed, or the state undone away for good
    s->database = b->database;
    s->engine = b->engine;
    s->scan = b->scan;
    s->sorted_minima = b->sorted_minima;
    if (s != state_) return;  // a rebuild came first: an undo back to the loaded graph will find them
    emit database_ready();
    emit graph_changed(GraphChange::distances);  // the views pick up the distances
  });
  connect(prepare_, &BuildGraphJob::failed, this, &Document::graph_error);
  prepare_->start(project_, params, false);
}

void Document::forget_open_project() {
  open_ = true;
  ++generation_;  // imports and a graph read still running for the project before are dropped
  std::erase_if(abandoned_, [](const QFuture<void>& f) { return f.isFinished(); });
  for (auto& [index, future] : loading_) abandoned_.push_back(future);
  if (graph_loading_) abandoned_.push_back(graph_read_);
  graph_loading_ = false;
  loading_.clear();
  load_serials_.clear();
  takes_.clear();
  virtual_.clear();
  undo_.clear();
  state_ = std::make_shared<BuiltGraph>();
}

bool Document::open(const QString& path, QString* error, const ApproveOutside& approve) {
  try {
    Project p = load_project(path.toStdString());
    if (const auto outside = files_outside_folder(p); !outside.empty() && approve && !approve(outside)) {
      if (error) error->clear();
      return false;
    }
    project_ = std::move(p);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  forget_open_project();
  // The graph file (tens of megabytes for an hour of capture) is read on a worker: the project
  // shows at once, its graph when read.
  if (!project_.graph.empty()) read_graph(state_);
  emit project_opened();
  emit graph_changed(GraphChange::all);
  return true;
}

bool Document::create(const QString& path, QString* error) {
  Project p;
  try {
    const std::filesystem::path file = std::filesystem::absolute(path.toStdString());
    if (const FileKind kind = sniff_file_kind(file); kind != FileKind::missing && kind != FileKind::project)
      throw InvalidArgument(
          fmt::format("{}: is {}, not a project: choose another name", file.string(), describe(kind)));
    save_project(p, file);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  project_ = std::move(p);
  forget_open_project();
  emit project_opened();
  emit graph_changed(GraphChange::all);
  return true;
}

bool Document::save(QString* error) {
  try {
    if (state_->graph) {
      const auto path = graph_path();
      // The project's graph entry may name any file (a hand-edited or shared project): never
      // a take or the project itself, nor a file that is no graph.
      std::vector<std::filesystem::path> inputs = input_files(project_);
      if (!project_.graph.empty()) inputs.pop_back();
      check_outputs({{path, "graph", FileKind::graph}}, inputs);
      save_graph(*state_->graph, path);
      project_.graph = std::filesystem::absolute(path);
    }
    save_project(project_, project_.path);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  undo_.setClean();
  return true;
}

std::shared_ptr<const Take> Document::loaded_take(int index) const {
  const auto it = takes_.find(index);
  return it == takes_.end() ? nullptr : it->second;
}

void Document::request_take(int index) {
  if (index < 0 || index >= static_cast<int>(project_.takes.size()) || takes_.count(index) || loading_.count(index))
    return;
  const TakeEntry entry = project_.takes[ix(index)];
  const quint64 generation = generation_, serial = ++load_serial_;
  load_serials_[index] = serial;
  loading_[index] = run_in_background<Take>(
      this, [entry]() { return std::make_shared<const Take>(load_take(entry)); }, tr("cancelled"),
      [this, index, generation, serial](std::shared_ptr<const Take> take, const QString& error) {
        if (generation != generation_) return;  // another project was opened meanwhile
        // The take was removed meanwhile (an import undone), and its index may be another's now.
        if (const auto it = load_serials_.find(index); it == load_serials_.end() || it->second != serial) return;
        load_serials_.erase(index);
        loading_.erase(index);
        if (!take) {
          emit take_failed(index, error);
          return;
        }
        takes_[index] = std::move(take);
        emit take_ready(index);
      });
}

std::shared_ptr<const SensorStream> Document::virtual_sensor(int take_index, int sensor) {
  auto& slot = virtual_[{take_index, sensor}];
  if (!slot) {
    const auto t = loaded_take(take_index);
    const auto& entry = project_.takes[ix(take_index)];
    if (!t || sensor < 0 || sensor >= static_cast<int>(entry.sensors.size())) return nullptr;
    if (entry.sensors[ix(sensor)].site.empty()) return nullptr;  // not placed yet
    slot = std::make_shared<const SensorStream>(mg::virtual_sensor(*t, entry.sensors[ix(sensor)].site));
  }
  return slot;
}

void Document::add_takes(const std::vector<std::pair<std::shared_ptr<const Take>, TakeEntry>>& takes) {
  if (takes.empty()) return;
  undo_.push(new AddTakesCommand(this, takes));
}

void Document::apply_append_takes(const std::vector<std::pair<std::shared_ptr<const Take>, TakeEntry>>& takes) {
  for (const auto& [take, entry] : takes) {
    if (take) takes_[static_cast<int>(project_.takes.size())] = take;
    project_.takes.push_back(entry);
  }
  emit takes_changed();
}

void Document::forget_loaded(int index) {
  takes_.erase(index);
  std::erase_if(virtual_, [index](const auto& kv) { return kv.first.first == index; });
  if (const auto it = loading_.find(index); it != loading_.end()) {  // its result is dropped
    abandoned_.push_back(it->second);
    loading_.erase(it);
  }
  load_serials_.erase(index);
}

void Document::apply_remove_last_takes(std::size_t count) {
  for (std::size_t i = 0; i < count && !project_.takes.empty(); ++i) {
    forget_loaded(static_cast<int>(project_.takes.size()) - 1);
    project_.takes.pop_back();
  }
  emit takes_changed();
}

void Document::edit_takes(const QString& text, std::vector<TakeEdit> edits) {
  std::vector<TakeEdit> before;
  std::erase_if(edits, [this](const TakeEdit& e) {
    if (e.take < 0 || e.take >= static_cast<int>(project_.takes.size())) return true;
    const TakeEntry& now = project_.takes[ix(e.take)];
    return e.loaded == nullptr && entry_json(now) == entry_json(e.entry);
  });
  if (edits.empty()) return;
  before.reserve(edits.size());
  for (const TakeEdit& e : edits) before.push_back({e.take, project_.takes[ix(e.take)], loaded_take(e.take)});
  undo_.push(new EditTakesCommand(this, text, std::move(before), std::move(edits)));
}

void Document::apply_takes(const std::vector<TakeEdit>& edits) {
  bool other_sensors = false;
  for (const TakeEdit& e : edits) {
    TakeEntry& entry = project_.takes.at(ix(e.take));
    const TakeEntry old = std::exchange(entry, e.entry);
    if (e.loaded) takes_[e.take] = e.loaded;
    if (!same_sensors(old, entry)) {
      other_sensors = true;
      if (!e.loaded)
        forget_loaded(e.take);  // read again, with these sensors, when next shown
      else
        std::erase_if(virtual_, [&e](const auto& kv) { return kv.first.first == e.take; });
      continue;
    }
    if (!same_labels(old.labels, entry.labels)) emit labels_changed(e.take);
    for (std::size_t s = 0; s < entry.sensors.size(); ++s) {
      if (old.sensors[s].site != entry.sensors[s].site) virtual_.erase({e.take, static_cast<int>(s)});
      if (!same_sensor(old.sensors[s], entry.sensors[s])) emit sync_changed(e.take, static_cast<int>(s));
    }
  }
  if (other_sensors) emit takes_changed();
}

bool Document::set_labels(int take_index, std::vector<Label> labels, const QString& text, QString* error) {
  if (take_index < 0 || take_index >= static_cast<int>(project_.takes.size())) return false;
  const auto loaded = loaded_take(take_index);
  for (const Label& l : labels) {
    QString why;
    if (text::trim(l.name).empty())
      why = tr("a label needs a name");
    else if (l.begin < 0 || l.end <= l.begin)
      why = tr("label %1 must cover at least one frame (it is %2 to %3)")
                .arg(QString::fromStdString(l.name))
                .arg(l.begin)
                .arg(l.end);
    else if (loaded && l.end > loaded->frames())
      why = tr("label %1 ends at frame %2; the take has %3")
                .arg(QString::fromStdString(l.name))
                .arg(l.end)
                .arg(loaded->frames());
    if (!why.isEmpty()) {
      if (error) *error = why;
      return false;
    }
  }
  std::stable_sort(labels.begin(), labels.end(), [](const Label& a, const Label& b) { return a.begin < b.begin; });
  TakeEntry entry = project_.takes[ix(take_index)];
  if (same_labels(entry.labels, labels)) return true;
  entry.labels = std::move(labels);
  edit_takes(text, {{take_index, std::move(entry), nullptr}});
  return true;
}

QStringList Document::label_names() const {
  QStringList names;
  for (const TakeEntry& t : project_.takes)
    for (const Label& l : t.labels)
      if (!names.contains(QString::fromStdString(l.name))) names << QString::fromStdString(l.name);
  names.sort(Qt::CaseInsensitive);
  return names;
}

void Document::attach_sensor(int take_index, const std::filesystem::path& file) {
  if (take_index < 0 || take_index >= static_cast<int>(project_.takes.size())) return;
  TakeEntry entry = project_.takes[ix(take_index)];
  entry.sensor = std::filesystem::absolute(file).lexically_normal();
  const quint64 generation = generation_;
  std::erase_if(attaching_, [](const QFuture<void>& f) { return f.isFinished(); });
  attaching_.push_back(run_in_background<std::pair<Take, TakeEntry>>(
      this,
      [entry]() {
        // The motion as before with the new file's streams (load_take gives a stream of the
        // same name as one before its site).
        Take take = load_take(entry);
        TakeEntry after = entry;
        std::vector<SensorEntry> sensors;
        for (const auto& s : take.sensors) {
          sensors.push_back({s.name, s.site, Eigen::Quaterniond::Identity(), {}});
        }
        after.sensors = std::move(sensors);
        return std::make_shared<const std::pair<Take, TakeEntry>>(std::move(take), std::move(after));
      },
      tr("cancelled"),
      [this, take_index, generation, motion = entry.motion, file](
          const std::shared_ptr<const std::pair<Take, TakeEntry>>& result, const QString& error) {
        // Another project, or the take gone meanwhile: nothing to attach to.
        if (generation != generation_ || take_index >= static_cast<int>(project_.takes.size()) ||
            project_.takes[ix(take_index)].motion != motion)
          return;
        if (!result) {
          emit attach_failed(take_index, error);
          return;
        }
        if (result->first.sensors.empty()) {
          emit attach_failed(take_index,
                             tr("%1: no accelerometer stream in it").arg(QString::fromStdString(file.string())));
          return;
        }
        edit_takes(
            tr("Attach %1 to %2")
                .arg(QString::fromStdString(file.filename().string()), QString::fromStdString(result->second.name)),
            {{take_index, result->second, std::make_shared<const Take>(result->first)}});
        emit sensor_attached(take_index);
      }));
}

void Document::set_sync_offset(int take_index, int sensor, double offset_s) {
  const SensorSync before =
      project_.takes.at(static_cast<std::size_t>(take_index)).sensors.at(static_cast<std::size_t>(sensor)).sync;
  SensorSync after = before;
  after.source = SensorSync::Source::manual;
  after.offset_s = offset_s;
  undo_.push(new SetSyncCommand(this, take_index, sensor, before, after));
}

void Document::set_sensor_site(int take_index, int sensor, const std::string& site) {
  const std::string before =
      project_.takes.at(static_cast<std::size_t>(take_index)).sensors.at(static_cast<std::size_t>(sensor)).site;
  if (before == site) return;
  undo_.push(new SetSiteCommand(this, take_index, sensor, before, site));
}

void Document::apply_site(int take_index, int sensor, const std::string& site) {
  project_.takes.at(static_cast<std::size_t>(take_index)).sensors.at(static_cast<std::size_t>(sensor)).site = site;
  virtual_.erase({take_index, sensor});
  emit sync_changed(take_index, sensor);
}

void Document::apply_sync(int take_index, int sensor, const SensorSync& sync) {
  project_.takes.at(static_cast<std::size_t>(take_index)).sensors.at(static_cast<std::size_t>(sensor)).sync = sync;
  emit sync_changed(take_index, sensor);
}

void Document::set_search_settings(const SearchSettings& settings) {
  if (settings == project_.search) return;
  undo_.push(new SetSettingsCommand(this, tr("Change search settings"), project_.search, project_.evaluation, settings,
                                    project_.evaluation));
}

void Document::set_evaluation(const EvaluationSetup& setup) {
  if (setup == project_.evaluation) return;
  undo_.push(new SetSettingsCommand(this, tr("Change evaluation setup"), project_.search, project_.evaluation,
                                    project_.search, setup));
}

void Document::apply_settings(const SearchSettings& search, const EvaluationSetup& evaluation) {
  project_.search = search;
  project_.evaluation = evaluation;
  emit settings_changed();
}

std::filesystem::path Document::graph_path() const {
  if (!project_.graph.empty()) return project_.graph;
  auto p = project_.path;
  return p.replace_extension(".mggraph");
}

std::string Document::serialised_graph() const { return state_->graph ? graph_to_json(*state_->graph) : std::string(); }

void Document::apply_state(std::shared_ptr<BuiltGraph> state, GraphChange what) {
  const bool had_database = state_->database != nullptr;
  state_ = std::move(state);
  emit graph_changed(what);
  if (!had_database && state_->database) emit database_ready();
}

void Document::take_build(const std::shared_ptr<const BuiltGraph>& built) {
  if (!built || !built->graph) return;
  undo_.push(
      new GraphCommand(this, tr("Build motion graph"), state_, std::make_shared<BuiltGraph>(*built), GraphChange::all));
}

bool Document::edit(const QString& text, const std::function<void(MotionGraph&)>& change, QString* error) {
  if (!state_->graph) {
    if (error) *error = tr("There is no motion graph yet: build one first.");
    return false;
  }
  if (!state_->database || !state_->engine) {
    if (error) *error = tr("The takes of the graph are still loading; try again in a moment.");
    return false;
  }
  auto next = std::make_shared<MotionGraph>(*state_->graph);
  try {
    change(*next);
  } catch (const std::exception& e) {
    if (error) *error = QString::fromUtf8(e.what());
    return false;
  }
  auto after = std::make_shared<BuiltGraph>(*state_);  // the same database, engine and scan
  after->graph = std::move(next);
  undo_.push(new GraphCommand(this, text, state_, std::move(after), GraphChange::graph));
  return true;
}

bool Document::delete_transition(int edge, QString* error) {
  return edit(
      tr("Delete transition"), [&](MotionGraph& g) { mg::delete_transition(g, edge); }, error);
}

bool Document::merge_nodes(const std::vector<int>& nodes, QString* error) {
  return edit(
      tr("Merge nodes"), [&](MotionGraph& g) { mg::merge_nodes(g, *state_->engine, nodes); }, error);
}

bool Document::set_default_poses(const std::vector<int>& poses, QString* error) {
  return edit(
      tr("Set default poses"),
      [&](MotionGraph& g) {
        const PoseDistance pose(*state_->database);
        rebuild_default_rings(g, *state_->database, pose, poses);
      },
      error);
}

const TransitionReview* Document::review_of(int edge) const {
  const auto g = state_->graph;
  if (!g || edge < 0 || edge >= static_cast<int>(g->edges.size())) return nullptr;
  const TransitionReview key = review_key(*g, edge);
  for (const TransitionReview& r : project_.reviews)
    if (r.same_transition(key)) return &r;
  return nullptr;
}

bool Document::set_review(int edge, std::optional<TransitionReview::Mark> mark, const std::string& note,
                          QString* error) {
  const auto g = state_->graph;
  if (!g || edge < 0 || edge >= static_cast<int>(g->edges.size()) || g->edge(edge).kind != EdgeKind::transition) {
    if (error) *error = tr("No such transition in the graph.");
    return false;
  }
  TransitionReview key = review_key(*g, edge);
  std::vector<TransitionReview> after = project_.reviews;
  const auto it =
      std::find_if(after.begin(), after.end(), [&key](const TransitionReview& r) { return r.same_transition(key); });
  const bool was_rejected = it != after.end() && it->mark == TransitionReview::Mark::rejected;
  if (!mark) {
    if (it != after.end()) after.erase(it);
  } else {
    key.mark = *mark;
    key.note = note;
    if (it != after.end())
      *it = key;
    else
      after.push_back(key);
  }
  const bool reject = mark == TransitionReview::Mark::rejected && g->edge(edge).alive();
  const bool restore =
      !reject && was_rejected && mark != TransitionReview::Mark::rejected && g->edge(edge).removed == Removal::rejected;
  if ((reject || restore) && (!state_->database || !state_->engine)) {
    if (error) *error = tr("The takes of the graph are still loading; try again in a moment.");
    return false;
  }
  const QString text = reject    ? tr("Reject transition %1").arg(edge)
                       : restore ? tr("Restore transition %1").arg(edge)
                       : mark    ? tr("Accept transition %1").arg(edge)
                                 : tr("Clear the review of transition %1").arg(edge);
  auto* step = new QUndoCommand(text);
  new SetReviewsCommand(this, project_.reviews, std::move(after), step);
  if (reject || restore) {
    auto next = std::make_shared<MotionGraph>(*g);
    if (reject)
      reject_transition(*next, edge);
    else
      restore_transition(*next, edge);
    auto state = std::make_shared<BuiltGraph>(*state_);
    state->graph = std::move(next);
    new GraphCommand(this, text, state_, std::move(state), GraphChange::graph, step);
  }
  undo_.push(step);
  return true;
}

void Document::apply_reviews(const std::vector<TransitionReview>& reviews) {
  project_.reviews = reviews;
  emit reviews_changed();
}

std::string Document::serialised() const {
  const auto base = project_.path.has_parent_path() ? project_.path.parent_path() : std::filesystem::path(".");
  return project_to_json(project_, std::filesystem::absolute(base));
}

}  // namespace mg::editor
