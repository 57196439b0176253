// mgtool eval: the recognition protocol (docs/evaluation-protocol.md) on a manifest.
#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/commands.h"
#include "app/mgtool/search_options.h"
#include "core/base/error.h"
#include "core/base/text.h"
#include "core/eval/evaluation.h"
#include "core/runtime/search_settings.h"

namespace mgtool {
namespace {

struct EvalArgs {
  std::string manifest, train, test, actions, unknown, fillers, filler_train;
  std::string mode{mg::search_mode_name(mg::kDefaultSearchMode)};
  std::vector<std::string> settings;
  std::string preset;  ///< --preset (match mode), "" for none
  std::uint64_t seed = 1;
  double rest_s = 3.0;
  bool json = false;
};

const char* outcome_name(mg::Outcome o) { return o == mg::Outcome::cr ? "cr" : o == mg::Outcome::ir ? "ir" : "nr"; }

nlohmann::json to_json(const mg::EvalResult& r, const mg::Protocol& p, const mg::SearchSettings& settings) {
  nlohmann::ordered_json actions = nlohmann::ordered_json::object();
  for (const auto& a : r.actions) actions[a.action] = {{"n", a.n}, {"cr", a.cr}, {"ir", a.ir}, {"nr", a.nr}};
  nlohmann::ordered_json takes = nlohmann::ordered_json::array();
  for (const auto& t : r.takes)
    takes.push_back({{"take", t.take},
                     {"label", t.label},
                     {"unknown", t.kind == mg::SegmentKind::unknown},
                     {"outcome", outcome_name(t.outcome)},
                     {"shown", t.shown},
                     {"lag_s", t.lag_s},
                     {"wrong_s", t.wrong_s},
                     {"start_s", t.first / r.rate_hz}});
  nlohmann::ordered_json j;
  j["mode"] = r.mode;
  nlohmann::ordered_json set = nlohmann::ordered_json::object();
  for (const auto& kv : mg::search_settings_text(settings)) {
    const auto eq = kv.find('=');
    set[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  if (!settings.fillers().empty()) set["fillers"] = settings.fillers();
  j["settings"] = set;
  j["actions"] = actions;
  j["accuracy"] = r.accuracy;
  j["type1_error"] = r.type1_error;
  j["rest_segments"] = r.rest_segments;
  j["type2_error"] = r.type2_error;
  const auto or_null = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  j["lag_s"] = {{"median", or_null(r.lag_median_s)}, {"p90", or_null(r.lag_p90_s)}};
  j["wrong_s"] = {{"median", or_null(r.wrong_median_s)}, {"p90", or_null(r.wrong_p90_s)}};
  j["search_us_per_frame"] = r.search_us_per_frame;
  j["frames"] = r.frames;
  j["rate_hz"] = r.rate_hz;
  j["database_frames"] = p.db.frames;
  j["graph"] = {{"nodes", p.build.nodes},
                {"edges", p.build.edges},
                {"transitions", p.build.transitions},
                {"default_nodes", p.build.default_nodes},
                {"threshold", p.build.threshold}};
  j["train_takes"] = p.train_takes.size();
  j["test_takes"] = p.test_takes.size();
  j["takes"] = takes;
  return j;
}

int eval(const EvalArgs& a) {
  mg::EvalOptions o;
  o.actions = mg::text::split_list(a.actions);
  o.unknown = mg::text::split_list(a.unknown);
  // Checked before the long part.
  o.settings = search_settings_from(a.mode, a.preset, a.settings);
  o.settings.match.fillers = mg::text::split_list(a.fillers);
  o.filler_train = a.filler_train;
  o.seed = a.seed;
  o.rest_s = a.rest_s;
  const bool tty = isatty(fileno(stderr)) != 0;
  const mg::Protocol p = mg::prepare_protocol(a.manifest, mg::parse_row_filter(a.train), mg::parse_row_filter(a.test),
                                              o, [&](std::string_view stage, double f) {
                                                if (tty) fmt::print(stderr, "\r{:<12} {:3.0f} %", stage, 100 * f);
                                                return true;
                                              });
  if (tty) fmt::print(stderr, "\r{:<20}\r", "");
  const mg::EvalResult r = mg::run_evaluation(p.graph, p.db, p.stream, o.settings, o.actions, o.grace_s);
  if (a.json) {
    fmt::print("{}\n", to_json(r, p, o.settings).dump(2));
    return 0;
  }
  fmt::print("mode {}: {} train takes ({} frames), {} test takes, stream {:.1f} s\n", r.mode, p.train_takes.size(),
             p.db.frames, p.test_takes.size(), r.frames / r.rate_hz);
  fmt::print("{:<20} {:>3} {:>6} {:>6} {:>6}\n", "action", "n", "CR", "IR", "NR");
  for (const auto& s : r.actions)
    fmt::print("{:<20} {:>3} {:>6.2f} {:>6.2f} {:>6.2f}\n", s.action, s.n, s.cr, s.ir, s.nr);
  fmt::print("accuracy {:.3f}   Type I {:.3f} ({} rest segments)", r.accuracy, r.type1_error, r.rest_segments);
  for (const auto& [u, e] : r.type2_error) fmt::print("   Type II {} {:.2f}", u, e);
  if (r.wrong_median_s)
    fmt::print("\nwrong action shown per unknown take: median {:.2f} s, p90 {:.2f} s", *r.wrong_median_s,
               *r.wrong_p90_s);
  if (r.lag_median_s)
    fmt::print("\nlag median {:.2f} s, p90 {:.2f} s", *r.lag_median_s, *r.lag_p90_s);
  else
    fmt::print("\nlag not measured (no action was recognised)");
  fmt::print("   search {:.1f} us/frame\n", r.search_us_per_frame);
  return 0;
}

}  // namespace

Action add_eval_command(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* e = app.add_subcommand("eval", "Recognition, stability and lag of a search mode on a manifest's takes");
  e->add_option("--manifest", a->manifest, "manifest CSV (take, action, motion, sensor, ... and columns to filter on)")
      ->required()
      ->check(CLI::ExistingFile);
  e->add_option("--train", a->train, "rows of the database, e.g. 'subject=1;trial=1,2'")->required();
  e->add_option("--test", a->test, "rows played as the live stream, e.g. 'subject=1;trial=3,4'")->required();
  e->add_option("--actions", a->actions, "comma-separated actions of the database")->required();
  e->add_option("--unknown", a->unknown, "comma-separated actions not in the database (Type II error)");
  e->add_option("--filler", a->fillers,
                "comma-separated actions whose train takes join the database as rivals never started (match mode)");
  e->add_option(
      "--filler-train", a->filler_train,
      "rows the fillers' takes come from (default: the train filter); they are never played, so e.g. 'subject=1'");
  e->add_option("--mode", a->mode, "search mode: match (ours, default) or paper (Cao and Kumar as published)")
      ->check(CLI::IsMember(mg::search_modes()));
  e->add_option("--set", a->settings, "KEY=VALUE setting of the mode (repeatable; `mgtool settings` lists the keys)");
  add_preset_option(e, a->preset);
  e->add_option("--seed", a->seed, "order of the test takes and of the rest pieces (default 1)");
  e->add_option("--rest", a->rest_s, "seconds of rest before each test take (default 3)")->check(CLI::Range(0.5, 60.0));
  e->add_flag("--json", a->json, "print JSON");
  return [a]() { return eval(*a); };
}

}  // namespace mgtool
