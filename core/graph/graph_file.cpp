#include "core/graph/graph_file.h"

#include <limits>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/json_file.h"
#include "core/base/limits.h"

namespace mg {

using nlohmann::json;
using ordered = nlohmann::ordered_json;

namespace {

// Integers as the file must hold them: JSON integers within range. (A float or a huge number
// read as int would be undefined behaviour; the fuzzer found format_version 4.4e19.)
int to_int(const json& v, const char* what) {
  if (!v.is_number_integer()) throw std::invalid_argument(std::string(what) + " must be an integer");
  if (v.is_number_unsigned() ? v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                             : (v.get<std::int64_t>() < std::numeric_limits<int>::min() ||
                                v.get<std::int64_t>() > std::numeric_limits<int>::max()))
    throw std::invalid_argument(std::string(what) + " is out of range");
  return static_cast<int>(v.get<std::int64_t>());
}
int int_at(const json& o, const char* key) { return to_int(o.at(key), key); }
int int_or(const json& o, const char* key, int fallback) { return o.contains(key) ? to_int(o.at(key), key) : fallback; }
// A real number of the file within [lo, hi] (which also refuses what is no number).
double real_at(const json& o, const char* key, double lo, double hi) {
  const json& v = o.at(key);
  if (!v.is_number()) throw std::invalid_argument(std::string(key) + " must be a number");
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi))
    throw std::invalid_argument(std::string(key) + " is " + v.dump() + ", expected " + json(lo).dump() + " to " +
                                json(hi).dump());
  return x;
}
std::vector<int> ints_at(const json& o, const char* key) {
  const json& a = o.at(key);
  if (!a.is_array()) throw std::invalid_argument(std::string(key) + " must be a list");
  std::vector<int> out;
  for (const json& v : a) out.push_back(to_int(v, key));
  return out;
}

ordered alignment_json(const Alignment& a) { return {{"theta", a.theta}, {"dx", a.dx}, {"dz", a.dz}}; }

// One element per line: readable, and a diff shows which node or edge changed.
void append_list(std::string& out, const char* key, const std::vector<ordered>& items, bool last) {
  out += "  \"";
  out += key;
  out += "\": [";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += i ? ",\n    " : "\n    ";
    out += items[i].dump();
  }
  out += items.empty() ? "]" : "\n  ]";
  out += last ? "\n" : ",\n";
}

}  // namespace

std::string graph_to_json(const MotionGraph& g) {
  ordered j;
  j["format"] = "motion-graph-studio.graph";
  j["format_version"] = kGraphFormatVersion;
  j["rate_hz"] = g.rate_hz;
  j["points"] = g.points;
  ordered takes = ordered::array();
  for (const auto& t : g.takes) takes.push_back({{"name", t.name}, {"first", t.first}, {"frames", t.frames}});
  j["takes"] = takes;
  const auto& p = g.params;
  j["params"] = {{"window", p.window},
                 {"threshold", p.threshold},
                 {"threshold_quantile", p.threshold_quantile},
                 {"trivial_gap_s", p.trivial_gap_s},
                 {"candidate_spacing", p.candidate_spacing},
                 {"prune_per_label", p.prune_per_label},
                 {"merge_radius", p.merge_radius},
                 {"merge_tolerance", p.merge_tolerance},
                 {"default_run_s", p.default_run_s},
                 {"default_tolerance_m", p.default_tolerance_m},
                 {"default_poses", p.default_poses}};
  j["threshold"] = g.threshold;
  std::vector<ordered> nodes;
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const auto& n = g.nodes[i];
    ordered o = {{"id", i}, {"take", n.take}, {"frame", n.frame}};
    if (n.ring >= 0) o["ring"] = n.ring;
    if (n.gateway) o["gateway"] = true;
    if (n.merged_frames.size() > 1) o["merged_frames"] = n.merged_frames;
    if (!n.alive()) o["removed"] = to_string(n.removed);
    if (n.merged_into >= 0) o["merged_into"] = n.merged_into;
    nodes.push_back(std::move(o));
  }
  std::vector<ordered> edges;
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    ordered o = {{"id", i}, {"kind", to_string(e.kind)}, {"from", e.from}, {"to", e.to}};
    if (e.kind == EdgeKind::clip) {
      o["first"] = e.first;
      o["last"] = e.last;
      o["labels"] = e.labels;
    } else if (e.kind == EdgeKind::transition) {
      o["source"] = e.source;
      o["target"] = e.target;
      o["blend"] = e.blend;
      o["distance"] = e.distance;
      o["alignment"] = alignment_json(e.alignment);
    }
    if (e.ring) o["ring"] = true;
    if (!e.alive()) o["removed"] = to_string(e.removed);
    edges.push_back(std::move(o));
  }
  std::vector<ordered> rings;
  for (const auto& r : g.rings)
    rings.push_back({{"pose", r.pose},
                     {"first", r.first},
                     {"length", r.length},
                     {"worst_distance", r.worst_distance},
                     {"nodes", r.nodes}});
  // The header as indented JSON, then the three lists one element per line.
  std::string out = j.dump(2);
  out.pop_back();  // the closing brace
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  out += ",\n";
  append_list(out, "nodes", nodes, false);
  append_list(out, "edges", edges, false);
  append_list(out, "rings", rings, true);
  return out + "}\n";
}

