#pragma once
// The search trace of a playback: one record per input frame telling why the search did what
// it did (the clip shown, the rule that fired, the best candidates with their distances and
// how they stood against the rival), as JSON. `mgtool play --trace` writes it; the editor's
// rewind view shows the same records. Format: docs/file-formats.md, "Search trace".
#include <string>

#include <nlohmann/json.hpp>

#include "core/database/database.h"
#include "core/graph/motion_graph.h"
#include "core/runtime/playback.h"

namespace mg {

inline constexpr const char* kTraceFormat = "motion-graph-studio.search-trace";

/// What the trace says it is of.
struct TraceSource {
  std::string graph, sensor, mode;
};

/// One frame's record (`t`: the input frame).
nlohmann::ordered_json trace_record(const MotionGraph& graph, const Database& db, const PlayedFrame& f, int t);

/// The whole trace: a header (format, source, rate, frames, the rule names) and `records`, one
/// per frame of the playback, written one record a line.
std::string search_trace_json(const MotionGraph& graph, const Database& db, const Playback& playback,
                              const TraceSource& source);

}  // namespace mg
