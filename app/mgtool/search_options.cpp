#include "app/mgtool/search_options.h"

#include "core/base/error.h"

namespace mgtool {

void add_preset_option(CLI::App* command, std::string& preset) {
  command
      ->add_option(
          "--preset", preset,
          "match mode: quick (starts sooner), balanced (the default) or sure (holds each start 0.6 s and "
          "leaves an action the input stops matching: fewer false starts, longer lag); --set keys apply over it")
      ->check(CLI::IsMember({"quick", "balanced", "sure"}));
}

mg::SearchSettings search_settings_from(const std::string& mode, const std::string& preset,
                                        const std::vector<std::string>& key_values) {
  const mg::SearchMode m = mg::search_mode_from_name(mode);
  mg::SearchSettings s = mg::parse_search_settings(m, key_values);
  if (preset.empty()) return s;
  if (m != mg::SearchMode::match) throw mg::InvalidArgument("--preset applies to the match mode only");
  const mg::Responsiveness r = preset == "quick"  ? mg::Responsiveness::quick
                               : preset == "sure" ? mg::Responsiveness::sure
                                                  : mg::Responsiveness::balanced;
  s.match = mg::with_responsiveness(s.match, r, key_values);  // the preset, but where --set gave a key
  return s;
}

}  // namespace mgtool
