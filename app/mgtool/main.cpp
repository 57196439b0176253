// mgtool: everything Motion Graph Studio does, headless.
#include <cstdio>
#include <exception>
#include <vector>

#include "app/mgtool/commands.h"
#include "core/base/error.h"
#include "core/base/text.h"

namespace {

int run(int argc, char** argv) {
  CLI::App app{"mgtool: Motion Graph Studio on the command line"};
  app.require_subcommand(1);
  std::vector<std::pair<std::string, mgtool::Action>> commands;
  commands.emplace_back("info", mgtool::add_info_command(app));
  commands.emplace_back("project", mgtool::add_project_commands(app));
  commands.emplace_back("sync", mgtool::add_sync_command(app));
  commands.emplace_back("bench", mgtool::add_bench_commands(app));
  commands.emplace_back("demo", mgtool::add_demo_command(app));
  const auto build = mgtool::add_build_commands(app);  // build and distance
  commands.emplace_back("build", build);
  commands.emplace_back("distance", build);
  commands.emplace_back("eval", mgtool::add_eval_command(app));
  commands.emplace_back("play", mgtool::add_play_command(app));
  commands.emplace_back("settings", mgtool::add_settings_command(app));
  commands.emplace_back("devices", mgtool::add_devices_command(app));
  commands.emplace_back("hid", mgtool::add_hid_commands(app));
  commands.emplace_back("live", mgtool::add_live_command(app));
  commands.emplace_back("record", mgtool::add_record_command(app));
  commands.emplace_back("review", mgtool::add_review_command(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (auto& [sub, action] : commands)
      if (app.got_subcommand(sub)) return action();
  } catch (const mg::Cancelled&) {
    std::fprintf(stderr, "cancelled: nothing was written\n");
    return 130;
  } catch (const mg::ParseError& e) {
    std::fprintf(stderr, "%s\n", mg::text::sanitize_utf8(e.what()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "error: out of memory (nothing was written); the inputs or settings ask for more than this "
                 "machine has\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", mg::text::sanitize_utf8(e.what()).c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // setting up the commands failed (out of memory)
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
