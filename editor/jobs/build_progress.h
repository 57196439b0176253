#pragma once
// What the build dialog shows of a build under way: every stage in order, the one running with
// its fraction done and an estimate of the time it has left, those over with the time they
// took. Fed the job's progress reports and the wall clock; no Qt, so a test can drive it with
// made-up times.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mg::editor {

class BuildProgress {
 public:
  enum class State { waiting, running, done };
  struct Stage {
    std::string id;     ///< as the build reports it: "takes", "distance", ...
    std::string title;  ///< for people: "Reading the takes", ...
    State state = State::waiting;
    double fraction = 0;   ///< of this stage, while running
    double started_s = 0;  ///< clock time it began
    double seconds = 0;    ///< how long it ran (so far, while running)
  };

  /// The stages of a build of the graph (`graph_too` false: the takes and the distances only,
  /// what a graph read from its file needs).
  explicit BuildProgress(bool graph_too = true);

  /// A report of the job: `stage` is at `fraction` at clock time `now_s`. Stages before it are
  /// over; a stage not in the list is ignored. "done" ends the last one.
  void report(std::string_view stage, double fraction, double now_s);
  /// Brings the running stage's time up to `now_s` (for stages that report only their start).
  void tick(double now_s);

  const std::vector<Stage>& stages() const { return stages_; }
  /// The running stage, or -1.
  int running() const;
  /// Seconds the running stage has left at its rate so far: none until it is 2 % in and has run
  /// for half a second (earlier rates say little), nor for a stage that reports no fraction.
  std::optional<double> left_s() const;
  /// Of the whole build, weighted by what the stages usually take (the takes and the distances
  /// are most of it).
  double overall() const;
  /// "about 2 min 10 s", "about 40 s", "under a second".
  static std::string duration(double seconds);

 private:
  std::vector<Stage> stages_;
  std::vector<double> weights_;  ///< share of the whole build per stage, summing to 1
  double now_s_ = 0;
};

}  // namespace mg::editor
