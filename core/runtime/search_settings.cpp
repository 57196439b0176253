#include "core/runtime/search_settings.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/text.h"

namespace mg {

namespace {

using Kind = SettingInfo::Kind;

/// One key of a parameter struct: what users see (SettingInfo) and the member it sets.
template <class P>
struct Field {
  SettingInfo info;
  std::variant<double P::*, int P::*, bool P::*, std::vector<double> P::*> member;
};

template <class P, class M>
Field<P> field(const char* key, M P::*member, Kind kind, double min, double max, bool min_excluded, const char* doc) {
  return {SettingInfo{key, kind, min, max, min_excluded, doc, {}}, member};
}

// The keys of each mode with their ranges and meanings. The ranges admit every value the docs
// report and refuse what would make the search meaningless or its work unbounded (a window of
// hours, a hold longer than any take).
const std::vector<Field<PaperParams>>& paper_fields() {
  static const std::vector<Field<PaperParams>> f{
      field("csw", &PaperParams::csw, Kind::whole, 1, 600, false,
            "sliding window compared with each clip's start, frames"),
      field("threshold", &PaperParams::threshold, Kind::real, 0, 100, false,
            "a way is taken when d (g^2 over the window, summed over the sites) is below this (0: none ever is)"),
  };
  return f;
}

const std::vector<Field<MatchParams>>& match_fields() {
  static const std::vector<Field<MatchParams>> f{
      field("window_s", &MatchParams::window_s, Kind::real, 0, 5, true,
            "input window matched against every database window, s"),
      field("horizon_s", &MatchParams::horizon_s, Kind::real, 0, 60, true,
            "how far into a destination's clip chain the user's motion may be found, s"),
      field("threshold", &MatchParams::threshold, Kind::real, 0, 100, true,
            "a motion starts only when its d (mean squared difference per frame and site, g^2) is below this"),
      field("margin", &MatchParams::margin, Kind::real, 0, 1, true,
            "the best motion's d must be below margin x the next motion's (and rest's)"),
      field("fit", &MatchParams::fit, Kind::real, 0, 100, false,
            "novelty gate: d must be below fit x the variance of the matched database window (0: off)"),
      field("accept_q", &MatchParams::accept_q, Kind::real, 0, 1, false,
            "acceptance model: a motion starts only when its d is below accept_scale x this quantile of the d of its "
            "recorded repetitions against each other (0: off)"),
      field("accept_scale", &MatchParams::accept_scale, Kind::real, 0, 100, true,
            "the acceptance model's factor on that quantile"),
      field("stability", &MatchParams::stability, Kind::real, 0, 1, false,
            "at rest, the share of the frames since the onset in which the motion was the best (0: off)"),
      field("phase_s", &MatchParams::phase_s, Kind::real, 0, 10, false,
            "at rest, the matched frame's time into its recorded motion must be within this of the user's, s (0: off)"),
      field("start_within_s", &MatchParams::start_within_s, Kind::real, 0, 60, false,
            "at rest, a motion starts only within this long of the input's onset, s (0: no limit)"),
      field("start_after_s", &MatchParams::start_after_s, Kind::real, 0, 10, false,
            "at rest, a commit delay: a motion starts no sooner than this after the onset, s (0: at once)"),
      field("hold", &MatchParams::hold, Kind::whole, 1, 600, false,
            "consecutive frames the same motion must win before it starts"),
      field("evidence", &MatchParams::evidence, Kind::real, 0, 1000, false,
            "a motion that wins by far starts once its summed ln(rival / d) reaches this (0: off)"),
      field("hold_min", &MatchParams::hold_min, Kind::whole, 1, 600, false,
            "the least frames a motion must win when the evidence rule starts it"),
      field("interrupt", &MatchParams::interrupt, Kind::flag, 0, 1, false,
            "another motion winning clearly cuts the playing one short"),
      field("hold_interrupt", &MatchParams::hold_interrupt, Kind::whole, 1, 600, false,
            "consecutive frames another motion must win to interrupt the playing one"),
      field("track_window_s", &MatchParams::track_window_s, Kind::real, 0, 10, false,
            "an interrupting motion must beat the shown one within this of the shown frame, s (0: anywhere)"),
      field("verify", &MatchParams::verify, Kind::real, 0, 100, false,
            "while an action plays, the input must match it near the frame shown with d below verify x threshold, "
            "else the avatar goes back to the default pose (0: off)"),
      field("verify_s", &MatchParams::verify_s, Kind::real, 0, 10, false,
            "how long the input may fail that check before the avatar leaves the action, s"),
      field("verify_window_s", &MatchParams::verify_window_s, Kind::real, 0, 10, false,
            "the check looks this far either side of the frame shown, s"),
      field("still_g", &MatchParams::still_g, Kind::real, 0, 4, false,
            "a window whose RMS deviation is below this is still, g"),
      field("onset_g", &MatchParams::onset_g, Kind::real, 0, 4, false,
            "a motion may start only when the input window's RMS deviation reaches this, g"),
      field("still_s", &MatchParams::still_s, Kind::real, 0, 10, false,
            "input below the onset level this long ends an action, s"),
      field("align_gravity", &MatchParams::align_gravity, Kind::flag, 0, 1, false,
            "turn the input's gravity onto the database's at the first still window"),
      field("gyro_weight", &MatchParams::gyro_weight, Kind::real, 0, 100, false,
            "weight of angular-rate differences, g^2 per (rad/s)^2, when both sides have gyroscopes (0: off)"),
      field("tempi", &MatchParams::tempi, Kind::reals, 0.25, 4, false,
            "tempi the database is matched at, comma-separated (1.25: the user 25 % faster; at most 8)"),
  };
  return f;
}

constexpr std::size_t kMaxTempi = 8;  // each tempo is a full copy of the database's signals

std::string number_text(double v) { return fmt::format("{}", v); }  // shortest exact, '.' always

template <class P>
std::string value_text(const P& p, const Field<P>& f) {
  return std::visit(
      [&](auto member) -> std::string {
        const auto& v = p.*member;
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, bool>)
          return v ? "true" : "false";
        else if constexpr (std::is_same_v<V, int>)
          return std::to_string(v);
        else if constexpr (std::is_same_v<V, double>)
          return number_text(v);
        else {
          std::string out;
          for (double x : v) out += (out.empty() ? "" : ",") + number_text(x);
          return out;
        }
      },
      f.member);
}

std::string range_text(const SettingInfo& i) {
  if (i.kind == Kind::flag) return "true or false";
  return fmt::format("{}{}, {}]", i.min_excluded ? "(" : "[", number_text(i.min), number_text(i.max));
}

bool in_range(const SettingInfo& i, double v) {
  return std::isfinite(v) && (i.min_excluded ? v > i.min : v >= i.min) && v <= i.max;
}

[[noreturn]] void out_of_range(const SettingInfo& i, const std::string& value) {
  throw InvalidArgument(fmt::format("setting {}={}: {} must lie in {}", i.key, value, i.key, range_text(i)));
}

double read_number(const SettingInfo& i, std::string_view text, const std::string& value) {
  const auto v = text::to_double(text);
  if (!v) throw InvalidArgument(fmt::format("setting {}={}: '{}' is not a number", i.key, value, text::trim(text)));
  if (!in_range(i, *v)) out_of_range(i, value);
  return *v;
}

template <class P>
void set_value(P& p, const Field<P>& f, const std::string& value) {
  const SettingInfo& i = f.info;
  std::visit(
      [&](auto member) {
        auto& v = p.*member;
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, bool>) {
          const std::string t = text::to_lower(text::trim(value));
          if (t == "1" || t == "true" || t == "on")
            v = true;
          else if (t == "0" || t == "false" || t == "off")
            v = false;
          else
            throw InvalidArgument(fmt::format("setting {}={}: '{}' is not true or false", i.key, value, value));
        } else if constexpr (std::is_same_v<V, int>) {
          const auto n = text::to_int(value);
          if (!n) {
            if (text::to_double(value))
              throw InvalidArgument(fmt::format("setting {}={}: {} takes a whole number", i.key, value, i.key));
            throw InvalidArgument(fmt::format("setting {}={}: '{}' is not a number", i.key, value, value));
          }
          if (!in_range(i, static_cast<double>(*n))) out_of_range(i, value);
          v = static_cast<int>(*n);
        } else if constexpr (std::is_same_v<V, double>) {
          v = read_number(i, value, value);
        } else {
          std::vector<double> items;
          for (const auto& item : text::split_list(value, ',', false)) items.push_back(read_number(i, item, value));
          if (items.empty() || items.size() > kMaxTempi)
            throw InvalidArgument(fmt::format("setting {}={}: give 1 to {} values", i.key, value, kMaxTempi));
          v = std::move(items);
        }
      },
      f.member);
}

