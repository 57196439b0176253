// mgtool settings: the keys each search mode takes with --set, with their defaults, ranges and
// meanings (the same table the parser checks against).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/commands.h"
#include "core/runtime/search_settings.h"

namespace mgtool {
namespace {

struct SettingsArgs {
  std::string mode;
  bool json = false;
};

std::string range(const mg::SettingInfo& i) {
  if (i.kind == mg::SettingInfo::Kind::flag) return "true or false";
  return fmt::format("{}{}, {}]{}", i.min_excluded ? "(" : "[", i.min, i.max,
                     i.kind == mg::SettingInfo::Kind::whole ? " whole" : "");
}

int settings(const SettingsArgs& a) {
  std::vector<std::string> modes = a.mode.empty() ? mg::search_modes() : std::vector<std::string>{a.mode};
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& name : modes) {
    const mg::SearchMode mode = mg::search_mode_from_name(name);
    if (a.json) {
      nlohmann::ordered_json keys = nlohmann::ordered_json::array();
      for (const auto& i : mg::search_setting_info(mode))
        keys.push_back({{"key", i.key},
                        {"default", i.default_text},
                        {"min", i.min},
                        {"max", i.max},
                        {"min_excluded", i.min_excluded},
                        {"kind", i.kind == mg::SettingInfo::Kind::flag    ? "flag"
                                 : i.kind == mg::SettingInfo::Kind::whole ? "whole"
                                 : i.kind == mg::SettingInfo::Kind::reals ? "reals"
                                                                          : "real"},
                        {"doc", i.doc}});
      j[name] = {{"default_mode", mode == mg::kDefaultSearchMode}, {"keys", keys}};
      continue;
    }
    fmt::print("{} search{}: --mode {} --set KEY=VALUE\n", name, mode == mg::kDefaultSearchMode ? " (the default)" : "",
               name);
    for (const auto& i : mg::search_setting_info(mode))
      fmt::print("  {:<15} {:<15} {:<20} {}\n", i.key, i.default_text, range(i), i.doc);
  }
  if (a.json) fmt::print("{}\n", j.dump(2));
  return 0;
}

}  // namespace

Action add_settings_command(CLI::App& app) {
  auto a = std::make_shared<SettingsArgs>();
  CLI::App* s =
      app.add_subcommand("settings", "The settings of each search mode (for --set): defaults, ranges, meanings");
  s->add_option("--mode", a->mode, "only this mode's")->check(CLI::IsMember(mg::search_modes()));
  s->add_flag("--json", a->json, "print JSON");
  return [a]() { return settings(*a); };
}

}  // namespace mgtool
