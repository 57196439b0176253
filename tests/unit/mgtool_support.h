#pragma once
// Running mgtool as users do, for the CLI tests: real files in, its output and exit status out.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>

namespace mg::test {

struct ToolRun {
  int status = -1;
  std::string out;
};

// Runs a shell command line, its stderr with its stdout.
inline ToolRun run_command(const std::string& command) {
  ToolRun r;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

inline ToolRun run(const std::string& args) { return run_command(std::string(MGTOOL_PATH) + " " + args); }

// The demo performer as a project (no shared data needed).
inline std::string demo_project(const std::filesystem::path& dir) {
  EXPECT_EQ(run("demo " + (dir / "demo").string()).status, 0);
  const std::string proj = (dir / "demo.mgproj").string();
  EXPECT_EQ(run("project create " + proj + " --manifest " + (dir / "demo" / "manifest.csv").string()).status, 0);
  return proj;
}

// The demo project's graph, built at the 4 % threshold (quick): dir/NAME.
inline std::filesystem::path demo_graph(const std::filesystem::path& dir, const std::string& project,
                                        const std::string& name = "demo.mggraph") {
  const auto graph = dir / name;
  const ToolRun r = run("build " + project + " -o " + graph.string() + " --threshold 4%");
  EXPECT_EQ(r.status, 0) << r.out;
  return graph;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace mg::test