template <class P>
void check_fields(const P& p, const std::vector<Field<P>>& fields) {
  for (const auto& f : fields)
    std::visit(
        [&](auto member) {
          const auto& v = p.*member;
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, int> || std::is_same_v<V, double>) {
            if (!in_range(f.info, static_cast<double>(v))) out_of_range(f.info, value_text(p, f));
          } else if constexpr (std::is_same_v<V, std::vector<double>>) {
            if (v.empty() || v.size() > kMaxTempi ||
                !std::all_of(v.begin(), v.end(), [&](double x) { return in_range(f.info, x); }))
              throw InvalidArgument(fmt::format("setting {}={}: give 1 to {} values, each in {}", f.info.key,
                                                value_text(p, f), kMaxTempi, range_text(f.info)));
          }
        },
        f.member);
}

template <class P>
std::vector<SettingInfo> info_of(const std::vector<Field<P>>& fields) {
  std::vector<SettingInfo> out;
  const P defaults;
  for (const auto& f : fields) {
    out.push_back(f.info);
    out.back().default_text = value_text(defaults, f);
  }
  std::sort(out.begin(), out.end(), [](const SettingInfo& a, const SettingInfo& b) { return a.key < b.key; });
  return out;
}

template <class P>
void parse_into(P& p, const std::vector<Field<P>>& fields, SearchMode mode,
                const std::vector<std::string>& key_values) {
  std::set<std::string> seen;
  for (const auto& kv : key_values) {
    const auto eq = kv.find('=');
    const std::string key(text::trim(std::string_view(kv).substr(0, eq == std::string::npos ? kv.size() : eq)));
    if (eq == std::string::npos || key.empty())
      throw InvalidArgument(fmt::format("setting '{}': expected KEY=VALUE", kv));
    const auto f = std::find_if(fields.begin(), fields.end(), [&](const Field<P>& x) { return x.info.key == key; });
    if (f == fields.end()) {
      std::string keys;
      for (const auto& k : search_setting_keys(mode)) keys += (keys.empty() ? "" : ", ") + k;
      throw InvalidArgument(fmt::format("setting {}: the {} search has no setting '{}' (it has {})", kv,
                                        search_mode_name(mode), key, keys));
    }
    if (!seen.insert(key).second) throw InvalidArgument(fmt::format("setting {}: {} is given twice", kv, key));
    set_value(p, *f, std::string(text::trim(std::string_view(kv).substr(eq + 1))));
  }
}

