#include "core/database/session_import.h"

#include <algorithm>
#include <map>
#include <set>
#include <system_error>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/database/import.h"

namespace mg {

namespace fs = std::filesystem;

namespace {

fs::path normal(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

bool hidden(const fs::path& p) {
  const std::string n = p.filename().string();
  return !n.empty() && n.front() == '.';
}

// Every regular file under `paths`, in name order per folder; links inside folders and other
// non-files are listed as skipped. A link given by name is what the user chose: it is read.
std::vector<fs::path> collect(const std::vector<fs::path>& paths, std::vector<SkippedFile>& skipped) {
  std::vector<fs::path> files;
  const auto check_count = [](std::size_t n) {
    if (n > kMaxImportFiles)
      throw InvalidArgument(
          fmt::format("more than {} files to import: choose the session folders, not a whole disk", kMaxImportFiles));
  };
  const auto add = [&](const fs::path& f) {
    check_count(files.size() + 1);
    files.push_back(normal(f));
  };
  for (const fs::path& p : paths) {
    std::error_code ec;
    const auto st = fs::status(p, ec);
    if (ec || !fs::exists(st)) {
      skipped.push_back({normal(p), "no such file"});
      continue;
    }
    if (fs::is_regular_file(st)) {
      add(p);
      continue;
    }
    if (!fs::is_directory(st)) {
      skipped.push_back({normal(p), "not a regular file"});
      continue;
    }
    std::vector<fs::path> found;
    fs::recursive_directory_iterator it(p, fs::directory_options::skip_permission_denied, ec), end;
    for (; !ec && it != end; it.increment(ec)) {
      const fs::directory_entry& e = *it;
      if (hidden(e.path())) {  // .DS_Store, .git and the like
        if (e.is_directory(ec) && !e.is_symlink(ec)) it.disable_recursion_pending();
        continue;
      }
      if (e.is_symlink(ec)) {
        skipped.push_back({normal(e.path()), "a link inside a folder: not followed"});
        continue;
      }
      if (e.is_directory(ec)) continue;
      if (!e.is_regular_file(ec)) {
        skipped.push_back({normal(e.path()), "not a regular file"});
        continue;
      }
      found.push_back(e.path());
      check_count(files.size() + found.size());
    }
    if (ec) skipped.push_back({normal(p), fmt::format("the folder could not be read to the end: {}", ec.message())});
    std::sort(found.begin(), found.end());
    for (const auto& f : found) add(f);
  }
  return files;
}

// Whether the sensor key `s` names the motion key `m`: equal, or m followed by a separator.
bool names(const std::string& s, const std::string& m) {
  if (s == m) return true;
  return s.size() > m.size() && s.compare(0, m.size(), m) == 0 &&
         std::string("_-. ").find(s[m.size()]) != std::string::npos;
}

}  // namespace

std::string take_key(const fs::path& file) {
  const std::string n = file.filename().string();
  const auto dot = n.find('.', 1);
  return dot == std::string::npos ? n : n.substr(0, dot);
}

ImportPlan plan_import(const std::vector<fs::path>& paths, const Project& project) {
  ImportPlan plan;
  const std::vector<fs::path> files = collect(paths, plan.skipped);
  std::map<fs::path, std::string> in_project, sensor_of;
  for (const auto& t : project.takes) {
    in_project[normal(t.motion)] = t.name;
    if (!t.sensor.empty()) sensor_of[normal(t.sensor)] = t.name;
  }

  std::vector<std::pair<fs::path, FileFormat>> motions;
  std::vector<fs::path> sensors, skeletons;
  std::set<fs::path> seen;
  for (const fs::path& f : files) {
    if (!seen.insert(f).second) continue;  // given twice (a file and its folder)
    if (const auto it = in_project.find(f); it != in_project.end()) {
      plan.skipped.push_back({f, fmt::format("already in the project as take '{}'", it->second)});
      continue;
    }
    if (const auto it = sensor_of.find(f); it != sensor_of.end()) {
      plan.skipped.push_back({f, fmt::format("already the sensor file of take '{}'", it->second)});
      continue;
    }
    FileFormat format = FileFormat::unknown;
    try {
      format = detect_format(f);
    } catch (const std::exception& e) {
      plan.skipped.push_back({f, e.what()});
      continue;
    }
    switch (format) {
      case FileFormat::bvh:
      case FileFormat::amc:
      case FileFormat::c3d:
      case FileFormat::nexus_csv:
        motions.emplace_back(f, format);
        break;
      case FileFormat::accel_csv:
        sensors.push_back(f);
        break;
      case FileFormat::asf:
        skeletons.push_back(f);
        break;
      case FileFormat::manifest:
        plan.skipped.push_back({f, "a manifest: `mgtool project create --manifest` makes a project of it"});
        break;
      case FileFormat::unknown:
        plan.skipped.push_back({f, "not a motion, skeleton or accelerometer file this program reads"});
        break;
    }
  }

  // Names: the file's key, made unique against the project and the other new takes.
  std::set<std::string> names_taken;
  for (const auto& t : project.takes) names_taken.insert(t.name);
  std::set<fs::path> skeletons_used;
  for (const auto& [m, format] : motions) {
    ImportItem item;
    item.motion = m;
    const std::string key = take_key(m);
    item.name = key;
    for (int n = 2; names_taken.count(item.name); ++n) item.name = fmt::format("{}_{}", key, n);
    names_taken.insert(item.name);
    if (format == FileFormat::amc)
      if (const auto asf = find_skeleton_for(m)) {
        item.skeleton = normal(*asf);
        skeletons_used.insert(item.skeleton);
      }
    plan.items.push_back(std::move(item));
  }
  for (const fs::path& a : skeletons)
    if (!skeletons_used.count(a)) plan.skipped.push_back({a, "a skeleton that no motion file here uses"});

  // Sensors: the motion whose key the sensor's name carries, the longest such key; in the
  // sensor's own folder first. Two motions of the same key (walk_01.c3d and walk_01.bvh) leave
  // it unpaired, as does a motion that already has a sensor.
  for (const fs::path& s : sensors) {
    const std::string key = take_key(s);
    const auto best_in = [&](bool same_folder) {
      std::vector<std::size_t> best;
      std::size_t best_len = 0;
      for (std::size_t i = 0; i < plan.items.size(); ++i) {
        const ImportItem& item = plan.items[i];
        if (same_folder && item.motion.parent_path() != s.parent_path()) continue;
        const std::string mk = take_key(item.motion);
        if (!names(key, mk)) continue;
        if (mk.size() > best_len) best.clear(), best_len = mk.size();
        if (mk.size() == best_len) best.push_back(i);
      }
      return best;
    };
    auto best = best_in(true);
    if (best.empty()) best = best_in(false);
    if (best.size() == 1 && plan.items[best.front()].sensor.empty())
      plan.items[best.front()].sensor = s;
    else
      plan.unpaired_sensors.push_back(s);
  }
  return plan;
}

std::pair<Take, TakeEntry> import_item(const ImportItem& item) {
  ImportOptions o;
  if (!item.skeleton.empty()) o.skeleton = item.skeleton;
  Take t = import_take(item.motion, o);
  t.name = item.name;
  if (!item.sensor.empty()) attach_sensor_file(t, item.sensor, o);
  TakeEntry e = entry_of_import(t, item.name, item.motion, item.sensor);
  return {std::move(t), std::move(e)};
}

}  // namespace mg
