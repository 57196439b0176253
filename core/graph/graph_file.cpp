#include "core/graph/graph_file.h"

#include <algorithm>
#include <limits>
#include <map>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/json_file.h"
#include "core/base/limits.h"
#include "core/graph/packed_column.h"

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
// A count or a size: a JSON integer at or above 0 (a float such as 3e82 read as one would be
// undefined behaviour; the fuzzer found it in a column's rows).
std::uint64_t count_at(const json& o, const char* key) {
  const json& v = o.at(key);
  if (!v.is_number_integer() || (!v.is_number_unsigned() && v.get<std::int64_t>() < 0))
    throw std::invalid_argument(std::string(key) + " must be a whole number at or above 0");
  return v.get<std::uint64_t>();
}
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

// What both versions write before the elements: the format, the rate, points, takes, the
// parameters and the threshold.
ordered header_json(const MotionGraph& g, int version) {
  ordered j;
  j["format"] = "motion-graph-studio.graph";
  j["format_version"] = version;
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
  if (p.approximate) {  // written only then: exact graphs keep the bytes they always had
    j["params"]["candidate_search"] = "approximate";
    j["params"]["approximate_neighbours"] = p.approximate_neighbours;
  }
  j["threshold"] = g.threshold;
  return j;
}

ordered ring_json(const DefaultRing& r) {
  return {{"pose", r.pose},
          {"first", r.first},
          {"length", r.length},
          {"worst_distance", r.worst_distance},
          {"nodes", r.nodes}};
}

}  // namespace