template <class P>
std::vector<std::string> changed(const P& p, const std::vector<Field<P>>& fields) {
  const P defaults;
  std::vector<std::string> out;
  for (const auto& f : fields) {
    const std::string v = value_text(p, f);
    if (v != value_text(defaults, f)) out.push_back(f.info.key + "=" + v);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::string_view search_mode_name(SearchMode mode) { return mode == SearchMode::paper ? "paper" : "match"; }

SearchMode search_mode_from_name(std::string_view name) {
  if (name == "paper") return SearchMode::paper;
  if (name == "match") return SearchMode::match;
  throw InvalidArgument(fmt::format("unknown search mode '{}' (paper or match)", name));
}

const std::vector<std::string>& search_modes() {
  static const std::vector<std::string> modes{"paper", "match"};
  return modes;
}

const std::vector<std::string>& SearchSettings::fillers() const {
  static const std::vector<std::string> none;
  return mode == SearchMode::match ? match.fillers : none;
}

bool SearchSettings::operator==(const SearchSettings& o) const {
  return mode == o.mode && changed(paper, paper_fields()) == changed(o.paper, paper_fields()) &&
         changed(match, match_fields()) == changed(o.match, match_fields()) && match.fillers == o.match.fillers;
}

std::vector<SettingInfo> search_setting_info(SearchMode mode) {
  return mode == SearchMode::paper ? info_of(paper_fields()) : info_of(match_fields());
}

std::vector<std::string> search_setting_keys(SearchMode mode) {
  std::vector<std::string> out;
  for (const auto& i : search_setting_info(mode)) out.push_back(i.key);
  return out;
}

SearchSettings parse_search_settings(SearchMode mode, const std::vector<std::string>& key_values,
                                     const SearchSettings& base) {
  SearchSettings s = base;
  s.mode = mode;
  if (mode == SearchMode::paper) {
    s.paper = PaperParams{};
    parse_into(s.paper, paper_fields(), mode, key_values);
  } else {
    s.match = MatchParams{};
    s.match.fillers = base.match.fillers;
    parse_into(s.match, match_fields(), mode, key_values);
  }
  return s;
}

SearchSettings parse_search_settings_line(SearchMode mode, std::string_view line, const SearchSettings& base) {
  std::string text(line);
  std::replace(text.begin(), text.end(), ';', ' ');
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::vector<std::string> items;
  for (const auto item : text::split_ws(text)) items.emplace_back(item);
  return parse_search_settings(mode, items, base);
}

std::vector<std::string> search_settings_text(const SearchSettings& s) {
  return s.mode == SearchMode::paper ? changed(s.paper, paper_fields()) : changed(s.match, match_fields());
}

void check_params(const PaperParams& p) { check_fields(p, paper_fields()); }
void check_params(const MatchParams& p) { check_fields(p, match_fields()); }

std::string_view responsiveness_name(Responsiveness r) {
  switch (r) {
    case Responsiveness::quick:
      return "quick";
    case Responsiveness::sure:
      return "sure";
    default:
      return "balanced";
  }
}

MatchParams with_responsiveness(MatchParams p, Responsiveness r) {
  const MatchParams d;
  p.evidence = r == Responsiveness::quick ? 3.0 : d.evidence;
  p.start_after_s = r == Responsiveness::sure ? 0.6 : d.start_after_s;
  p.verify = r == Responsiveness::sure ? 1.0 : d.verify;
  return p;
}

const std::vector<std::string>& responsiveness_keys() {
  static const std::vector<std::string> keys{"evidence", "start_after_s", "verify"};
  return keys;
}

namespace {
// The member behind a responsiveness key.
const Field<MatchParams>& responsiveness_field(const std::string& key) {
  const auto& fields = match_fields();
  return *std::find_if(fields.begin(), fields.end(), [&](const auto& f) { return f.info.key == key; });
}
}  // namespace

MatchParams with_responsiveness(const MatchParams& p, Responsiveness r, const std::vector<std::string>& keep) {
  MatchParams out = with_responsiveness(p, r);
  for (const auto& kv : keep) {
    const std::string key = kv.substr(0, kv.find('='));
    if (std::find(responsiveness_keys().begin(), responsiveness_keys().end(), key) != responsiveness_keys().end())
      std::visit([&](auto member) { out.*member = p.*member; }, responsiveness_field(key).member);
  }
  return out;
}

int responsiveness_of(const MatchParams& p) {
  for (const Responsiveness r : {Responsiveness::quick, Responsiveness::balanced, Responsiveness::sure}) {
    const MatchParams q = with_responsiveness(p, r);
    if (std::all_of(responsiveness_keys().begin(), responsiveness_keys().end(), [&](const std::string& key) {
          return std::visit([&](auto member) { return q.*member == p.*member; }, responsiveness_field(key).member);
        }))
      return static_cast<int>(r);
  }
  return -1;
}

}  // namespace mg
