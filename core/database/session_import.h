#pragma once
// Importing takes into a project from files and folders, as the editor's File > Import takes
// does: every file is told apart by its content (import.h), motion files become takes, and each
// accelerometer CSV is paired with the motion file whose name it carries (a Vicon session
// folder: walk_01.c3d with walk_01.accel.csv or walk_01_accel.csv). What cannot be paired or is
// no take is listed with the reason, never dropped silently.
//
// Planning looks at names and the first bytes only (fast, on any thread); import_item then
// reads a planned take in full, which is what a worker does, one item at a time.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/database/project.h"

namespace mg {

/// One take to import: a motion file, the skeleton an AMC needs, the sensor CSV paired with it.
struct ImportItem {
  std::string name;                ///< the take's name: its file name up to the first '.'
  std::filesystem::path motion;    ///< BVH, AMC, C3D or Nexus CSV
  std::filesystem::path skeleton;  ///< the ASF of an AMC (empty: none found, the import says so)
  std::filesystem::path sensor;    ///< the accelerometer CSV paired by name (empty: none)
};

/// A file that is not imported, and why ("a link: not followed", "the skeleton of 07_05.amc").
struct SkippedFile {
  std::filesystem::path path;
  std::string why;
};

struct ImportPlan {
  std::vector<ImportItem> items;
  /// Accelerometer CSVs whose name fits no motion file, fits two equally well, or whose motion
  /// file already has one: listed for the user, who can attach them to a take by hand.
  std::vector<std::filesystem::path> unpaired_sensors;
  std::vector<SkippedFile> skipped;
};

/// At most this many files are looked at in one import (folders included): a folder tree
/// larger than any session is refused rather than walked for minutes.
inline constexpr std::size_t kMaxImportFiles = 20000;

/// Plans the import of `paths` (files, and folders walked recursively without following links)
/// into `project`: take names already in the project, or given twice, get a suffix (_2, _3...);
/// files the project already holds (a take's motion or sensor file) are skipped. Hidden files
/// and folders (a name starting with '.') are passed over. Throws InvalidArgument when
/// the files exceed kMaxImportFiles.
ImportPlan plan_import(const std::vector<std::filesystem::path>& paths, const Project& project);

/// Reads one planned take in full (motion, skeleton, sensor) and makes its project entry, with
/// the sensors' stream names (sites empty: the user sets them). Throws ParseError naming the
/// file and the place when it does not read.
std::pair<Take, TakeEntry> import_item(const ImportItem& item);

/// "walk_01" from "walk_01.accel.csv": the file name up to its first '.'.
std::string take_key(const std::filesystem::path& file);

}  // namespace mg
