#pragma once
// The .mggraph file: a motion graph with every node and edge (its id is its index), removed
// ones included with the reason, so a graph reloads exactly as it was saved and what pruning or
// the user removed stays inspectable. Frames are global database frames; the takes (name, first
// frame, frame count), the rate and the points are stored so a graph can be checked against the
// project it is used with.
//
// Version 2 (written): a JSON header (as version 1's, with the rings, the element counts, the
// removed counts per reason and the list of columns), a NUL byte, then the nodes and edges as
// zstd-packed columns of numbers (packed_column.h). Version 1 (read, and written by
// graph_to_json as the text form for diffs and tests): one JSON object per element.
// docs/file-formats.md describes both.
#include <filesystem>
#include <string>
#include <string_view>

#include "core/graph/motion_graph.h"

namespace mg {

constexpr int kGraphFormatVersion = 2;

/// The version-1 text form: readable JSON, one element per line.
std::string graph_to_json(const MotionGraph& g);
/// Reads the version-1 text form. Throws ParseError naming `file` (and the byte for JSON syntax
/// errors, the element otherwise).
MotionGraph graph_from_json(const std::string& text, const std::string& file);

/// The version-2 file: what save_graph writes.
std::string serialise_graph(const MotionGraph& g);
/// Reads a graph file of either version. Throws ParseError naming `file` and the part (the
/// header, a column, or the element) that is wrong.
MotionGraph parse_graph(std::string_view bytes, const std::string& file);

MotionGraph load_graph(const std::filesystem::path& path);
/// Written to a temporary file and renamed, so a failed save leaves the old file whole.
void save_graph(const MotionGraph& g, const std::filesystem::path& path);

}  // namespace mg
