// mgtool demo OUT_DIR: writes the built-in demo performer as ordinary files.
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/mgtool/commands.h"
#include "core/demo/demo.h"

namespace mgtool {

Action add_demo_command(CLI::App& app) {
  struct Args {
    std::string out;
    std::uint64_t seed = 1;
    int repetitions = 5;
    bool json = false, split = false, force = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("demo", "Write the built-in demo performer (BVH, accelerometer CSV, manifest)");
  c->add_option("OUT_DIR", a->out, "folder to write into (created if missing)")->required();
  c->add_option("--seed", a->seed, "random seed (the demo is deterministic for a seed)");
  c->add_option("--repetitions", a->repetitions, "repetitions per action (default 5)")->check(CLI::Range(1, 100));
  c->add_flag("--split", a->split, "one take per repetition, with a repetition column (for mgtool eval)");
  c->add_flag("--force", a->force, "replace files in OUT_DIR that differ from the demo's (an edited manifest)");
  c->add_flag("--json", a->json, "print JSON");
  return [a]() {
    mg::demo::DemoOptions o;
    o.seed = a->seed;
    o.repetitions = a->repetitions;
    o.split_repetitions = a->split;
    o.replace_changed = a->force;
    const auto manifest = mg::demo::write_demo(a->out, o);
    const std::size_t takes =
        mg::demo::action_names().size() * (a->split ? static_cast<std::size_t>(a->repetitions) : 1) +
        mg::demo::default_pose_names().size();
    if (a->json)
      fmt::print("{}\n", nlohmann::json{{"manifest", manifest.string()}, {"takes", takes}}.dump(2));
    else
      fmt::print("{}: {} takes ({} actions x {} repetitions, {} default poses)\n", manifest.string(), takes,
                 mg::demo::action_names().size(), a->repetitions, mg::demo::default_pose_names().size());
    return 0;
  };
}

}  // namespace mgtool
