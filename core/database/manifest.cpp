#include "core/database/manifest.h"

#include <fmt/format.h>
#include <set>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/index.h"
#include "core/base/limits.h"
#include "core/base/text.h"

namespace mg {

std::vector<ManifestRow> parse_manifest(std::string_view text_in, const std::string& file,
                                        const std::filesystem::path& base_dir) {
  text_in = text::strip_utf8_bom(text_in);
  text::LineReader lines(text_in);
  std::string_view line;
  auto fail = [&](const std::string& msg) { throw ParseError(file, FileLocation::at_line(lines.line_number()), msg); };
  if (!lines.next(line)) throw ParseError(file, FileLocation::at_line(1), "empty manifest, expected a header line");
  std::vector<std::string> header = text::split_csv(line);
  for (auto& h : header) h = text::to_lower(h);
  auto col = [&](const char* name) -> int {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  };
  const int c_take = col("take"), c_motion = col("motion"), c_action = col("action"), c_sensor = col("sensor"),
            c_site = col("sensor_site"), c_labels = col("labels");
  if (c_take < 0 || c_motion < 0) fail("manifest header must name the columns 'take' and 'motion'");
  if (header.size() > kMaxManifestColumns)
    fail(fmt::format("the header names {} columns, more than a manifest may have ({})", header.size(),
                     kMaxManifestColumns));
  std::vector<ManifestRow> rows;
  std::set<std::string> names;
  while (lines.next(line)) {
    if (text::trim(line).empty()) continue;
    const auto cells = text::split_csv(line);
    if (cells.size() != header.size())
      fail(fmt::format("row has {} cells, the header names {} columns", cells.size(), header.size()));
    if (rows.size() == kMaxTakes) fail(fmt::format("more than {} takes in one manifest; split it", kMaxTakes));
    ManifestRow r;
    r.line = lines.line_number();
    auto get = [&](int c) { return c < 0 ? std::string() : text::sanitize_utf8(cells[ix(c)]); };
    r.take = get(c_take);
    if (r.take.empty()) fail("empty 'take' cell");
    if (!names.insert(r.take).second) fail(fmt::format("take '{}' is listed twice", r.take));
    r.action = get(c_action);
    const std::string motion = get(c_motion);
    if (motion.empty()) fail(fmt::format("take '{}' has no motion file", r.take));
    r.motion = base_dir / motion;
    const std::string sensor = get(c_sensor);
    if (!sensor.empty()) r.sensor = base_dir / sensor;
    r.sensor_site = get(c_site);
    const std::string labels = get(c_labels);
    for (std::size_t pos = 0; pos < labels.size();) {
      std::size_t end = labels.find(';', pos);
      if (end == std::string::npos) end = labels.size();
      const std::string item = labels.substr(pos, end - pos);
      pos = end + 1;
      if (text::trim(item).empty()) continue;
      const auto colon = item.rfind(':'), dash = item.rfind('-');
      const auto b = colon != std::string::npos && dash != std::string::npos && dash > colon
                         ? text::to_int(std::string_view(item).substr(colon + 1, dash - colon - 1))
                         : std::nullopt;
      const auto e = b ? text::to_int(std::string_view(item).substr(dash + 1)) : std::nullopt;
      if (!b || !e || *b < 0 || *e < *b || *e > kMaxLabelFrame || colon == 0)
        fail(fmt::format("label '{}': expected name:begin-end with frames begin <= end", item));
      r.labels.push_back({item.substr(0, colon), static_cast<int>(*b), static_cast<int>(*e)});
    }
    for (std::size_t i = 0; i < header.size(); ++i) {
      const int ii = static_cast<int>(i);
      if (ii == c_take || ii == c_motion || ii == c_action || ii == c_sensor || ii == c_site || ii == c_labels)
        continue;
      r.metadata[header[i]] = text::sanitize_utf8(cells[i]);
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

std::vector<ManifestRow> read_manifest(const std::filesystem::path& path) {
  const auto base = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  return parse_file(path, [&](const std::string& text) { return parse_manifest(text, path.string(), base); });
}

Take import_manifest_row(const ManifestRow& row, const ImportOptions& options) {
  Take t = import_take(row.motion, options);
  t.name = row.take;
  if (!row.sensor.empty()) {
    ImportOptions so = options;
    so.sensor_site = row.sensor_site;
    attach_sensor_file(t, row.sensor, so);
  }
  if (!row.labels.empty()) {
    for (const Label& l : row.labels) {
      if (l.end > t.frames())
        throw ParseError(row.motion.string(), {},
                         fmt::format("label '{}' ends at frame {}, the take has {}", l.name, l.end, t.frames()));
      t.labels.push_back(l);
    }
  } else if (!row.action.empty()) {
    t.labels.push_back({row.action, 0, t.frames()});
  }
  t.metadata.insert(row.metadata.begin(), row.metadata.end());
  if (!row.action.empty()) t.metadata["action"] = row.action;
  return t;
}

std::vector<Take> import_manifest(const std::filesystem::path& path, const ImportOptions& options,
                                  const std::function<bool(std::size_t, std::size_t)>& progress) {
  const auto rows = read_manifest(path);
  std::vector<Take> takes;
  takes.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    try {
      takes.push_back(import_manifest_row(rows[i], options));
    } catch (const ParseError& e) {
      // Name the manifest row too: the user needs both places.
      throw ParseError(path.string(), FileLocation::at_line(rows[i].line),
                       fmt::format("take '{}': {}", rows[i].take, e.what()));
    }
    if (progress && !progress(i + 1, rows.size())) break;
  }
  return takes;
}

}  // namespace mg