MotionGraph graph_from_json(const std::string& text, const std::string& file) {
  const json j = parse_json_file(text, file);
  MotionGraph g;
  std::string where = "header";
  try {
    if (!j.is_object() || j.value("format", std::string()) != "motion-graph-studio.graph")
      throw std::invalid_argument("not a Motion Graph Studio graph (format is not motion-graph-studio.graph)");
    const int version = int_at(j, "format_version");
    if (version < 1 || version > kGraphFormatVersion)
      throw std::invalid_argument("format_version " + std::to_string(version) + " (this build reads 1 to " +
                                  std::to_string(kGraphFormatVersion) + ")");
    g.rate_hz = j.at("rate_hz").get<double>();
    if (!(g.rate_hz > 0 && g.rate_hz <= 1000)) throw std::invalid_argument("rate_hz must lie in (0, 1000]");
    g.points = j.at("points").get<std::vector<std::string>>();
    int frames = 0;
    for (const json& t : j.at("takes")) {
      GraphTake gt{t.at("name").get<std::string>(), int_at(t, "first"), int_at(t, "frames")};
      if (gt.first != frames || gt.frames < 1)
        throw std::invalid_argument("take '" + gt.name + "' does not follow the previous one");
      if (gt.frames > kMaxGraphFrames - frames) throw std::invalid_argument("the takes hold too many frames");
      frames += gt.frames;
      g.takes.push_back(std::move(gt));
    }
    where = "params";
    const json& p = j.at("params");
    g.params.window = int_at(p, "window");
    if (g.params.window < 1 || g.params.window > 1000) throw std::invalid_argument("window out of range");
    constexpr double big = 1e30;  // distances have no natural bound; anything finite below this
    g.params.threshold = real_at(p, "threshold", -big, big);
    g.params.threshold_quantile = real_at(p, "threshold_quantile", 0, 1);
    g.params.trivial_gap_s = real_at(p, "trivial_gap_s", 0, 3600);
    g.params.candidate_spacing = int_at(p, "candidate_spacing");
    g.params.prune_per_label = p.at("prune_per_label").get<bool>();
    g.params.merge_radius = int_at(p, "merge_radius");
    g.params.merge_tolerance = real_at(p, "merge_tolerance", -big, big);
    g.params.default_run_s = real_at(p, "default_run_s", 0, 3600);
    g.params.default_tolerance_m = real_at(p, "default_tolerance_m", 0, 100);
    g.params.default_poses = ints_at(p, "default_poses");
    for (int f : g.params.default_poses)
      if (f < 0 || f >= frames) throw std::invalid_argument("default pose " + std::to_string(f) + " outside the takes");
    where = "header";
    g.threshold = real_at(j, "threshold", 0, big);
    const json& nodes = j.at("nodes");
    const json& edges = j.at("edges");
    const auto n_nodes = static_cast<int>(nodes.size());
    auto check_frame = [&](int f, const char* what) {
      if (f < 0 || f > frames)
        throw std::invalid_argument(std::string(what) + " " + std::to_string(f) + " outside the takes");
    };
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      where = "node " + std::to_string(i);
      const json& o = nodes[i];
      if (int_at(o, "id") != static_cast<int>(i)) throw std::invalid_argument("id is not its position in the list");
      GraphNode n;
      n.take = int_at(o, "take");
      if (n.take < 0 || n.take >= static_cast<int>(g.takes.size()))
        throw std::invalid_argument("take index out of range");
      n.frame = int_at(o, "frame");
      const auto& t = g.takes[ix(n.take)];
      if (n.frame < t.first || n.frame > t.first + t.frames) throw std::invalid_argument("frame outside its take");
      n.ring = int_or(o, "ring", -1);
      n.gateway = o.value("gateway", false);
      n.merged_frames = o.contains("merged_frames") ? ints_at(o, "merged_frames") : std::vector<int>{n.frame};
      for (int f : n.merged_frames) check_frame(f, "merged frame");
      n.removed = removal_from_string(o.value("removed", std::string()));
      n.merged_into = int_or(o, "merged_into", -1);
      if (n.merged_into < -1 || n.merged_into >= n_nodes) throw std::invalid_argument("merged_into out of range");
      g.nodes.push_back(std::move(n));
    }
    for (std::size_t i = 0; i < edges.size(); ++i) {
      where = "edge " + std::to_string(i);
      const json& o = edges[i];
      if (int_at(o, "id") != static_cast<int>(i)) throw std::invalid_argument("id is not its position in the list");
      GraphEdge e;
      e.kind = edge_kind_from_string(o.at("kind").get<std::string>());
      e.from = int_at(o, "from");
      e.to = int_at(o, "to");
      if (e.from < 0 || e.from >= n_nodes || e.to < 0 || e.to >= n_nodes)
        throw std::invalid_argument("node id out of range");
      if (e.kind == EdgeKind::clip) {
        e.first = int_at(o, "first");
        e.last = int_at(o, "last");
        check_frame(e.first, "first");
        check_frame(e.last, "last");
        if (e.last <= e.first) throw std::invalid_argument("clip is empty");
        e.labels = o.at("labels").get<std::vector<std::string>>();
      } else if (e.kind == EdgeKind::transition) {
        e.source = int_at(o, "source");
        e.target = int_at(o, "target");
        e.blend = int_at(o, "blend");
        if (e.blend < 1 || e.blend > 1000) throw std::invalid_argument("blend out of range");
        check_frame(e.source, "source");
        check_frame(e.target, "target");
        if (e.target > frames - e.blend) throw std::invalid_argument("target window runs past the takes");
        e.distance = real_at(o, "distance", 0, big);
        const json& a = o.at("alignment");
        e.alignment = {real_at(a, "theta", -10, 10), real_at(a, "dx", -big, big), real_at(a, "dz", -big, big),
                       e.distance};
      }
      e.ring = o.value("ring", false);
      e.removed = removal_from_string(o.value("removed", std::string()));
      g.edges.push_back(std::move(e));
    }
    // What the searches rely on: each ring a run of frames inside the takes with its nodes,
    // each of them marked as its own; each node's ring one that exists.
    where = "rings";
    const json& rings = j.at("rings");
    if (!rings.is_array()) throw std::invalid_argument("must be a list");
    for (std::size_t r = 0; r < rings.size(); ++r) {
      where = "ring " + std::to_string(r);
      const json& o = rings[r];
      DefaultRing ring{int_at(o, "pose"), int_at(o, "first"), int_at(o, "length"), real_at(o, "worst_distance", 0, big),
                       ints_at(o, "nodes")};
      check_frame(ring.pose, "pose");
      if (ring.length < 1 || ring.first < 0 || ring.first > frames - ring.length)
        throw std::invalid_argument("its frames (first " + std::to_string(ring.first) + ", length " +
                                    std::to_string(ring.length) + ") do not lie inside the takes");
      if (ring.nodes.empty()) throw std::invalid_argument("has no nodes");
      for (int v : ring.nodes) {
        if (v < 0 || v >= n_nodes) throw std::invalid_argument("ring node out of range");
        if (g.nodes[ix(v)].ring != static_cast<int>(r))
          throw std::invalid_argument("node " + std::to_string(v) + " is not marked as one of its nodes");
      }
      g.rings.push_back(std::move(ring));
    }
    for (std::size_t i = 0; i < g.nodes.size(); ++i) {
      where = "node " + std::to_string(i);
      const GraphNode& n = g.nodes[i];
      if (n.ring < -2 || n.ring >= static_cast<int>(g.rings.size()))
        throw std::invalid_argument("ring " + std::to_string(n.ring) + " does not exist");
      if (n.removed == Removal::merged && (n.merged_into < 0 || n.merged_into == static_cast<int>(i)))
        throw std::invalid_argument("merged into no other node");
    }
  } catch (const ParseError&) {
    throw;
  } catch (const std::exception& e) {
    throw ParseError(file, {}, where + ": " + e.what());
  }
  return g;
}

MotionGraph load_graph(const std::filesystem::path& path) {
  return parse_file(path, [&](const std::string& text) { return graph_from_json(text, path.string()); });
}

void save_graph(const MotionGraph& g, const std::filesystem::path& path) { write_file_atomic(path, graph_to_json(g)); }

}  // namespace mg
