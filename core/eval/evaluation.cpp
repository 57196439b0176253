#include "core/eval/evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/text.h"
#include "core/database/take_sync.h"
#include "core/runtime/local_search.h"

namespace mg {

namespace {

std::string trimmed(std::string_view s) { return std::string(text::trim(s)); }

// Equal texts, or texts that read as the same number ("1" and "01"), under every locale.
bool same_value(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const auto x = text::to_double(a), y = text::to_double(b);
  return x && y && *x == *y;
}

std::string column(const ManifestRow& row, const std::string& name) {
  if (name == "take") return row.take;
  if (name == "action") return row.action;
  if (name == "sensor_site") return row.sensor_site;
  const auto it = row.metadata.find(name);
  return it == row.metadata.end() ? std::string() : it->second;
}

std::optional<double> quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

}  // namespace

bool RowFilter::matches(const ManifestRow& row) const {
  for (const auto& [name, values] : terms) {
    const std::string v = column(row, name);
    if (std::none_of(values.begin(), values.end(), [&](const std::string& w) { return same_value(v, w); }))
      return false;
  }
  return true;
}

RowFilter parse_row_filter(std::string_view text) {
  RowFilter f;
  if (trimmed(text).empty()) return f;  // every row
  for (const std::string& term : text::split_list(text, ';')) {
    const auto eq = term.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == term.size())
      throw InvalidArgument(fmt::format("filter term '{}' is not COLUMN=VALUE[,VALUE...]", term));
    auto values = text::split_list(std::string_view(term).substr(eq + 1), ',', false);
    if (values.empty() || std::any_of(values.begin(), values.end(), [](const std::string& v) { return v.empty(); }))
      throw InvalidArgument(fmt::format("filter term '{}' has an empty value", term));
    f.terms.emplace_back(trimmed(std::string_view(term).substr(0, eq)), std::move(values));
  }
  return f;
}

EvalResult score_walk(const MotionGraph& graph, const Database& db, const TestStream& stream, const Walk& walk,
                      const std::vector<std::string>& actions, double grace_s) {
  if (static_cast<int>(walk.frame.size()) != stream.frames) throw InvalidArgument("the walk does not cover the stream");
  // Label shown per stream frame: index into actions, -1 rest.
  const std::vector<int> frame_label = db.label_per_frame(actions);
  const int T = stream.frames;
  std::vector<int> shown(static_cast<std::size_t>(T), -1), onset(static_cast<std::size_t>(T), -1);
  for (int t = 0; t < T; ++t) {
    const int clip = walk.clip[ix(t)];
    const bool ring = clip >= 0 && graph.edge(clip).ring;
    const int f = walk.frame[ix(t)];
    shown[ix(t)] = ring || f < 0 ? -1 : frame_label[ix(f)];
    // A stretch begins where the label changes.
    const bool starts = t == 0 || shown[ix(t - 1)] != shown[ix(t)];
    onset[ix(t)] = starts ? t : onset[ix(t - 1)];
  }
  const int grace = static_cast<int>(std::lround(grace_s * stream.rate_hz));

  EvalResult r;
  r.frames = T;
  r.rate_hz = stream.rate_hz;
  std::map<std::string, ActionScore> per_action;
  for (const auto& a : actions) per_action[a].action = a;
  std::vector<double> lags, wrong;
  std::map<std::string, std::pair<int, int>> type2;  // unknown action -> errors, takes
  int rest_errors = 0;
  int previous_end = -1;  // end of the last take before a rest segment
  for (const auto& seg : stream.segments) {
    const int s = seg.first, e = seg.first + seg.frames;
    if (seg.kind == SegmentKind::rest) {
      const int from = previous_end < 0 ? s : std::max(s, previous_end + grace);
      bool error = false;
      for (int t = from; t < e && !error; ++t) error = shown[ix(t)] >= 0 && onset[ix(t)] == t;
      ++r.rest_segments;
      rest_errors += error;
      continue;
    }
    previous_end = e;
    std::vector<int> count(actions.size(), 0);
    int first_own = -1;
    const int own = static_cast<int>(std::find(actions.begin(), actions.end(), seg.label) - actions.begin());
    for (int t = s; t < std::min(T, e + grace); ++t) {
      const int l = shown[ix(t)];
      if (l < 0 || onset[ix(t)] < s || onset[ix(t)] >= e + grace) continue;
      ++count[ix(l)];
      if (l == own && first_own < 0) first_own = t;
    }
    TakeResult tr;
    tr.take = seg.take;
    tr.label = seg.label;
    tr.kind = seg.kind;
    tr.first = s;
    tr.frames = seg.frames;
    const auto most = std::max_element(count.begin(), count.end());
    if (most != count.end() && *most > 0) tr.shown = actions[ix(most - count.begin())];
    if (seg.kind == SegmentKind::unknown) {
      auto& u = type2[seg.label];
      ++u.second;
      u.first += !tr.shown.empty();
      tr.outcome = tr.shown.empty() ? Outcome::nr : Outcome::ir;
      tr.wrong_s = std::accumulate(count.begin(), count.end(), 0) / stream.rate_hz;
      wrong.push_back(tr.wrong_s);
    } else {
      tr.outcome = tr.shown.empty() ? Outcome::nr : tr.shown == seg.label ? Outcome::cr : Outcome::ir;
      auto& a = per_action[seg.label];
      a.action = seg.label;
      ++a.n;
      a.cr += tr.outcome == Outcome::cr;
      a.ir += tr.outcome == Outcome::ir;
      a.nr += tr.outcome == Outcome::nr;
      if (tr.outcome == Outcome::cr && first_own >= 0) {
        tr.lag_s = (first_own - s) / stream.rate_hz;
        lags.push_back(tr.lag_s);
      }
    }
    ++r.confusion[seg.label][tr.shown];
    r.takes.push_back(tr);
  }
  double sum = 0;
  int counted = 0;
  for (const auto& a : actions) {
    auto sc = per_action[a];
    if (sc.n > 0) {
      sc.cr /= sc.n, sc.ir /= sc.n, sc.nr /= sc.n;
      sum += sc.cr;
      ++counted;
    }
    r.actions.push_back(sc);
  }
  r.accuracy = counted ? sum / counted : 0;
  r.type1_error = r.rest_segments ? static_cast<double>(rest_errors) / r.rest_segments : 0;
  for (const auto& [a, v] : type2) r.type2_error[a] = v.second ? static_cast<double>(v.first) / v.second : 0;
  r.lag_median_s = quantile(lags, 0.5);
  r.lag_p90_s = quantile(lags, 0.9);
  r.wrong_median_s = quantile(wrong, 0.5);
  r.wrong_p90_s = quantile(wrong, 0.9);
  return r;
}

