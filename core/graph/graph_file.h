#pragma once
// The .mggraph file: a motion graph as versioned, human-readable JSON. Every node and edge is
// listed with its id (its index), including removed ones with the reason, so a graph reloads
// exactly as it was saved, and what pruning or the user removed stays inspectable.
// Frames are global database frames; the takes (name, first frame, frame count), the rate and
// the points are stored so a graph can be checked against the project it is used with.
#include <filesystem>
#include <string>

#include "core/graph/motion_graph.h"

namespace mg {

constexpr int kGraphFormatVersion = 1;

std::string graph_to_json(const MotionGraph& g);
/// Throws ParseError naming `file` (and the byte for JSON syntax errors, the element otherwise).
MotionGraph graph_from_json(const std::string& text, const std::string& file);

MotionGraph load_graph(const std::filesystem::path& path);
/// Written to a temporary file and renamed, so a failed save leaves the old file whole.
void save_graph(const MotionGraph& g, const std::filesystem::path& path);

}  // namespace mg
