#pragma once
// The search modes' settings, typed. Each mode has a parameter struct here (its defaults) and a
// table of its keys in search_settings.cpp (the range each value must lie in and what it means,
// shown to users by `mgtool` and the editor's settings form); the parsing, printing and range
// checks all work from that table, so a new setting is a member here and a row there. Text ("margin=0.7") is parsed
// only at the edges (the command line, the editor's form) with parse_search_settings, which does not depend on the
// process's locale; everything inside core takes the structs. Plain data with no dependencies beyond the standard
// library, so the project file can store it (core/database links this part alone).
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace mg {

enum class SearchMode { paper, match };
/// The mode `mgtool eval`, `mgtool play` and the editor use when none is named: ours, which
/// recognises more at a shorter lag than the published search on every protocol run
/// (docs/evaluation-protocol.md).
inline constexpr SearchMode kDefaultSearchMode = SearchMode::match;

std::string_view search_mode_name(SearchMode mode);
/// Throws InvalidArgument for a name that is not a mode.
SearchMode search_mode_from_name(std::string_view name);
/// The names search_mode_from_name accepts, in the order paper, match.
const std::vector<std::string>& search_modes();

/// Cao and Kumar's search as published (`paper` mode, PaperSearch).
struct PaperParams {
  int csw = 30;            ///< sliding window, frames (0.5 s at 60 Hz)
  double threshold = 0.5;  ///< on d = sum_i |cs_i - cs'_i|^2 / CSW, g^2 summed over the sensor sites
};

/// Our search (`match` mode, MatchSearch; the rules are described in match_search.h).
struct MatchParams {
  double window_s = 0.4;   ///< input window matched
  double horizon_s = 6.0;  ///< how far into a destination chain a match may lie
  double threshold = 0.5;  ///< on d = mean squared difference per frame and site, g^2 (+ gyro term)
  double margin = 0.8;     ///< best label's d must be below margin x the next label's
  double fit = 0;          ///< novelty gate: d below fit x the matched window's variance (0: off)
  /// Acceptance model (acceptance.h): a motion starts only when its d is below accept_scale x the
  /// accept_q quantile of how well its recorded repetitions match each other (0: off).
  double accept_q = 0;
  double accept_scale = 1;
  double stability = 0.4;     ///< at rest: the motion's share of the frames since onset it was best in
  double phase_s = 0.5;       ///< at rest: matched phase within this of the user's (0: off)
  double start_within_s = 3;  ///< at rest: start within this long of the onset (0: no limit)
  double start_after_s = 0;   ///< at rest: commit delay after the onset (0: at once)
  int hold = 10;              ///< consecutive frames the same label must win
  double evidence = 0;        ///< summed ln(rival / d) that ends the hold sooner (0: off)
  int hold_min = 4;           ///< the least frames a label must win when `evidence` starts it
  bool interrupt = true;      ///< another motion winning clearly cuts the playing one short
  int hold_interrupt = 6;     ///< ... for this many consecutive frames
  double track_window_s = 0;  ///< interrupts compare with the shown motion near the shown frame (0: anywhere)
  /// Verification while an action plays: the input must keep matching the motion shown, within
  /// verify_window_s of the frame shown, with d below verify x threshold; out of it for
  /// verify_s, the avatar goes back to the default pose at once (0: off).
  double verify = 0;
  double verify_s = 0.2;
  double verify_window_s = 0.5;
  double still_g = 0.03;                      ///< input window still: RMS deviation below this, g
  double onset_g = 0.05;                      ///< a motion may start only at or above this RMS deviation, g
  double still_s = 0.25;                      ///< input below the onset level this long ends an action
  bool align_gravity = false;                 ///< calibrate tilt on the first still input window
  double gyro_weight = 0.05;                  ///< weight of angular-rate differences, g^2 per (rad/s)^2 (0: off)
  std::vector<double> tempi{0.8, 1.0, 1.25};  ///< tempi the database is matched at
  /// Labels of filler motions: rivals like rest, never started or played. Not a text key: the
  /// command line's `--filler` and the editor's Filler actions field set it.
  std::vector<std::string> fillers;
};

/// A mode and the parameters of each mode (only the mode's own are used; the other's are kept
/// so that switching modes in the editor and back loses nothing).
struct SearchSettings {
  SearchMode mode = kDefaultSearchMode;
  PaperParams paper;
  MatchParams match;
  /// The filler labels in use (the match mode's; none in the paper mode).
  const std::vector<std::string>& fillers() const;
  bool operator==(const SearchSettings& o) const;
};

/// The match mode's documented points on its trade-off between lag and false starts, from
/// quick (starts sooner, plays a known motion for more unknown ones) to sure (holds each start
/// from rest for 0.6 s and leaves an action the input stops matching, fewer false starts, longer
/// lag): the Live dock's Responsiveness control. Each sets only `evidence`, `start_after_s` and
/// `verify` (balanced is their defaults); the measured lag, Type II and wrong_s of each on
/// UTD-MHAD are in docs/evaluation-protocol.md.
enum class Responsiveness { quick, balanced, sure };
std::string_view responsiveness_name(Responsiveness r);
/// `p` with the parameters of `r` (those of responsiveness_keys); the others as they were.
MatchParams with_responsiveness(MatchParams p, Responsiveness r);
/// The same, but the keys named in `keep` (KEY=VALUE texts as `--set` gives them) keep p's
/// values: a preset with `--set` keys over it.
MatchParams with_responsiveness(const MatchParams& p, Responsiveness r, const std::vector<std::string>& keep);
/// The keys the points set.
const std::vector<std::string>& responsiveness_keys();
/// Which point `p` is on (its values of responsiveness_keys), or -1 when on none (set by hand).
int responsiveness_of(const MatchParams& p);

/// One key of a mode as users see it.
struct SettingInfo {
  enum class Kind { real, whole, flag, reals };
  std::string key;
  Kind kind = Kind::real;
  double min = 0, max = 0;    ///< inclusive range of the value (of each item for reals)
  bool min_excluded = false;  ///< the range is (min, max]
  std::string doc;            ///< one sentence, with the unit
  std::string default_text;   ///< the default, as parse_search_settings reads it
};
/// The keys of a mode, alphabetical.
std::vector<SettingInfo> search_setting_info(SearchMode mode);
/// The keys of a mode, alphabetical.
std::vector<std::string> search_setting_keys(SearchMode mode);

/// KEY=VALUE texts (as given with `--set` or typed in the editor) over the mode's defaults;
/// `base` supplies what the text does not hold (the other mode's parameters, the fillers). Numbers are read
/// the same under every locale ('.' is the decimal point). Throws InvalidArgument naming the text
/// for a missing '=', an unknown key (listing the mode's keys), a key given twice, a value that
/// is not a number of its kind, or a value out of its range.
SearchSettings parse_search_settings(SearchMode mode, const std::vector<std::string>& key_values,
                                     const SearchSettings& base = {});
/// The same from one line: KEY=VALUE items separated by blanks or semicolons.
SearchSettings parse_search_settings_line(SearchMode mode, std::string_view line, const SearchSettings& base = {});
/// The mode's settings that differ from its defaults as KEY=VALUE texts, in key order; parsing
/// them gives the same parameters (numbers are written in the shortest form that reads back
/// exactly, with '.' under every locale). Fillers are not among them.
std::vector<std::string> search_settings_text(const SearchSettings& settings);
/// Throws InvalidArgument naming the first value of the parameters that lies outside its range
/// (for parameters set in code; each search checks its own when it is made).
void check_params(const PaperParams& p);
void check_params(const MatchParams& p);

}  // namespace mg
