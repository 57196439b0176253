#pragma once
// A recorded sensor stream played through a graph: the search, step by step in real-time
// order, and the synthesized motion. What mgtool play writes and the editor's playback shows.
#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "core/runtime/local_search.h"
#include "core/runtime/synthesizer.h"
#include "core/sensors/live_input.h"

namespace mg {

struct PlayedFrame {
  int clip = -1, node = -1, frame = -1;  ///< clip playing, the node it ends at, database frame shown
  double d_min = 0, threshold = 0;
  int left_by = -1;  ///< the clip is left through this edge after this frame (-1: it plays on)
  SearchWhy why;     ///< why the search did what it did (the trace)
};

struct Playback {
  std::vector<PlayedFrame> walk;  ///< one per input frame
  std::optional<Skeleton> skeleton;
  std::optional<Motion> motion;  ///< one frame per input frame; empty when not synthesized
  LiveFrames input;              ///< the stream played (the trace shows it against the clips')
};

/// Runs the search the settings name over every frame of `input` and, when `synthesize`, the
/// Synthesizer over what it shows. `progress(done, total)` is called every 256 frames and may return false to cancel
/// (throws Cancelled). Throws InvalidArgument when the input's sites are not the database's.
Playback play_stream(const MotionGraph& graph, const Database& db, const LiveFrames& input,
                     const SearchSettings& settings = {}, bool synthesize = true,
                     const std::function<bool(int, int)>& progress = {});

/// The streams of `sensors` for each of `sites`, in that order: the one whose site or name is
/// the site (or whose name starts with it); a single sensor feeds a single site of another name
/// when `site` is empty or that site. Throws InvalidArgument naming the missing site.
std::vector<SensorStream> streams_for_sites(const std::vector<SensorStream>& sensors,
                                            const std::vector<std::string>& sites, const std::string& site = {});

}  // namespace mg
