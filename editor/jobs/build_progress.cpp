#include "editor/jobs/build_progress.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/base/index.h"

namespace mg::editor {

BuildProgress::BuildProgress(bool graph_too) {
  // Shares of a build's time: from `mgtool bench build` (docs/performance.md), the distance is
  // most of it and every stage after it under a tenth; reading the takes varies with the files.
  stages_ = {{"takes", "Reading the takes"}, {"distance", "Frame distances"}};
  weights_ = graph_too ? std::vector<double>{0.2, 0.7} : std::vector<double>{0.25, 0.75};
  if (graph_too) {
    const char* rest[][2] = {{"candidates", "Candidate transitions"},
                             {"graph", "Clips and transitions"},
                             {"prune", "Pruning"},
                             {"merge", "Merging similar nodes"},
                             {"default", "Default-pose rings"}};
    for (const auto& r : rest) {
      stages_.push_back({r[0], r[1]});
      weights_.push_back(0.1 / 5);
    }
  }
}

int BuildProgress::running() const {
  for (std::size_t s = 0; s < stages_.size(); ++s)
    if (stages_[s].state == State::running) return static_cast<int>(s);
  return -1;
}

void BuildProgress::tick(double now_s) {
  now_s_ = std::max(now_s_, now_s);
  if (const int r = running(); r >= 0) stages_[ix(r)].seconds = now_s_ - stages_[ix(r)].started_s;
}

void BuildProgress::report(std::string_view stage, double fraction, double now_s) {
  tick(now_s);
  const auto it = std::find_if(stages_.begin(), stages_.end(), [&](const Stage& s) { return s.id == stage; });
  const bool finished = stage == "done";
  if (it == stages_.end() && !finished) return;
  const auto at = finished ? stages_.size() : static_cast<std::size_t>(it - stages_.begin());
  for (std::size_t s = 0; s < at; ++s)
    if (stages_[s].state != State::done) {
      if (stages_[s].state == State::waiting) stages_[s].started_s = now_s_;  // skipped: took no time
      stages_[s].seconds = now_s_ - stages_[s].started_s;
      stages_[s].state = State::done;
      stages_[s].fraction = 1;
    }
  if (finished) return;
  Stage& s = stages_[at];
  if (s.state != State::running) {
    s.state = State::running;
    s.started_s = now_s_;
  }
  s.fraction = std::clamp(fraction, 0.0, 1.0);
  s.seconds = now_s_ - s.started_s;
}

std::optional<double> BuildProgress::left_s() const {
  const int r = running();
  if (r < 0) return std::nullopt;
  const Stage& s = stages_[ix(r)];
  if (s.fraction < 0.02 || s.seconds < 0.5) return std::nullopt;
  return s.seconds * (1 - s.fraction) / s.fraction;
}

double BuildProgress::overall() const {
  double sum = 0;
  for (std::size_t s = 0; s < stages_.size(); ++s)
    sum += weights_[s] * (stages_[s].state == State::done      ? 1.0
                          : stages_[s].state == State::running ? stages_[s].fraction
                                                               : 0.0);
  return std::clamp(sum, 0.0, 1.0);
}

std::string BuildProgress::duration(double seconds) {
  if (!(seconds >= 1)) return "under a second";
  const long long whole = std::llround(seconds);
  if (whole < 60) return fmt::format("about {} s", whole);
  const long long minutes = whole / 60;
  if (minutes < 60) return fmt::format("about {} min {} s", minutes, whole % 60);
  return fmt::format("about {} h {} min", minutes / 60, minutes % 60);
}

}  // namespace mg::editor
