#include "core/runtime/local_search.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>

#include "core/base/error.h"
#include "core/runtime/match_search.h"
#include "core/runtime/online_search.h"

namespace mg {

namespace {

double number(const std::string& key, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != 0 || errno != 0 || !std::isfinite(v)) throw InvalidArgument("setting " + key + ": '" + text + "' is not a number");
  return v;
}

int whole(const std::string& key, const std::string& text) {
  const double v = number(key, text);
  if (v != std::floor(v) || v < -1e9 || v > 1e9) throw InvalidArgument("setting " + key + ": '" + text + "' is not a whole number");
  return static_cast<int>(v);
}

bool flag(const std::string& key, const std::string& text) {
  if (text == "1" || text == "true" || text == "on") return true;
  if (text == "0" || text == "false" || text == "off") return false;
  throw InvalidArgument("setting " + key + ": '" + text + "' is not true or false");
}

/// "a,b,,c" -> {"a", "b", "", "c"}; "" -> {""}.
std::vector<std::string> comma_items(const std::string& text) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= text.size()) {
    const std::size_t b = std::min(text.find(',', a), text.size());
    out.push_back(text.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

template <typename P>
using Setters = std::map<std::string, std::function<void(P&, const std::string&, const std::string&)>>;

const Setters<MatchParams>& match_setters() {
  static const Setters<MatchParams> s{
      {"window_s", [](MatchParams& p, const std::string& k, const std::string& v) { p.window_s = number(k, v); }},
      {"horizon_s", [](MatchParams& p, const std::string& k, const std::string& v) { p.horizon_s = number(k, v); }},
      {"threshold", [](MatchParams& p, const std::string& k, const std::string& v) { p.threshold = number(k, v); }},
      {"margin", [](MatchParams& p, const std::string& k, const std::string& v) { p.margin = number(k, v); }},
      {"stability", [](MatchParams& p, const std::string& k, const std::string& v) { p.stability = number(k, v); }},
      {"phase_s", [](MatchParams& p, const std::string& k, const std::string& v) { p.phase_s = number(k, v); }},
      {"start_within_s", [](MatchParams& p, const std::string& k, const std::string& v) { p.start_within_s = number(k, v); }},
      {"start_after_s", [](MatchParams& p, const std::string& k, const std::string& v) { p.start_after_s = number(k, v); }},
      {"fit", [](MatchParams& p, const std::string& k, const std::string& v) { p.fit = number(k, v); }},
      {"hold", [](MatchParams& p, const std::string& k, const std::string& v) { p.hold = whole(k, v); }},
      {"evidence", [](MatchParams& p, const std::string& k, const std::string& v) { p.evidence = number(k, v); }},
      {"hold_min", [](MatchParams& p, const std::string& k, const std::string& v) { p.hold_min = whole(k, v); }},
      {"interrupt", [](MatchParams& p, const std::string& k, const std::string& v) { p.interrupt = flag(k, v); }},
      {"hold_interrupt", [](MatchParams& p, const std::string& k, const std::string& v) { p.hold_interrupt = whole(k, v); }},
      {"track_window_s", [](MatchParams& p, const std::string& k, const std::string& v) { p.track_window_s = number(k, v); }},
      {"still_g", [](MatchParams& p, const std::string& k, const std::string& v) { p.still_g = number(k, v); }},
      {"onset_g", [](MatchParams& p, const std::string& k, const std::string& v) { p.onset_g = number(k, v); }},
      {"still_s", [](MatchParams& p, const std::string& k, const std::string& v) { p.still_s = number(k, v); }},
      {"align_gravity", [](MatchParams& p, const std::string& k, const std::string& v) { p.align_gravity = flag(k, v); }},
      {"tempi", [](MatchParams& p, const std::string& k, const std::string& v) {
         p.tempi.clear();
         for (const auto& item : comma_items(v)) p.tempi.push_back(number(k, item));
       }},
      {"fillers", [](MatchParams& p, const std::string&, const std::string& v) {
         p.fillers.clear();
         for (auto& item : comma_items(v))
           if (!item.empty()) p.fillers.push_back(std::move(item));
       }},
      {"gyro_weight", [](MatchParams& p, const std::string& k, const std::string& v) { p.gyro_weight = number(k, v); }},
  };
  return s;
}

const Setters<SearchParams>& paper_setters() {
  static const Setters<SearchParams> s{
      {"csw", [](SearchParams& p, const std::string& k, const std::string& v) { p.csw = whole(k, v); }},
      {"threshold", [](SearchParams& p, const std::string& k, const std::string& v) { p.threshold = number(k, v); }},
  };
  return s;
}

template <typename P>
P apply(const Setters<P>& setters, const SearchSettings& settings, std::string_view mode) {
  P p;
  for (const auto& [key, value] : settings) {
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string keys;
      for (const auto& [k, f] : setters) keys += (keys.empty() ? "" : ", ") + k;
      throw InvalidArgument("mode " + std::string(mode) + " has no setting '" + key + "' (" + keys + ")");
    }
    it->second(p, key, value);
  }
  return p;
}

template <typename P>
std::vector<std::string> keys_of(const Setters<P>& setters) {
  std::vector<std::string> out;
  for (const auto& [k, f] : setters) out.push_back(k);
  return out;
}

}  // namespace

