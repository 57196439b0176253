#pragma once
// Batch import: a CSV manifest with one take per row. Required columns: take, motion; optional:
// action (labels the whole take), labels (frame ranges instead, "name:begin-end;..." in the
// motion file's frames, end exclusive), sensor, sensor_site (empty: each sensor's column prefix).
// Every other column (subject, trial, ...) is kept as take metadata. Paths are relative to the
// manifest's folder.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/database/import.h"

namespace mg {

struct ManifestRow {
  std::int64_t line = 0;
  std::string take;
  std::string action;
  std::filesystem::path motion;  ///< resolved against the manifest folder
  std::filesystem::path sensor;  ///< empty if none
  std::string sensor_site;
  std::vector<Label> labels;  ///< from the labels column; empty: the action covers the take
  std::map<std::string, std::string> metadata;
};

std::vector<ManifestRow> parse_manifest(std::string_view text, const std::string& file,
                                        const std::filesystem::path& base_dir);
std::vector<ManifestRow> read_manifest(const std::filesystem::path& path);

/// Imports one row's motion and sensor, labels the take with its action and copies metadata.
Take import_manifest_row(const ManifestRow& row, const ImportOptions& options = {});

/// Imports every row. `progress(done, total)` is called after each take and may return false to
/// cancel (then the takes read so far are returned).
std::vector<Take> import_manifest(const std::filesystem::path& path, const ImportOptions& options = {},
                                  const std::function<bool(std::size_t, std::size_t)>& progress = {});

}  // namespace mg