std::string graph_to_json(const MotionGraph& g) {
  const ordered j = header_json(g, 1);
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
  for (const auto& r : g.rings) rings.push_back(ring_json(r));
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

namespace {

constexpr double kBig = 1e30;  // distances have no natural bound; anything finite below this

// The header both versions share. Returns the frames the takes hold. `where` follows the part
// being read, for the error message.
int read_header(const json& j, MotionGraph& g, std::string& where) {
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
  g.params.threshold = real_at(p, "threshold", -kBig, kBig);
  g.params.threshold_quantile = real_at(p, "threshold_quantile", 0, 1);
  g.params.trivial_gap_s = real_at(p, "trivial_gap_s", 0, 3600);
  g.params.candidate_spacing = int_at(p, "candidate_spacing");
  g.params.prune_per_label = p.at("prune_per_label").get<bool>();
  g.params.merge_radius = int_at(p, "merge_radius");
  g.params.merge_tolerance = real_at(p, "merge_tolerance", -kBig, kBig);
  g.params.default_run_s = real_at(p, "default_run_s", 0, 3600);
  g.params.default_tolerance_m = real_at(p, "default_tolerance_m", 0, 100);
  g.params.default_poses = ints_at(p, "default_poses");
  if (p.contains("candidate_search")) {
    const json& search = p.at("candidate_search");
    if (!search.is_string() || (search != "exact" && search != "approximate"))
      throw std::invalid_argument("candidate_search must be \"exact\" or \"approximate\"");
    g.params.approximate = search == "approximate";
    g.params.approximate_neighbours = int_at(p, "approximate_neighbours");
    if (g.params.approximate_neighbours < 1 || g.params.approximate_neighbours > 4096)
      throw std::invalid_argument("approximate_neighbours out of range");
  }
  for (int f : g.params.default_poses)
    if (f < 0 || f >= frames) throw std::invalid_argument("default pose " + std::to_string(f) + " outside the takes");
  where = "header";
  g.threshold = real_at(j, "threshold", 0, kBig);
  return frames;
}

void check_frame(int f, int frames, const char* what) {
  if (f < 0 || f > frames)
    throw std::invalid_argument(std::string(what) + " " + std::to_string(f) + " outside the takes");
}

// What a node must be, whichever version held it.
void check_node(const MotionGraph& g, const GraphNode& n, int frames, int n_nodes) {
  if (n.take < 0 || n.take >= static_cast<int>(g.takes.size())) throw std::invalid_argument("take index out of range");
  const auto& t = g.takes[ix(n.take)];
  if (n.frame < t.first || n.frame > t.first + t.frames) throw std::invalid_argument("frame outside its take");
  for (int f : n.merged_frames) check_frame(f, frames, "merged frame");
  if (n.merged_into < -1 || n.merged_into >= n_nodes) throw std::invalid_argument("merged_into out of range");
}

// What an edge must be, whichever version held it.
void check_edge(const GraphEdge& e, int frames, int n_nodes) {
  if (e.from < 0 || e.from >= n_nodes || e.to < 0 || e.to >= n_nodes)
    throw std::invalid_argument("node id out of range");
  if (e.kind == EdgeKind::clip) {
    check_frame(e.first, frames, "first");
    check_frame(e.last, frames, "last");
    if (e.last <= e.first) throw std::invalid_argument("clip is empty");
  } else if (e.kind == EdgeKind::transition) {
    if (e.blend < 1 || e.blend > 1000) throw std::invalid_argument("blend out of range");
    check_frame(e.source, frames, "source");
    check_frame(e.target, frames, "target");
    if (e.target > frames - e.blend) throw std::invalid_argument("target window runs past the takes");
    if (!(e.distance >= 0 && e.distance <= kBig)) throw std::invalid_argument("distance out of range");
    const Alignment& a = e.alignment;
    if (!(a.theta >= -10 && a.theta <= 10) || !(a.dx >= -kBig && a.dx <= kBig) || !(a.dz >= -kBig && a.dz <= kBig))
      throw std::invalid_argument("alignment out of range");
  }
}

// The rings (a JSON list in both versions), then what the searches rely on: each ring a run of
// frames inside the takes with its nodes, each of them marked as its own; each node's ring one
// that exists.
void read_rings(const json& rings, MotionGraph& g, int frames, std::string& where) {
  const auto n_nodes = static_cast<int>(g.nodes.size());
  where = "rings";
  if (!rings.is_array()) throw std::invalid_argument("must be a list");
  for (std::size_t r = 0; r < rings.size(); ++r) {
    where = "ring " + std::to_string(r);
    const json& o = rings[r];
    DefaultRing ring{int_at(o, "pose"), int_at(o, "first"), int_at(o, "length"), real_at(o, "worst_distance", 0, kBig),
                     ints_at(o, "nodes")};
    check_frame(ring.pose, frames, "pose");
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
}

// The format and version a header names (1 to kGraphFormatVersion).
int format_version_of(const json& j) {
  if (!j.is_object() || j.value("format", std::string()) != "motion-graph-studio.graph")
    throw std::invalid_argument("not a Motion Graph Studio graph (format is not motion-graph-studio.graph)");
  const int version = int_at(j, "format_version");
  if (version < 1 || version > kGraphFormatVersion)
    throw std::invalid_argument("format_version " + std::to_string(version) + " (this build reads 1 to " +
                                std::to_string(kGraphFormatVersion) + ")");
  return version;
}

// Version 1: every element a JSON object.
MotionGraph read_version_1(const json& j, const std::string& file) {
  MotionGraph g;
  std::string where = "header";
  try {
    const int version = format_version_of(j);
    if (version != 1)
      throw std::invalid_argument("format_version " + std::to_string(version) +
                                  " keeps its nodes and edges in columns after the header, and this file has none");
    const int frames = read_header(j, g, where);
    const json& nodes = j.at("nodes");
    const json& edges = j.at("edges");
    const auto n_nodes = static_cast<int>(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      where = "node " + std::to_string(i);
      const json& o = nodes[i];
      if (int_at(o, "id") != static_cast<int>(i)) throw std::invalid_argument("id is not its position in the list");
      GraphNode n;
      n.take = int_at(o, "take");
      n.frame = int_at(o, "frame");
      n.ring = int_or(o, "ring", -1);
      n.gateway = o.value("gateway", false);
      n.merged_frames = o.contains("merged_frames") ? ints_at(o, "merged_frames") : std::vector<int>{n.frame};
      n.removed = removal_from_string(o.value("removed", std::string()));
      n.merged_into = int_or(o, "merged_into", -1);
      check_node(g, n, frames, n_nodes);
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
      if (e.kind == EdgeKind::clip) {
        e.first = int_at(o, "first");
        e.last = int_at(o, "last");
        e.labels = o.at("labels").get<std::vector<std::string>>();
      } else if (e.kind == EdgeKind::transition) {
        e.source = int_at(o, "source");
        e.target = int_at(o, "target");
        e.blend = int_at(o, "blend");
        e.distance = real_at(o, "distance", 0, kBig);
        const json& a = o.at("alignment");
        e.alignment = {real_at(a, "theta", -10, 10), real_at(a, "dx", -kBig, kBig), real_at(a, "dz", -kBig, kBig),
                       e.distance};
      }
      e.ring = o.value("ring", false);
      e.removed = removal_from_string(o.value("removed", std::string()));
      check_edge(e, frames, n_nodes);
      g.edges.push_back(std::move(e));
    }
    read_rings(j.at("rings"), g, frames, where);
  } catch (const ParseError&) {
    throw;
  } catch (const std::exception& e) {
    throw ParseError(file, {}, where + ": " + e.what());
  }
  return g;
}

// ---- Version 2: the header as JSON, a NUL byte, then the elements as packed columns.

constexpr EdgeKind kKinds[] = {EdgeKind::clip, EdgeKind::transition, EdgeKind::self_loop};
constexpr Removal kReasons[] = {Removal::none,        Removal::above_threshold, Removal::dead_end,
                                Removal::outside_scc, Removal::merged,          Removal::user,
                                Removal::replaced,    Removal::rejected};

template <typename T, std::size_t N>
std::uint8_t code_of(const T (&table)[N], T value) {
  for (std::size_t i = 0; i < N; ++i)
    if (table[i] == value) return static_cast<std::uint8_t>(i);
  throw std::logic_error("no code");
}

// The columns in file order: name, and the count of rows each holds (named for the message).
struct ColumnsOut {
  std::vector<std::pair<std::string, std::string>> packed;  // name, bytes
  std::vector<std::size_t> rows;
  template <typename T>
  void add(const char* name, const std::vector<T>& values) {
    packed.emplace_back(name, pack_column(values));
    rows.push_back(values.size());
  }
};

// The frame a transition's window starts are predicted from (the cut of its node; the target
// window ends at its node): the file stores the difference, nearly always 0.
int predicted_source(const MotionGraph& g, const GraphEdge& e) { return g.node(e.from).frame; }
int predicted_target(const MotionGraph& g, const GraphEdge& e) { return g.node(e.to).frame - g.params.window; }

}  // namespace

std::string serialise_graph(const MotionGraph& g) {
  ordered j = header_json(g, 2);
  ordered kinds = ordered::array(), reasons = ordered::array();
  for (EdgeKind k : kKinds) kinds.push_back(to_string(k));
  for (Removal r : kReasons) reasons.push_back(to_string(r));
  std::vector<std::string> labels;
  std::map<std::string, int> label_id;
  for (const auto& e : g.edges)
    for (const auto& l : e.labels)
      if (label_id.emplace(l, static_cast<int>(labels.size())).second) labels.push_back(l);
  j["kinds"] = kinds;
  j["reasons"] = reasons;
  j["labels"] = labels;
  j["nodes"] = g.nodes.size();
  j["edges"] = g.edges.size();
  std::map<std::string, int> gone_nodes, gone_edges;
  for (const auto& n : g.nodes)
    if (!n.alive()) ++gone_nodes[to_string(n.removed)];
  for (const auto& e : g.edges)
    if (!e.alive()) ++gone_edges[to_string(e.removed)];
  j["removed"] = {{"nodes", gone_nodes}, {"edges", gone_edges}};
  ordered rings = ordered::array();
  for (const auto& r : g.rings) rings.push_back(ring_json(r));
  j["rings"] = rings;

  ColumnsOut c;
  {
    std::vector<std::int32_t> take, frame, ring, into, count, merged;
    std::vector<std::uint8_t> gateway, removed;
    for (const auto& n : g.nodes) {
      take.push_back(n.take);
      frame.push_back(n.frame);
      ring.push_back(n.ring);
      gateway.push_back(n.gateway ? 1 : 0);
      removed.push_back(code_of(kReasons, n.removed));
      into.push_back(n.merged_into);
      // As in version 1: a node's own cut alone is implied.
      count.push_back(n.merged_frames.size() > 1 ? static_cast<std::int32_t>(n.merged_frames.size()) : 0);
      if (n.merged_frames.size() > 1) merged.insert(merged.end(), n.merged_frames.begin(), n.merged_frames.end());
    }
    c.add("node.take", take);
    c.add("node.frame", frame);
    c.add("node.ring", ring);
    c.add("node.gateway", gateway);
    c.add("node.removed", removed);
    c.add("node.merged_into", into);
    c.add("node.merged_count", count);
    c.add("node.merged_frames", merged);
  }
  {
    std::vector<std::uint8_t> kind, ring, removed;
    std::vector<std::int32_t> from, to, first, length, label_count, label, source, target, blend;
    std::vector<double> distance, theta, dx, dz;
    for (const auto& e : g.edges) {
      kind.push_back(code_of(kKinds, e.kind));
      from.push_back(e.from);
      to.push_back(e.to);
      ring.push_back(e.ring ? 1 : 0);
      removed.push_back(code_of(kReasons, e.removed));
      if (e.kind == EdgeKind::clip) {
        first.push_back(e.first);
        length.push_back(e.last - e.first);
        label_count.push_back(static_cast<std::int32_t>(e.labels.size()));
        for (const auto& l : e.labels) label.push_back(label_id.at(l));
      } else if (e.kind == EdgeKind::transition) {
        source.push_back(e.source - predicted_source(g, e));
        target.push_back(e.target - predicted_target(g, e));
        blend.push_back(e.blend);
        distance.push_back(e.distance);
        theta.push_back(e.alignment.theta);
        dx.push_back(e.alignment.dx);
        dz.push_back(e.alignment.dz);
      }
    }
    c.add("edge.kind", kind);
    c.add("edge.from", from);
    c.add("edge.to", to);
    c.add("edge.ring", ring);
    c.add("edge.removed", removed);
    c.add("clip.first", first);
    c.add("clip.length", length);
    c.add("clip.label_count", label_count);
    c.add("clip.labels", label);
    c.add("transition.source", source);
    c.add("transition.target", target);
    c.add("transition.blend", blend);
    c.add("transition.distance", distance);
    c.add("transition.theta", theta);
    c.add("transition.dx", dx);
    c.add("transition.dz", dz);
  }
  ordered columns = ordered::array();
  std::string payload;
  for (std::size_t i = 0; i < c.packed.size(); ++i) {
    columns.push_back({{"name", c.packed[i].first}, {"rows", c.rows[i]}, {"bytes", c.packed[i].second.size()}});
    payload += c.packed[i].second;
  }
  j["columns"] = columns;
  std::string out = j.dump(2);
  out += '\n';
  out += '\0';
  return out + payload;
}

namespace {

// The packed columns of a version-2 file, by name, checked against the payload.
class ColumnsIn {
 public:
  ColumnsIn(const json& list, std::string_view payload) {
    if (!list.is_array()) throw std::invalid_argument("columns must be a list");
    std::size_t at = 0;
    for (const json& c : list) {
      const std::string name = c.at("name").get<std::string>();
      const auto rows = count_at(c, "rows");
      const auto bytes = count_at(c, "bytes");
      if (bytes > payload.size() - at) throw std::invalid_argument("column " + name + " runs past the end of the file");
      if (!columns_.emplace(name, Column{payload.substr(at, bytes), rows}).second)
        throw std::invalid_argument("column " + name + " appears twice");
      at += bytes;
      declared_ += rows;
    }
    if (at != payload.size()) throw std::invalid_argument("the file goes on after its last column");
  }
  /// Rows all columns claim together.
  std::uint64_t declared_rows() const { return declared_; }
  std::vector<std::uint8_t> u8(const char* name, std::size_t rows) const { return get(name, rows, unpack_u8); }
  std::vector<std::int32_t> i32(const char* name, std::size_t rows) const { return get(name, rows, unpack_i32); }
  std::vector<double> f64(const char* name, std::size_t rows) const { return get(name, rows, unpack_f64); }

 private:
  struct Column {
    std::string_view bytes;
    std::uint64_t rows;
  };
  template <typename Unpack>
  auto get(const char* name, std::size_t rows, Unpack unpack) const -> decltype(unpack(std::string_view(), rows)) {
    const auto it = columns_.find(name);
    if (it == columns_.end()) throw std::invalid_argument(std::string("column ") + name + " is missing");
    if (it->second.rows != rows)
      throw std::invalid_argument(std::string("column ") + name + " has " + std::to_string(it->second.rows) +
                                  " rows where " + std::to_string(rows) + " belong");
    try {
      return unpack(it->second.bytes, rows);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("column ") + name + " " + e.what());
    }
  }
  std::map<std::string, Column, std::less<>> columns_;
  std::uint64_t declared_ = 0;
};

// What the codes of a column name, read from the header's legend.
template <typename T, typename FromName>
std::vector<T> legend(const json& j, const char* key, FromName from_name) {
  std::vector<T> out;
  for (const json& name : j.at(key)) out.push_back(from_name(name.get<std::string>()));
  return out;
}
template <typename T>
T decode(const std::vector<T>& legend, std::uint8_t code, const char* what) {
  if (code >= legend.size())
    throw std::invalid_argument(std::string(what) + " code " + std::to_string(code) + " unknown");
  return legend[code];
}

std::size_t sum_of_counts(const std::vector<std::int32_t>& counts, const char* what, std::size_t most) {
  std::size_t total = 0;
  for (std::int32_t n : counts) {
    if (n < 0) throw std::invalid_argument(std::string(what) + " below 0");
    total += static_cast<std::size_t>(n);
    if (total > most) throw std::invalid_argument(std::string(what) + " add up to more than the file holds");
  }
  return total;
}

MotionGraph read_version_2(const json& j, std::string_view payload, const std::string& file, std::size_t file_bytes) {
  MotionGraph g;
  std::string where = "header";
  try {
    const int version = format_version_of(j);
    if (version != 2) throw std::invalid_argument("format_version " + std::to_string(version) + " has no columns");
    const int frames = read_header(j, g, where);
    const auto kinds = legend<EdgeKind>(j, "kinds", edge_kind_from_string);
    const auto reasons = legend<Removal>(j, "reasons", removal_from_string);
    const auto labels = j.at("labels").get<std::vector<std::string>>();
    const auto n_nodes64 = count_at(j, "nodes"), n_edges64 = count_at(j, "edges");
    where = "columns";
    const ColumnsIn columns(j.at("columns"), payload);
    // A small file must not make the reader allocate gigabytes: what the header claims, in
    // memory, may be at most 64 times the file plus 64 MB (the 66,728-frame graph takes about 4.5 times).
    const double budget = 64.0 * static_cast<double>(file_bytes) + 64e6;
    const double claimed = static_cast<double>(n_nodes64) * sizeof(GraphNode) +
                           static_cast<double>(n_edges64) * sizeof(GraphEdge) +
                           8.0 * static_cast<double>(columns.declared_rows());
    if (claimed > budget || n_nodes64 > static_cast<std::uint64_t>(std::numeric_limits<int>::max()) ||
        n_edges64 > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
      throw std::invalid_argument(
          fmt::format("the header claims {} nodes and {} edges, more than a file of {} bytes holds", n_nodes64,
                      n_edges64, file_bytes));
    const auto N = static_cast<std::size_t>(n_nodes64), E = static_cast<std::size_t>(n_edges64);
    const auto n_nodes = static_cast<int>(N);
    const std::size_t most = static_cast<std::size_t>(budget / 8);

    const auto take = columns.i32("node.take", N), frame = columns.i32("node.frame", N),
               ring = columns.i32("node.ring", N), into = columns.i32("node.merged_into", N),
               count = columns.i32("node.merged_count", N);
    const auto gateway = columns.u8("node.gateway", N), node_removed = columns.u8("node.removed", N);
    const auto merged = columns.i32("node.merged_frames", sum_of_counts(count, "merged counts", most));
    g.nodes.resize(N);
    for (std::size_t i = 0, m = 0; i < N; ++i) {
      where = "node " + std::to_string(i);
      GraphNode& n = g.nodes[i];
      n.take = take[i];
      n.frame = frame[i];
      n.ring = ring[i];
      n.gateway = gateway[i] != 0;
      n.removed = decode(reasons, node_removed[i], "removal");
      n.merged_into = into[i];
      if (count[i] == 1) throw std::invalid_argument("a merged count of 1 (a node's own cut alone is implied)");
      if (count[i] > 1) {
        n.merged_frames.assign(merged.begin() + static_cast<std::ptrdiff_t>(m),
                               merged.begin() + static_cast<std::ptrdiff_t>(m) + count[i]);
        m += static_cast<std::size_t>(count[i]);
      } else {
        n.merged_frames = {n.frame};
      }
      check_node(g, n, frames, n_nodes);
    }

    where = "columns";
    const auto kind = columns.u8("edge.kind", E), edge_ring = columns.u8("edge.ring", E),
               edge_removed = columns.u8("edge.removed", E);
    const auto from = columns.i32("edge.from", E), to = columns.i32("edge.to", E);
    std::size_t C = 0, T = 0;
    g.edges.resize(E);
    for (std::size_t i = 0; i < E; ++i) {
      where = "edge " + std::to_string(i);
      GraphEdge& e = g.edges[i];
      e.kind = decode(kinds, kind[i], "kind");
      e.from = from[i];
      e.to = to[i];
      if (e.from < 0 || e.from >= n_nodes || e.to < 0 || e.to >= n_nodes)
        throw std::invalid_argument("node id out of range");
      e.ring = edge_ring[i] != 0;
      e.removed = decode(reasons, edge_removed[i], "removal");
      C += e.kind == EdgeKind::clip;
      T += e.kind == EdgeKind::transition;
    }
    where = "columns";
    const auto first = columns.i32("clip.first", C), length = columns.i32("clip.length", C),
               label_count = columns.i32("clip.label_count", C);
    const auto label = columns.i32("clip.labels", sum_of_counts(label_count, "label counts", most));
    const auto source = columns.i32("transition.source", T), target = columns.i32("transition.target", T),
               blend = columns.i32("transition.blend", T);
    const auto distance = columns.f64("transition.distance", T), theta = columns.f64("transition.theta", T),
               dx = columns.f64("transition.dx", T), dz = columns.f64("transition.dz", T);
    for (std::size_t i = 0, c = 0, t = 0, l = 0; i < E; ++i) {
      where = "edge " + std::to_string(i);
      GraphEdge& e = g.edges[i];
      if (e.kind == EdgeKind::clip) {
        e.first = first[c];
        e.last = static_cast<int>(std::clamp<std::int64_t>(std::int64_t{first[c]} + length[c], -1, frames + 1));
        for (int k = 0; k < label_count[c]; ++k, ++l) {
          if (label[l] < 0 || static_cast<std::size_t>(label[l]) >= labels.size())
            throw std::invalid_argument("label " + std::to_string(label[l]) + " is not in the header's labels");
          e.labels.push_back(labels[ix(label[l])]);
        }
        ++c;
      } else if (e.kind == EdgeKind::transition) {
        e.source = static_cast<int>(
            std::clamp<std::int64_t>(std::int64_t{predicted_source(g, e)} + source[t], -1, frames + 1));
        e.target = static_cast<int>(
            std::clamp<std::int64_t>(std::int64_t{predicted_target(g, e)} + target[t], -1, frames + 1));
        e.blend = blend[t];
        e.distance = distance[t];
        e.alignment = {theta[t], dx[t], dz[t], e.distance};
        ++t;
      }
      check_edge(e, frames, n_nodes);
    }
    read_rings(j.at("rings"), g, frames, where);
    where = "header";
    std::map<std::string, int> gone_nodes, gone_edges;
    for (const auto& n : g.nodes)
      if (!n.alive()) ++gone_nodes[to_string(n.removed)];
    for (const auto& e : g.edges)
      if (!e.alive()) ++gone_edges[to_string(e.removed)];
    if (json(gone_nodes) != j.at("removed").at("nodes") || json(gone_edges) != j.at("removed").at("edges"))
      throw std::invalid_argument("the removed counts do not match the nodes and edges");
  } catch (const ParseError&) {
    throw;
  } catch (const std::exception& e) {
    throw ParseError(file, {}, where + ": " + e.what());
  }
  return g;
}

}  // namespace

MotionGraph graph_from_json(const std::string& text, const std::string& file) {
  return read_version_1(parse_json_file(text, file), file);
}

MotionGraph parse_graph(std::string_view bytes, const std::string& file) {
  const std::size_t nul = bytes.find('\0');
  if (nul == std::string_view::npos) return read_version_1(parse_json_file(bytes, file), file);
  return read_version_2(parse_json_file(bytes.substr(0, nul), file), bytes.substr(nul + 1), file, bytes.size());
}

MotionGraph load_graph(const std::filesystem::path& path) {
  return parse_file(path, [&](const std::string& bytes) { return parse_graph(bytes, path.string()); });
}

void save_graph(const MotionGraph& g, const std::filesystem::path& path) {
  write_file_atomic(path, serialise_graph(g));
}

}  // namespace mg