EvalResult run_evaluation(const MotionGraph& graph, const Database& db, const TestStream& stream,
                          const SearchSettings& settings, const std::vector<std::string>& actions, double grace_s,
                          Walk* walk_out) {
  if (stream.sites != db.sensor_count())
    throw InvalidArgument(
        fmt::format("the stream has {} sensor sites, the database {}", stream.sites, db.sensor_count()));
  auto search = make_search(graph, db, settings);
  Walk walk;
  const auto T = static_cast<std::size_t>(stream.frames);
  walk.clip.resize(T), walk.frame.resize(T), walk.d_min.resize(T), walk.threshold.resize(T), walk.transition.resize(T);
  const auto t0 = std::chrono::steady_clock::now();
  for (int t = 0; t < stream.frames; ++t) {
    const SearchStep s = search->step(stream.acc_at(t), stream.gyro_at(t));
    const auto i = static_cast<std::size_t>(t);
    walk.clip[i] = s.clip, walk.frame[i] = s.frame, walk.d_min[i] = s.d_min, walk.threshold[i] = s.threshold;
    walk.transition[i] = s.transition;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EvalResult r = score_walk(graph, db, stream, walk, actions, grace_s);
  r.mode = std::string(search_mode_name(settings.mode));
  r.search_us_per_frame = stream.frames ? seconds * 1e6 / stream.frames : 0;
  if (walk_out) *walk_out = std::move(walk);
  return r;
}

namespace {

// The still start of each train take (the middle of its still head, else its first frame), and
// of those the one closest to all others: the pose the performer rests in.
int choose_default_pose(const Database& db, const std::vector<int>& heads) {
  const PoseDistance pose(db);
  int best = heads.front();
  double best_sum = std::numeric_limits<double>::infinity();
  for (int a : heads) {
    double sum = 0;
    for (int b : heads) sum += a == b ? 0 : pose(a, b);
    if (sum < best_sum) best_sum = sum, best = a;
  }
  return best;
}

}  // namespace

namespace {

// A take the protocol may use: its columns (for the filters) and how to load it as a take with
// its project entry.
struct SourceRow {
  ManifestRow row;
  std::function<std::pair<Take, TakeEntry>()> load;
};

Protocol prepare_rows(const std::vector<SourceRow>& rows, const std::string& where, const RowFilter& train,
                      const RowFilter& test, const EvalOptions& options,
                      const std::function<bool(std::string_view, double)>& progress) {
  auto report = [&](std::string_view stage, double f) {
    if (progress && !progress(stage, f)) throw Cancelled();
  };
  if (options.actions.empty()) throw InvalidArgument("no actions to evaluate");
  const std::set<std::string> actions(options.actions.begin(), options.actions.end());
  const std::set<std::string> unknown(options.unknown.begin(), options.unknown.end());
  // Fillers (the match parameters' `fillers`): their train takes join the database as rivals
  // that are never started; their test takes stay out of the stream.
  if (options.settings.mode != SearchMode::match && !options.settings.match.fillers.empty())
    throw InvalidArgument("fillers are for the match search");
  const std::vector<std::string>& filler_list = options.settings.fillers();
  const std::set<std::string> fillers(filler_list.begin(), filler_list.end());
  for (const auto& f : fillers)
    if (actions.count(f) || unknown.count(f))
      throw InvalidArgument(fmt::format("filler '{}' is also an action or unknown", f));
  for (const auto& u : unknown)
    if (actions.count(u)) throw InvalidArgument(fmt::format("action '{}' is both known and unknown", u));
  const bool own_filler_filter = !trimmed(options.filler_train).empty();
  RowFilter filler_train = train;
  if (own_filler_filter) {
    if (fillers.empty()) throw InvalidArgument("a filler train filter is given but no filler");
    try {
      filler_train = parse_row_filter(options.filler_train);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(fmt::format("filler train filter: {}", e.what()));
    }
  }
  std::vector<const SourceRow*> train_rows, test_rows;
  for (const auto& r : rows) {
    if ((train.matches(r.row) && actions.count(r.row.action)) ||
        (filler_train.matches(r.row) && fillers.count(r.row.action)))
      train_rows.push_back(&r);
    if (test.matches(r.row) && (actions.count(r.row.action) || unknown.count(r.row.action))) test_rows.push_back(&r);
  }
  std::set<std::string> trained;
  for (const auto* r : train_rows) trained.insert(r->row.action);
  if (std::none_of(trained.begin(), trained.end(), [&](const std::string& a) { return actions.count(a) > 0; }))
    throw InvalidArgument(fmt::format("{}: no take matches the train filter with one of the actions", where));
  for (const auto& f : fillers)
    if (!trained.count(f))
      throw InvalidArgument(fmt::format("{}: no take matches the {}train filter with the filler '{}'", where,
                                        own_filler_filter ? "filler " : "", f));
  if (test_rows.empty())
    throw InvalidArgument(fmt::format("{}: no take matches the test filter with one of the actions", where));
  for (const auto* a : train_rows)
    for (const auto* b : test_rows)
      if (a->row.take == b->row.take)
        throw InvalidArgument(fmt::format("take '{}' is in both the train and the test set", a->row.take));
  Protocol p;
  // Train takes: import, synchronise, cut the labels to the motion.
  Project project;
  std::vector<Take> takes;
  for (std::size_t i = 0; i < train_rows.size(); ++i) {
    report("import", static_cast<double>(i) / static_cast<double>(train_rows.size() + test_rows.size()));
    auto [t, e] = train_rows[i]->load();
    project.takes.push_back(std::move(e));
    takes.push_back(std::move(t));
    p.train_takes.push_back(train_rows[i]->row.take);
  }
  report("synchronise", 0);
  synchronise_project(project, {}, false, 0, [&](std::size_t d, std::size_t n) {
    return !progress || progress("synchronise", static_cast<double>(d) / static_cast<double>(n));
  });
  std::vector<int> head_frames(takes.size(), 0);  // motion frame in the middle of the still start
  for (std::size_t i = 0; i < takes.size(); ++i) {
    auto& e = project.takes[i];
    const Take& t = takes[i];
    if (t.sensors.empty() || e.sensors.empty() || t.rate_hz() <= 0) continue;
    const SensorStream& s = t.sensors.front();
    const StillEnds still = still_ends(s, options.still);
    if (still.head >= s.samples()) continue;  // never moves: keep the label as it is
    const auto& sync = e.sensors.front().sync;
    auto to_frame = [&](double ts) {
      return static_cast<int>(std::lround((sync.rate_ratio * ts + sync.offset_s) * t.rate_hz()));
    };
    const int n = t.frames();
    const int begin = std::clamp(to_frame(s.times_s[ix(still.head)]), 0, n);
    const int end = std::clamp(to_frame(s.times_s[ix(s.samples() - 1 - still.tail)]) + 1, begin, n);
    head_frames[i] = std::clamp(to_frame(s.times_s[ix(still.head / 2)]), 0, std::max(0, n - 1));
    for (auto& l : e.labels) l.begin = std::max(l.begin, begin), l.end = std::min(l.end, end);
    e.labels.erase(std::remove_if(e.labels.begin(), e.labels.end(), [](const Label& l) { return l.end <= l.begin; }),
                   e.labels.end());
  }
  report("database", 0);
  p.db = build_database(takes, project.takes, options.database);

  report("graph", 0);
  GraphParams gp = options.graph;
  std::vector<int> heads;
  for (std::size_t i = 0; i < takes.size(); ++i) {
    if (fillers.count(train_rows[i]->row.action)) continue;  // the avatar rests in a pose of the actions' takes
    const auto& dt = p.db.takes[i];
    const int f = static_cast<int>(std::lround(head_frames[i] / takes[i].rate_hz() * p.db.rate_hz));
    heads.push_back(dt.first + std::clamp(f, 0, dt.frames - 1));
  }
  gp.default_poses = {choose_default_pose(p.db, heads)};
  BuildResult built =
      build_motion_graph(p.db, gp, [&](std::string_view, double f) { return !progress || progress("graph", f); });
  p.graph = std::move(built.graph);
  p.build = built.stats;

  report("stream", 0);
  std::vector<TestTake> tests;
  for (std::size_t i = 0; i < test_rows.size(); ++i) {
    report("import",
           static_cast<double>(train_rows.size() + i) / static_cast<double>(train_rows.size() + test_rows.size()));
    const ManifestRow& row = test_rows[i]->row;
    Take t = test_rows[i]->load().first;
    TestTake tt;
    tt.name = row.take;
    tt.label = row.action;
    tt.unknown = unknown.count(row.action) > 0;
    for (const auto& site : p.db.sensor_sites) {
      const auto it =
          std::find_if(t.sensors.begin(), t.sensors.end(), [&](const SensorStream& s) { return s.site == site; });
      if (it != t.sensors.end())
        tt.sensors.push_back(*it);
      else if (t.sensors.size() == 1 && p.db.sensor_sites.size() == 1)
        tt.sensors.push_back(t.sensors.front());  // worn elsewhere: fed as is
      else
        throw InvalidArgument(fmt::format("{}: test take '{}' has no sensor at site '{}'", where, row.take, site));
    }
    tests.push_back(std::move(tt));
    p.test_takes.push_back(row.take);
  }
  StreamParams sp;
  sp.rate_hz = p.db.rate_hz;
  sp.rest_s = options.rest_s;
  sp.seed = options.seed;
  sp.still = options.still;
  p.stream = make_test_stream(tests, sp);
  return p;
}

}  // namespace

Protocol prepare_protocol(const std::filesystem::path& manifest, const RowFilter& train, const RowFilter& test,
                          const EvalOptions& options, const std::function<bool(std::string_view, double)>& progress) {
  std::vector<SourceRow> rows;
  for (auto& row : read_manifest(manifest)) {
    SourceRow r;
    r.row = row;
    r.load = [row, manifest]() { return import_manifest_entry(manifest, row); };
    rows.push_back(std::move(r));
  }
  return prepare_rows(rows, manifest.string(), train, test, options, progress);
}

EvalOptions evaluation_options(const Project& project, const MotionGraph* graph) {
  EvalOptions o;
  const EvaluationSetup& e = project.evaluation;
  o.actions = e.actions;
  o.unknown = e.unknown;
  o.settings = project.search;
  o.filler_train = e.filler_train;
  o.seed = e.seed;
  o.rest_s = e.rest_s;
  o.database = project.database;
  if (graph) {
    o.graph = graph->params;
    o.graph.default_poses.clear();  // the protocol picks its own from the train takes
  }
  return o;
}

Protocol prepare_protocol(const Project& project, const RowFilter& train, const RowFilter& test,
                          const EvalOptions& options, const std::function<bool(std::string_view, double)>& progress) {
  std::vector<SourceRow> rows;
  for (const auto& e : project.takes) {
    SourceRow r;
    r.row.take = e.name;
    r.row.action = e.labels.empty() ? std::string() : e.labels.front().name;
    r.row.metadata = e.metadata;
    if (!e.sensors.empty()) r.row.sensor_site = e.sensors.front().site;
    r.load = [e]() { return std::pair<Take, TakeEntry>(load_take(e), e); };
    rows.push_back(std::move(r));
  }
  return prepare_rows(rows, project.path.empty() ? std::string("the project") : project.path.string(), train, test,
                      options, progress);
}

}  // namespace mg