GraphWays search_ways(const MotionGraph& g, const Database& db) {
  if (db.sensor_count() < 1) throw InvalidArgument("the database has no sensor frames to search with");
  int frames = 0;
  for (const auto& t : g.takes) frames = std::max(frames, t.first + t.frames);
  if (frames != db.frames || g.takes.size() != db.takes.size() || db.frames < 1)
    throw InvalidArgument("the graph was not built from this database (takes or frames differ)");
  GraphWays w;
  w.ways.assign(g.nodes.size(), {});
  w.clip_out.assign(g.nodes.size(), -1);
  for (std::size_t e = 0; e < g.edges.size(); ++e) {
    const auto& edge = g.edges[e];
    if (!edge.alive() || !g.nodes[static_cast<std::size_t>(edge.from)].alive() || !g.nodes[static_cast<std::size_t>(edge.to)].alive())
      continue;
    if (edge.kind == EdgeKind::clip) w.clip_out[static_cast<std::size_t>(edge.from)] = static_cast<int>(e);
    else w.ways[static_cast<std::size_t>(edge.from)].push_back(static_cast<int>(e));
  }
  return w;
}

const std::vector<std::string>& search_modes() {
  static const std::vector<std::string> modes{"paper", "match"};
  return modes;
}

SearchSettings parse_search_settings(const std::vector<std::string>& key_values) {
  SearchSettings out;
  for (const auto& kv : key_values) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InvalidArgument("setting " + kv + ": expected KEY=VALUE");
    out.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  return out;
}

void check_search_settings(std::string_view mode, const SearchSettings& settings) {
  if (mode == "paper") apply(paper_setters(), settings, mode);
  else if (mode == "match") apply(match_setters(), settings, mode);
  else throw InvalidArgument("unknown search mode '" + std::string(mode) + "' (paper or match)");
}

std::vector<std::string> search_setting_keys(std::string_view mode) {
  if (mode == "paper") return keys_of(paper_setters());
  if (mode == "match") return keys_of(match_setters());
  return {};
}

std::vector<std::string> search_fillers(std::string_view mode, const SearchSettings& settings) {
  if (mode != "match") return {};
  return apply(match_setters(), settings, mode).fillers;
}

std::unique_ptr<LocalSearch> make_search(std::string_view mode, const MotionGraph& graph, const Database& db, const SearchSettings& settings) {
  if (mode == "paper") return std::make_unique<OnlineSearch>(graph, db, apply(paper_setters(), settings, mode));
  if (mode == "match") return std::make_unique<MatchSearch>(graph, db, apply(match_setters(), settings, mode));
  throw InvalidArgument("unknown search mode '" + std::string(mode) + "' (paper or match)");
}

}  // namespace mg
