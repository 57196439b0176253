#include "core/database/project.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/json_file.h"
#include "core/base/limits.h"
#include "core/base/text.h"
#include "core/database/manifest.h"

namespace mg {
namespace {

using nlohmann::json;

std::string relative_to(const std::filesystem::path& p, const std::filesystem::path& base) {
  if (p.empty()) return {};
  const auto rel = std::filesystem::absolute(p).lexically_normal().lexically_relative(base.lexically_normal());
  return (rel.empty() ? p : rel).generic_string();
}

std::filesystem::path resolve(const std::string& s, const std::filesystem::path& base) {
  if (s.empty()) return {};
  const std::filesystem::path p(s);
  return std::filesystem::absolute(p.is_absolute() ? p : base / p).lexically_normal();
}

const char* source_name(SensorSync::Source s) {
  switch (s) {
    case SensorSync::Source::automatic:
      return "automatic";
    case SensorSync::Source::manual:
      return "manual";
    case SensorSync::Source::none:
      break;
  }
  return "none";
}

SensorSync::Source source_from(const std::string& s) {
  if (s == "automatic") return SensorSync::Source::automatic;
  if (s == "manual") return SensorSync::Source::manual;
  if (s == "none") return SensorSync::Source::none;
  throw std::invalid_argument("unknown sync source '" + s + "' (expected none, automatic or manual)");
}

// Older project layouts are brought up to the current one here, one version step at a time.
// Version 1 is the first released layout, so there is nothing to migrate yet; a future version 2
// adds `if (version == 1) { ...; version = 2; }`.
void migrate(json& j, int& version) {
  (void)j;
  if (version < 1)
    throw std::invalid_argument(fmt::format("format_version {} was never written by Motion Graph Studio", version));
}

}  // namespace

const TakeEntry* Project::find(const std::string& take) const {
  for (const auto& t : takes)
    if (t.name == take) return &t;
  return nullptr;
}

TakeEntry* Project::find(const std::string& take) {
  return const_cast<TakeEntry*>(static_cast<const Project*>(this)->find(take));
}

Take load_take(const TakeEntry& e) {
  ImportOptions o;
  if (!e.skeleton.empty()) o.skeleton = e.skeleton;
  o.amc_rate_hz = e.amc_rate_hz;
  o.bvh_metres_per_unit = e.bvh_metres_per_unit;
  Take t = import_take(e.motion, o);
  t.name = e.name;
  if (!e.sensor.empty()) attach_sensor_file(t, e.sensor, o);
  for (auto& s : t.sensors) {
    for (const auto& se : e.sensors)
      if (se.name == s.name) s.site = se.site;
  }
  for (const Label& l : e.labels)
    if (l.end > t.frames())
      throw ParseError(
          e.motion.string(), {},
          fmt::format("take '{}': label '{}' ends at frame {}, the take has {}", e.name, l.name, l.end, t.frames()));
  t.labels = e.labels;
  t.metadata.insert(e.metadata.begin(), e.metadata.end());
  return t;
}

TakeEntry entry_of_import(const Take& take, const std::string& name, const std::filesystem::path& motion,
                          const std::filesystem::path& sensor) {
  const auto normal = [](const std::filesystem::path& p) { return std::filesystem::absolute(p).lexically_normal(); };
  TakeEntry e;
  e.name = name;
  e.motion = normal(motion);
  if (!sensor.empty()) e.sensor = normal(sensor);
  if (!take.skeleton_path.empty()) e.skeleton = normal(take.skeleton_path);
  e.labels = take.labels;
  for (const auto& s : take.sensors) e.sensors.push_back({s.name, s.site, Eigen::Quaterniond::Identity(), {}});
  return e;
}

std::pair<Take, TakeEntry> import_manifest_entry(const std::filesystem::path& manifest, const ManifestRow& row) {
  Take t;
  try {
    t = import_manifest_row(row);
  } catch (const ParseError& err) {
    throw ParseError(manifest.string(), FileLocation::at_line(row.line),
                     fmt::format("take '{}': {}", row.take, err.what()));
  }
  TakeEntry e = entry_of_import(t, row.take, row.motion, row.sensor);
  e.metadata = row.metadata;
  return {std::move(t), std::move(e)};
}

Project project_from_manifest(const std::filesystem::path& manifest) {
  Project p;
  for (const ManifestRow& row : read_manifest(manifest)) p.takes.push_back(import_manifest_entry(manifest, row).second);
  return p;
}

namespace {

// Numbers as they enter from a project file: of the right type, finite and in range, so that a
// hand-edited value fails here, naming itself, instead of later as a NaN or a wrapped integer.
std::int64_t whole_in(const json& v, const std::string& what, std::int64_t lo, std::int64_t hi) {
  if (!v.is_number_integer()) throw std::invalid_argument(what + " must be a whole number");
  const bool above = v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(hi);
  const std::int64_t x = above ? hi : v.get<std::int64_t>();
  if (above || x < lo || x > hi)
    throw std::invalid_argument(fmt::format("{} is {}, expected {} to {}", what, v.dump(), lo, hi));
  return x;
}

double number_in(const json& v, const std::string& what, double lo, double hi) {
  if (!v.is_number()) throw std::invalid_argument(what + " must be a number");
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi))
    throw std::invalid_argument(fmt::format("{} is {}, expected {} to {}", what, v.dump(), lo, hi));
  return x;
}

