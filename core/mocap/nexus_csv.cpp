#include "core/mocap/nexus_csv.h"

#include <fmt/format.h>
#include <cmath>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/limits.h"
#include "core/base/text.h"
#include "core/math/units.h"

namespace mg {
namespace {

bool is_section_title(std::string_view line) {
  const auto cells = text::split_csv(line);
  if (cells.empty() || cells[0].empty()) return false;
  for (std::size_t i = 1; i < cells.size(); ++i)
    if (!cells[i].empty()) return false;
  return !text::to_double(cells[0]).has_value();
}

bool blank(std::string_view line) {
  for (char c : line)
    if (c != ',' && c != ' ' && c != '\t') return false;
  return true;
}

}  // namespace

bool looks_like_nexus_csv(std::string_view t) {
  text::LineReader r(t);
  std::string_view line;
  if (!r.next(line)) return false;
  const auto cells = text::split_csv(line);
  if (cells.empty()) return false;
  const std::string_view first = text::strip_utf8_bom(cells[0]);
  return text::iequals(first, "Trajectories") || text::iequals(first, "Devices");
}

NexusData parse_nexus_csv(std::string_view text_in, const std::string& file) {
  text_in = text::strip_utf8_bom(text_in);
  text::LineReader lines(text_in);
  std::string_view line;
  auto fail = [&](const std::string& msg) { throw ParseError(file, FileLocation::at_line(lines.line_number()), msg); };
  NexusData out;
  bool any_section = false;
  while (lines.next(line)) {
    if (blank(line)) continue;
    if (!is_section_title(line)) fail("expected a section title such as 'Trajectories' or 'Devices'");
    const std::string title = text::split_csv(line)[0];
    any_section = true;
    if (!lines.next(line)) fail("file ends after the section title, expected the rate line");
    const auto rate_cells = text::split_csv(line);
    const auto rate = text::to_double(rate_cells[0]);
    if (!rate || !(*rate >= kMinCaptureRateHz && *rate <= kMaxCaptureRateHz))
      fail(fmt::format("expected the sampling rate in Hz ({} to {})", kMinCaptureRateHz, kMaxCaptureRateHz));
    if (!lines.next(line)) fail("file ends after the rate line, expected the names line");
    const auto names = text::split_csv(line);
    if (!lines.next(line)) fail("file ends after the names line, expected 'Frame,Sub Frame,...'");
    const auto comps = text::split_csv(line);
    if (comps.size() < 2 || !text::iequals(comps[0], "Frame"))
      fail("expected the component line to start with 'Frame,Sub Frame'");
    const std::size_t ncols = comps.size();
    const bool traj = text::iequals(title, "Trajectories");
    const bool dev = text::iequals(title, "Devices");
    if (traj && out.has_trajectories) fail("a second Trajectories section");
    if (traj && (ncols - 2) % 3 != 0)
      fail(fmt::format("expected X,Y,Z triples after 'Frame,Sub Frame', found {} columns", ncols - 2));
    if (!lines.next(line)) fail("file ends after the component line, expected the units line");
    const auto units = text::split_csv(line);

    MarkerSet ms;
    NexusDevices devices;
    double to_m = 1e-3;
    if (traj) {
      for (std::size_t c = 2; c < ncols; c += 3) {
        std::string n = c < names.size() ? text::sanitize_utf8(names[c]) : std::string();
        if (n.empty()) n = fmt::format("M{:03}", (c - 2) / 3 + 1);
        ms.names.push_back(n);
      }
      if (ncols > 2) {
        const std::string u = units.size() > 2 ? units[2] : "mm";
        const auto m = length_unit_metres(u);
        if (!m) fail(fmt::format("unknown length unit '{}' in the units line", text::sanitize_utf8(u)));
        to_m = *m;
      }
      ms.rate_hz = *rate;
    } else if (dev) {
      devices.rate_hz = *rate;
      std::string device;
      for (std::size_t c = 2; c < ncols; ++c) {
        if (c < names.size() && !names[c].empty()) device = text::sanitize_utf8(names[c]);
        devices.channels.push_back(device.empty() ? text::sanitize_utf8(comps[c])
                                                  : device + " - " + text::sanitize_utf8(comps[c]));
        devices.units.push_back(c < units.size() ? text::sanitize_utf8(units[c]) : std::string());
      }
    } else {
      out.skipped_sections.push_back(text::sanitize_utf8(title));
    }

    bool first_row = true;
    while (lines.next(line)) {
      if (blank(line)) break;
      const auto cells = text::split_csv(line);
      if (cells.size() > ncols)
        for (std::size_t c = ncols; c < cells.size(); ++c)
          if (!cells[c].empty()) fail(fmt::format("row has {} cells, the header has {}", cells.size(), ncols));
      const auto frame_no = text::to_int(cells[0]);
      if (!frame_no) fail("expected a frame number in the first column");
      auto cell = [&](std::size_t c) -> double {
        if (c >= cells.size() || cells[c].empty()) return std::nan("");
        const auto v = text::to_double(cells[c]);
        if (!v)
          fail(fmt::format("column {}: expected a number or an empty cell, found '{}'", c + 1,
                           text::sanitize_utf8(std::string_view(cells[c]).substr(0, 40))));
        return *v;
      };
      if (traj) {
        if (first_row) ms.first_frame = *frame_no;
        for (std::size_t c = 2; c + 2 < ncols; c += 3) {
          const double x = cell(c), y = cell(c + 1), z = cell(c + 2);
          if (std::isnan(x) || std::isnan(y) || std::isnan(z))
            ms.positions.push_back(gap_value());
          else
            ms.positions.push_back(z_up_to_y_up(Eigen::Vector3d(x, y, z) * to_m));
        }
        ++ms.frames;
      } else if (dev) {
        std::vector<double> row;
        row.reserve(ncols - 2);
        for (std::size_t c = 2; c < ncols; ++c) row.push_back(cell(c));
        devices.samples.push_back(std::move(row));
      }
      first_row = false;
    }
    if (traj) {
      out.markers = std::move(ms);
      out.has_trajectories = true;
    } else if (dev) {
      out.devices.push_back(std::move(devices));
    }
  }
  if (!any_section)
    throw ParseError(file, FileLocation::at_line(1), "empty file, expected a 'Trajectories' or 'Devices' section");
  return out;
}

NexusData read_nexus_csv(const std::filesystem::path& path) {
  return parse_file(path, [&](const std::string& text) { return parse_nexus_csv(text, path.string()); });
}

}  // namespace mg
