#pragma once
// The search options eval, play and live share: the mode, a preset of the match mode and
// KEY=VALUE settings over it.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/runtime/search_settings.h"

namespace mgtool {

/// Adds --preset quick|balanced|sure (the match mode's points on its trade-off between lag and
/// false starts; docs/evaluation-protocol.md gives each one's measured figures).
void add_preset_option(CLI::App* command, std::string& preset);

/// The settings of `mode` from the preset (none: the defaults) with `key_values` over it. Throws
/// InvalidArgument for a preset with the paper mode, or as parse_search_settings does.
mg::SearchSettings search_settings_from(const std::string& mode, const std::string& preset,
                                        const std::vector<std::string>& key_values);

}  // namespace mgtool