// The search settings as JSON: the mode, each mode's values that differ from its defaults (as
// numbers, booleans and arrays of numbers) and the fillers. Read back through the settings'
// parser, so a value out of range is refused with its key and range.
json search_to_json(const SearchSettings& s) {
  json out;
  out["mode"] = std::string(search_mode_name(s.mode));
  for (const SearchMode mode : {SearchMode::paper, SearchMode::match}) {
    SearchSettings one = s;
    one.mode = mode;
    const auto info = search_setting_info(mode);
    json values = json::object();
    for (const auto& kv : search_settings_text(one)) {
      const auto eq = kv.find('=');
      const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
      const auto i = std::find_if(info.begin(), info.end(), [&](const SettingInfo& x) { return x.key == key; });
      switch (i->kind) {
        case SettingInfo::Kind::flag:
          values[key] = value == "true";
          break;
        case SettingInfo::Kind::whole:
          values[key] = text::to_int(value).value_or(0);
          break;
        case SettingInfo::Kind::real:
          values[key] = text::to_double(value).value_or(0);
          break;
        case SettingInfo::Kind::reals: {
          json items = json::array();
          for (const auto& x : text::split_list(value)) items.push_back(text::to_double(x).value_or(0));
          values[key] = items;
          break;
        }
      }
    }
    out[std::string(search_mode_name(mode))] = values;
  }
  out["fillers"] = s.match.fillers;
  return out;
}

std::string value_text(const std::string& where, const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return fmt::format("{}", v.get<std::int64_t>());
  if (v.is_number()) return fmt::format("{}", v.get<double>());
  if (v.is_array()) {
    std::string out;
    for (const json& x : v) {
      if (!x.is_number()) throw std::invalid_argument(where + " must hold numbers");
      out += (out.empty() ? "" : ",") + fmt::format("{}", x.get<double>());
    }
    return out;
  }
  throw std::invalid_argument(where + " must be a number, true or false, or a list of numbers");
}

SearchSettings search_from_json(const json& j) {
  SearchSettings s;
  if (!j.is_object()) throw std::invalid_argument("search must be an object");
  for (const SearchMode mode : {SearchMode::paper, SearchMode::match}) {
    const std::string name(search_mode_name(mode));
    std::vector<std::string> kv;
    const json values = j.value(name, json::object());
    if (!values.is_object()) throw std::invalid_argument("search." + name + " must be an object");
    for (const auto& [key, v] : values.items()) {
      std::string where = "search." + name;
      where += '.';
      where += key;
      kv.push_back(key + "=" + value_text(where, v));
    }
    try {
      s = parse_search_settings(mode, kv, s);
    } catch (const InvalidArgument& e) {
      throw std::invalid_argument("search." + name + ": " + e.what());
    }
  }
  s.match.fillers = j.value("fillers", std::vector<std::string>{});
  s.mode = search_mode_from_name(j.value("mode", std::string(search_mode_name(kDefaultSearchMode))));
  return s;
}

}  // namespace

