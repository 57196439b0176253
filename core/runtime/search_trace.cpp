#include "core/runtime/search_trace.h"

#include <cmath>

#include "core/base/index.h"

namespace mg {
namespace {

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

// Where a database frame is: its take's name and the frame of that take.
void place(nlohmann::ordered_json& o, const Database& db, int frame) {
  if (frame < 0 || frame >= db.frames) return;
  const auto& take = db.takes[ix(db.take_of(frame))];
  o["take"] = take.name;
  o["take_frame"] = frame - take.first;
}

}  // namespace

nlohmann::ordered_json trace_record(const MotionGraph& graph, const Database& db, const PlayedFrame& f, int t) {
  nlohmann::ordered_json r;
  r["t"] = t;
  r["time_s"] = t / db.rate_hz;
  r["frame"] = f.frame;
  place(r, db, f.frame);
  r["clip"] = f.clip;
  r["labels"] = f.clip >= 0 ? graph.edge(f.clip).labels : std::vector<std::string>{};
  r["rule"] = to_string(f.why.rule);
  if (f.left_by >= 0) r["left_by"] = f.left_by;
  r["d_min"] = number(f.d_min);
  r["threshold"] = f.threshold;
  r["rival"] = number(f.why.rival);
  r["rest"] = number(f.why.rest);
  if (f.why.margin > 0) r["margin"] = f.why.margin;
  r["streak"] = f.why.streak;
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (int k = 0; k < f.why.count; ++k) {
    const TraceCandidate& c = f.why.top[ix(k)];
    nlohmann::ordered_json o{{"way", c.way}, {"clip", c.clip}, {"frame", c.frame}};
    place(o, db, c.frame);
    o["labels"] = c.clip >= 0 ? graph.edge(c.clip).labels : std::vector<std::string>{};
    o["d"] = number(c.d);
    // Against what the best had to beat: under the margin factor it would start.
    o["ratio_to_rival"] =
        std::isfinite(f.why.rival) && f.why.rival > 0 ? number(c.d / f.why.rival) : nlohmann::ordered_json(nullptr);
    candidates.push_back(std::move(o));
  }
  r["candidates"] = std::move(candidates);
  return r;
}

std::string search_trace_json(const MotionGraph& graph, const Database& db, const Playback& playback,
                              const TraceSource& source) {
  nlohmann::ordered_json head{{"format", kTraceFormat},
                              {"version", 1},
                              {"graph", source.graph},
                              {"sensor", source.sensor},
                              {"mode", source.mode},
                              {"rate_hz", db.rate_hz},
                              {"frames", playback.walk.size()},
                              {"candidates_kept", kTraceCandidates}};
  std::string out = head.dump();
  out.pop_back();  // the closing brace: the records follow, one a line
  out += ",\n\"records\": [\n";
  for (std::size_t t = 0; t < playback.walk.size(); ++t) {
    out += trace_record(graph, db, playback.walk[t], static_cast<int>(t)).dump();
    out += t + 1 < playback.walk.size() ? ",\n" : "\n";
  }
  out += "]}\n";
  return out;
}

}  // namespace mg
