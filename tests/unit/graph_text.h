#pragma once
// A graph file as the tests read it: its header (parsed here, independently of the reader) and
// its elements as the version-1 text form (one JSON object per node and edge).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "core/base/file.h"
#include "core/graph/graph_file.h"

namespace mg::test {

/// The JSON header of a graph file of either version (version 2: the text before its NUL byte).
inline nlohmann::json graph_file_header(const std::filesystem::path& p) {
  const std::string bytes = read_file(p);
  return nlohmann::json::parse(bytes.substr(0, bytes.find('\0')));
}

/// The whole graph of a file as version-1 JSON: nodes, edges and rings as objects.
inline nlohmann::json graph_file_text(const std::filesystem::path& p) {
  return nlohmann::json::parse(graph_to_json(load_graph(p)));
}

}  // namespace mg::test
