#pragma once
// Sub-commands of mgtool. Each registers its options on the CLI11 app and returns the action
// to run when it was chosen; the action returns the process exit status.
#include <functional>

#include <CLI/CLI.hpp>

namespace mgtool {

using Action = std::function<int()>;

Action add_info_command(CLI::App& app);
Action add_project_commands(CLI::App& app);
Action add_sync_command(CLI::App& app);
Action add_bench_commands(CLI::App& app);
Action add_demo_command(CLI::App& app);
Action add_build_commands(CLI::App& app);
Action add_eval_command(CLI::App& app);
Action add_play_command(CLI::App& app);
Action add_settings_command(CLI::App& app);
Action add_devices_command(CLI::App& app);
Action add_hid_commands(CLI::App& app);
Action add_live_command(CLI::App& app);
Action add_record_command(CLI::App& app);
Action add_review_command(CLI::App& app);

}  // namespace mgtool