std::string project_to_json(const Project& p, const std::filesystem::path& base) {
  json j;
  j["format_version"] = kProjectFormatVersion;
  j["application"] = "Motion Graph Studio";
  j["database"] = {{"rate_hz", p.database.rate_hz},
                   {"points", p.database.points},
                   {"point_weights", p.database.point_weights},
                   {"fill_missing_sensors", p.database.fill_missing_sensors}};
  j["graph"] = relative_to(p.graph, base);
  j["search"] = search_to_json(p.search);
  const EvaluationSetup& ev = p.evaluation;
  j["evaluation"] = {{"train", ev.train},
                     {"test", ev.test},
                     {"actions", ev.actions},
                     {"unknown", ev.unknown},
                     {"filler_train", ev.filler_train},
                     {"seed", ev.seed},
                     {"rest_s", ev.rest_s}};
  json takes = json::array();
  for (const TakeEntry& t : p.takes) {
    json e;
    e["name"] = t.name;
    e["motion"] = relative_to(t.motion, base);
    if (!t.skeleton.empty()) e["skeleton"] = relative_to(t.skeleton, base);
    if (!t.sensor.empty()) e["sensor"] = relative_to(t.sensor, base);
    if (t.amc_rate_hz) e["amc_rate_hz"] = *t.amc_rate_hz;
    if (t.bvh_metres_per_unit) e["bvh_metres_per_unit"] = *t.bvh_metres_per_unit;
    e["metadata"] = t.metadata;
    json labels = json::array();
    for (const Label& l : t.labels) labels.push_back({{"name", l.name}, {"begin", l.begin}, {"end", l.end}});
    e["labels"] = labels;
    json sensors = json::array();
    for (const SensorEntry& s : t.sensors) {
      const auto& q = s.orientation;
      sensors.push_back({{"name", s.name},
                         {"site", s.site},
                         {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                         {"sync",
                          {{"source", source_name(s.sync.source)},
                           {"offset_s", s.sync.offset_s},
                           {"rate_ratio", s.sync.rate_ratio},
                           {"confidence", s.sync.confidence}}}});
    }
    e["sensors"] = sensors;
    takes.push_back(std::move(e));
  }
  j["takes"] = std::move(takes);
  if (!p.reviews.empty()) {  // written once there are any: projects without reviews stay as they were
    json reviews = json::array();
    for (const TransitionReview& r : p.reviews)
      reviews.push_back({{"from_take", r.from_take},
                         {"from_frame", r.from_frame},
                         {"to_take", r.to_take},
                         {"to_frame", r.to_frame},
                         {"mark", to_string(r.mark)},
                         {"note", r.note}});
    j["reviews"] = std::move(reviews);
  }
  return j.dump(2) + "\n";
}

const char* to_string(TransitionReview::Mark m) {
  return m == TransitionReview::Mark::rejected ? "rejected" : "accepted";
}

Project project_from_json(const std::string& text, const std::string& file, const std::filesystem::path& base) {
  json j = parse_json_file(text, file);
  Project p;
  try {
    if (!j.is_object() || !j.contains("format_version"))
      throw std::invalid_argument("not a Motion Graph Studio project (no format_version)");
    const json& fv = j.at("format_version");
    // A JSON integer in range: converting a float or a huge number to int is undefined.
    if (!fv.is_number_integer() ||
        (fv.is_number_unsigned() ? fv.get<std::uint64_t>() > 1000000
                                 : (fv.get<std::int64_t>() < 0 || fv.get<std::int64_t>() > 1000000)))
      throw std::invalid_argument("format_version must be a small whole number");
    int version = static_cast<int>(fv.get<std::int64_t>());
    if (version > kProjectFormatVersion)
      throw std::invalid_argument(
          fmt::format("written by a newer Motion Graph Studio (format_version {}, this one reads up to {})", version,
                      kProjectFormatVersion));
    migrate(j, version);
    const json& d = j.at("database");
    p.database.rate_hz = number_in(d.at("rate_hz"), "database rate_hz", kMinCaptureRateHz, 1000);
    p.database.points = d.value("points", std::vector<std::string>{});
    for (const json& w : d.value("point_weights", json::array()))
      p.database.point_weights.push_back(number_in(w, "a database point weight", 0, 1000));
    if (!p.database.point_weights.empty() && p.database.point_weights.size() != p.database.points.size())
      throw std::invalid_argument(fmt::format("database: {} point weights for {} points",
                                              p.database.point_weights.size(), p.database.points.size()));
    if (!p.database.point_weights.empty() &&
        std::none_of(p.database.point_weights.begin(), p.database.point_weights.end(), [](double w) { return w > 0; }))
      throw std::invalid_argument("database: every point weight is 0");
    p.database.fill_missing_sensors = d.value("fill_missing_sensors", true);
    p.graph = resolve(j.value("graph", std::string()), base);
    if (j.contains("search")) p.search = search_from_json(j.at("search"));
    if (j.contains("evaluation")) {
      const json& ev = j.at("evaluation");
      p.evaluation.train = ev.value("train", std::string());
      p.evaluation.test = ev.value("test", std::string());
      p.evaluation.actions = ev.value("actions", std::vector<std::string>{});
      p.evaluation.unknown = ev.value("unknown", std::vector<std::string>{});
      p.evaluation.filler_train = ev.value("filler_train", std::string());
      p.evaluation.seed = ev.value("seed", std::uint64_t{1});
      p.evaluation.rest_s = ev.value("rest_s", 3.0);
      if (!(p.evaluation.rest_s >= 0.5 && p.evaluation.rest_s <= 60))
        throw std::invalid_argument("evaluation rest_s must lie in [0.5, 60]");
    }
    if (j.contains("reviews")) {
      const json& reviews = j.at("reviews");
      if (!reviews.is_array()) throw std::invalid_argument("reviews must be a list");
      std::set<std::tuple<std::string, int, std::string, int>> seen;
      if (reviews.size() > kMaxReviews)
        throw std::invalid_argument(
            fmt::format("{} transition reviews, more than a project may have ({})", reviews.size(), kMaxReviews));
      for (const json& r : reviews) {
        TransitionReview t;
        t.from_take = r.at("from_take").get<std::string>();
        t.from_frame = static_cast<int>(whole_in(r.at("from_frame"), "review from_frame", 0, kMaxLabelFrame));
        t.to_take = r.at("to_take").get<std::string>();
        t.to_frame = static_cast<int>(whole_in(r.at("to_frame"), "review to_frame", 0, kMaxLabelFrame));
        const std::string mark = r.at("mark").get<std::string>();
        if (mark != "accepted" && mark != "rejected")
          throw std::invalid_argument("review mark '" + mark + "' is neither accepted nor rejected");
        t.mark = mark == "rejected" ? TransitionReview::Mark::rejected : TransitionReview::Mark::accepted;
        t.note = r.value("note", std::string());
        if (!seen.emplace(t.from_take, t.from_frame, t.to_take, t.to_frame).second)
          throw std::invalid_argument(fmt::format("transition {}:{} -> {}:{} is reviewed twice", t.from_take,
                                                  t.from_frame, t.to_take, t.to_frame));
        p.reviews.push_back(std::move(t));
      }
    }
    if (j.at("takes").size() > kMaxTakes)
      throw std::invalid_argument(
          fmt::format("{} takes, more than a project may have ({})", j.at("takes").size(), kMaxTakes));
    for (const json& e : j.at("takes")) {
      TakeEntry t;
      t.name = e.at("name").get<std::string>();
      if (t.name.empty()) throw std::invalid_argument("a take without a name");
      if (p.find(t.name)) throw std::invalid_argument("take '" + t.name + "' is listed twice");
      t.motion = resolve(e.at("motion").get<std::string>(), base);
      t.skeleton = resolve(e.value("skeleton", std::string()), base);
      t.sensor = resolve(e.value("sensor", std::string()), base);
      const std::string of = "take '" + t.name + "': ";
      if (e.contains("amc_rate_hz"))
        t.amc_rate_hz = number_in(e.at("amc_rate_hz"), of + "amc_rate_hz", kMinCaptureRateHz, kMaxCaptureRateHz);
      if (e.contains("bvh_metres_per_unit"))
        t.bvh_metres_per_unit = number_in(e.at("bvh_metres_per_unit"), of + "bvh_metres_per_unit", 1e-5, 1e3);
      t.metadata = e.value("metadata", std::map<std::string, std::string>{});
      for (const json& l : e.value("labels", json::array())) {
        Label label{l.at("name").get<std::string>(), 0, 0};
        if (label.name.empty()) throw std::invalid_argument(of + "a label without a name");
        const std::string what = of + "label '" + label.name + "'";
        label.begin = static_cast<int>(whole_in(l.at("begin"), what + " begin", 0, kMaxLabelFrame));
        label.end = static_cast<int>(whole_in(l.at("end"), what + " end", label.begin, kMaxLabelFrame));
        t.labels.push_back(std::move(label));
      }
      for (const json& s : e.value("sensors", json::array())) {
        SensorEntry se;
        se.name = s.at("name").get<std::string>();
        se.site = s.value("site", std::string());
        const auto q = s.value("orientation_wxyz", std::vector<double>{1, 0, 0, 0});
        if (q.size() != 4) throw std::invalid_argument("orientation_wxyz needs 4 numbers");
        se.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
        const double norm = se.orientation.norm();
        if (!(norm > 0.5 && norm < 2.0)) throw std::invalid_argument("orientation_wxyz is not a rotation");
        if (std::abs(norm - 1.0) > 1e-9) se.orientation.normalize();  // keep stored values bit for bit
        const json& sy = s.at("sync");
        se.sync.source = source_from(sy.value("source", std::string("none")));
        const std::string sensor = of + "sensor '" + se.name + "' ";
        se.sync.offset_s = number_in(sy.value("offset_s", json(0.0)), sensor + "offset_s", -kMaxRecordingSeconds,
                                     kMaxRecordingSeconds);
        se.sync.rate_ratio = sy.value("rate_ratio", 1.0);
        se.sync.confidence = number_in(sy.value("confidence", json(0.0)), sensor + "confidence", 0, 1);
        if (!(se.sync.rate_ratio > 0.5 && se.sync.rate_ratio < 2.0))
          throw std::invalid_argument("rate_ratio out of range");
        t.sensors.push_back(se);
      }
      p.takes.push_back(std::move(t));
    }
  } catch (const json::exception& e) {
    throw ParseError(file, {}, std::string("project content: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw ParseError(file, {}, e.what());
  }
  return p;
}

std::vector<ReferencedFile> referenced_files(const Project& p) {
  std::vector<ReferencedFile> out;
  const auto add = [&](const std::filesystem::path& f, std::string role) {
    if (!f.empty()) out.push_back({std::filesystem::absolute(f).lexically_normal(), std::move(role)});
  };
  for (const TakeEntry& t : p.takes) {
    add(t.motion, "take " + t.name + ": motion");
    add(t.skeleton, "take " + t.name + ": skeleton");
    add(t.sensor, "take " + t.name + ": sensor");
  }
  add(p.graph, "graph");
  return out;
}

std::vector<ReferencedFile> files_outside_folder(const Project& p) {
  std::vector<ReferencedFile> out;
  if (p.path.empty()) return out;
  std::error_code ec;
  const auto folder = std::filesystem::weakly_canonical(std::filesystem::absolute(p.path).parent_path(), ec);
  for (const ReferencedFile& f : referenced_files(p)) {
    const auto real = std::filesystem::weakly_canonical(f.path, ec);
    const auto rel = (ec ? f.path : real).lexically_relative(folder);
    if (ec || rel.empty() || *rel.begin() == "..") out.push_back(f);
  }
  return out;
}

std::vector<std::filesystem::path> input_files(const Project& p) {
  std::vector<std::filesystem::path> out;
  if (!p.path.empty()) out.push_back(p.path);
  for (const auto& f : referenced_files(p)) out.push_back(f.path);
  return out;
}

std::vector<std::string> edits_lost(const Project& old_project, const Project& new_project) {
  // Compared as stored, with every path absolute, so that only what differs counts.
  const json a = json::parse(project_to_json(old_project, "/")), b = json::parse(project_to_json(new_project, "/"));
  std::vector<std::string> lost;
  const auto count = [&](int n, std::string_view one, std::string_view many) {
    if (n > 0) lost.push_back(n == 1 ? fmt::format("1 {}", one) : fmt::format("{} {}", n, many));
  };
  std::map<std::string, const json*> now;
  for (const json& t : b.at("takes")) now[t.at("name").get<std::string>()] = &t;
  int gone = 0, labels = 0, syncs = 0, sensors = 0, other = 0;
  for (const json& t : a.at("takes")) {
    const auto it = now.find(t.at("name").get<std::string>());
    if (it == now.end()) {
      ++gone;
      continue;
    }
    const json& n = *it->second;
    labels += t.at("labels") != n.at("labels");
    std::map<std::string, const json*> their;
    for (const json& s : n.at("sensors")) their[s.at("name").get<std::string>()] = &s;
    for (const json& s : t.at("sensors")) {
      const auto k = their.find(s.at("name").get<std::string>());
      const bool synced = s.at("sync").at("source") != "none";
      if (synced && (k == their.end() || k->second->at("sync") != s.at("sync"))) ++syncs;
      if (k == their.end() || k->second->at("site") != s.at("site") ||
          k->second->at("orientation_wxyz") != s.at("orientation_wxyz"))
        ++sensors;
    }
    json ta = t, tb = n;
    for (const char* key : {"labels", "sensors"}) {
      ta.erase(key);
      tb.erase(key);
    }
    other += ta != tb;
  }
  count(gone, "take that the new project does not have", "takes that the new project does not have");
  count(syncs, "sensor synchronisation", "sensor synchronisations");
  count(labels, "take's labels", "takes' labels");
  count(sensors, "sensor site or orientation", "sensor sites or orientations");
  count(other, "take's files, rate or metadata", "takes' files, rates or metadata");
  if (!old_project.graph.empty() && a.at("graph") != b.at("graph"))
    lost.push_back("the graph " + old_project.graph.filename().string());
  if (a.at("database") != b.at("database")) lost.push_back("the database settings (rate, points, weights)");
  if (a.at("search") != b.at("search")) lost.push_back("the search settings");
  if (a.at("evaluation") != b.at("evaluation")) lost.push_back("the evaluation setup");
  if (a.value("reviews", json::array()) != b.value("reviews", json::array())) lost.push_back("the transition reviews");
  return lost;
}

Project load_project(const std::filesystem::path& path) {
  const auto base = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  Project p = parse_file(path, [&](const std::string& text) {
    return project_from_json(text, path.string(), std::filesystem::absolute(base));
  });
  p.path = path;
  return p;
}

void save_project(Project& project, const std::filesystem::path& path) {
  const auto base = std::filesystem::absolute(path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
  write_file_atomic(path, project_to_json(project, base));
  project.path = path;
}

}  // namespace mg
