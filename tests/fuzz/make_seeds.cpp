// make_seeds DATA_DIR FIXTURES_DIR OUT_DIR: writes small seeds for every fuzz target, cut from
// the shared recordings (when present) so that they are real files of a few frames: BVH and AMC
// cut at a frame, C3D cut at a frame in its binary layout (header and POINT:FRAMES patched), the
// CSVs cut at a row. Each seed is then read by the reader its target calls; a seed that does not
// read is an error (exit status 1, naming it), so every target starts from inputs that parse
// instead of from truncations that fail at the first check.
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "core/base/file.h"
#include "core/base/text.h"
#include "core/database/import.h"
#include "core/database/manifest.h"
#include "core/database/project.h"
#include "core/devices/hid_capture.h"
#include "core/devices/motion_decoder.h"
#include "core/devices/wiimote.h"
#include "core/graph/graph_file.h"
#include "core/mocap/asf_amc.h"
#include "core/mocap/bvh.h"
#include "core/mocap/c3d.h"
#include "core/mocap/nexus_csv.h"
#include "core/sensors/accel_csv.h"
#include "tests/fuzz/fuzz_detect_names.h"
#include "tests/fuzz/fuzz_skeleton.h"

namespace fs = std::filesystem;

namespace {

int failures = 0;
fs::path out_dir;
std::vector<std::pair<std::string, std::string>> written;  // target, bytes (for fuzz_detect)

void seed(const std::string& target, const std::string& name, const std::string& bytes,
          const std::function<void(const std::string&)>& read) {
  try {
    read(bytes);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: the %s seed %s does not read: %s\n", target.c_str(), name.c_str(), e.what());
    ++failures;
    return;
  }
  fs::create_directories(out_dir / target);
  std::ofstream(out_dir / target / name, std::ios::binary) << bytes;
  // Format detection knows the motion and sensor formats, not controller captures.
  if (target != "fuzz_hid_capture" && target != "fuzz_wiimote" && target != "fuzz_pads")
    written.emplace_back(name, bytes);
  std::printf("%-16s %-40s %7zu bytes\n", target.c_str(), name.c_str(), bytes.size());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  mg::text::LineReader r(text);
  for (std::string_view l; r.next(l);) out.emplace_back(l);
  return out;
}

std::string join(const std::vector<std::string>& lines, std::size_t from, std::size_t to) {
  std::string s;
  for (std::size_t i = from; i < to && i < lines.size(); ++i) s += lines[i] + "\n";
  return s;
}

// The first `frames` frames of a BVH text: the hierarchy, "Frames: n", the frame time, n rows.
std::string cut_bvh(const std::string& text, int frames) {
  const auto lines = lines_of(text);
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (mg::text::istarts_with(mg::text::trim(lines[i]), "Frames:")) {
      out += "Frames: " + std::to_string(frames) + "\n" + lines[i + 1] + "\n" +
             join(lines, i + 2, i + 2 + static_cast<std::size_t>(frames));
      return out;
    }
    out += lines[i] + "\n";
  }
  return out;
}

// The header and the first `frames` frames of an AMC text (a frame starts at a line that is a number).
std::string cut_amc(const std::string& text, int frames) {
  std::string out;
  int seen = 0;
  for (const auto& l : lines_of(text)) {
    if (mg::text::to_int(l) && ++seen > frames) break;
    out += l + "\n";
  }
  return out;
}

std::uint16_t u16(const std::string& b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) | (static_cast<unsigned char>(b[at + 1]) << 8));
}
void put16(std::string& b, std::size_t at, int v) {
  b[at] = static_cast<char>(v & 0xFF);
  b[at + 1] = static_cast<char>((v >> 8) & 0xFF);
}

// The first `frames` frames of an Intel-order C3D file: the header's last frame and the
// POINT:FRAMES parameter say so, and the data section ends after them (padded to a block).
std::string cut_c3d(const std::string& bytes, int frames) {
  const mg::C3dData full = mg::parse_c3d(bytes, "seed.c3d");
  if (full.processor != mg::C3dProcessor::intel) throw mg::InvalidArgument("only Intel-order C3D files are cut");
  std::string b = bytes;
  const std::size_t params = (static_cast<std::size_t>(static_cast<unsigned char>(b[0])) - 1) * 512;
  const int first = u16(b, 6);
  put16(b, 8, first + frames - 1);
  // Walk the parameter records: group ids by name, then each parameter's place.
  struct Record {
    std::size_t at;
    int group;
    std::string name;
  };
  std::map<std::string, int> groups;
  std::vector<Record> records;
  std::size_t at = params + 4;
  while (at + 2 < b.size()) {
    const int len = std::abs(static_cast<signed char>(b[at]));
    const int gid = static_cast<signed char>(b[at + 1]);
    if (len == 0) break;
    const std::string name = mg::text::to_lower(b.substr(at + 2, static_cast<std::size_t>(len)));
    if (gid < 0)
      groups[name] = -gid;
    else
      records.push_back({at, gid, name});
    const int next = static_cast<std::int16_t>(u16(b, at + 2 + static_cast<std::size_t>(len)));
    if (next <= 0) break;
    at += 2 + static_cast<std::size_t>(len) + static_cast<std::size_t>(next);
  }
  // The data of an int16 parameter (type 2): where its first value is, or npos.
  auto data_of = [&](const std::string& group, const std::string& name) -> std::size_t {
    const auto g = groups.find(group);
    if (g == groups.end()) return std::string::npos;
    for (const auto& r : records)
      if (r.group == g->second && r.name == name) {
        const std::size_t type_at = r.at + 2 + r.name.size() + 2;
        if (static_cast<signed char>(b[type_at]) != 2) return std::string::npos;
        return type_at + 2 + static_cast<std::size_t>(static_cast<unsigned char>(b[type_at + 1]));
      }
    return std::string::npos;
  };
  if (const auto f = data_of("point", "frames"); f != std::string::npos) put16(b, f, frames);
  // Files of more than 65535 frames give the range as two words (low, high) in TRIAL.
  const auto start = data_of("trial", "actual_start_field"), stop = data_of("trial", "actual_end_field");
  if (start != std::string::npos && stop != std::string::npos) {
    const long first_field = u16(b, start) | (static_cast<long>(u16(b, start + 2)) << 16);
    const long last_field = first_field + frames - 1;
    put16(b, stop, static_cast<int>(last_field & 0xFFFF));
    put16(b, stop + 2, static_cast<int>(last_field >> 16));
  }
  const std::size_t data = (static_cast<std::size_t>(u16(b, 16)) - 1) * 512;
  const int analog_per_frame =
      full.analog_channels > 0 && full.markers.rate_hz > 0
          ? static_cast<int>(full.analog_channels * std::lround(full.analog_rate_hz / full.markers.rate_hz))
          : 0;
  const std::size_t frame_bytes =
      static_cast<std::size_t>(full.markers.markers() * 4 + analog_per_frame) * (full.float_storage ? 4 : 2);
  std::size_t end = data + frame_bytes * static_cast<std::size_t>(frames);
  b.resize(std::min(b.size(), end));
  b.resize((b.size() + 511) / 512 * 512, '\0');
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: make_seeds DATA_DIR FIXTURES_DIR OUT_DIR\n");
    return 2;
  }
  const fs::path data = argv[1], fixtures = argv[2];
  out_dir = argv[3];
  fs::remove_all(out_dir);
  const bool have_data = fs::exists(data / "README.md");
  auto file = [](const fs::path& p) { return mg::read_file(p); };
  const mg::AsfData fuzz_asf = mg::parse_asf(mg::fuzz::kAsf, "fuzz.asf");

  try {
    seed("fuzz_bvh", "t_pose.bvh", file(fixtures / "t_pose.bvh"),
         [](const std::string& b) { mg::parse_bvh(b, "seed.bvh"); });
    seed("fuzz_amc", "fuzz_skeleton.amc", mg::fuzz::kAmc,
         [&](const std::string& b) { mg::parse_amc(b, "seed.amc", fuzz_asf); });
    seed("fuzz_project", "t_pose.mgproj", file(fixtures / "t_pose.mgproj"),
         [&](const std::string& b) { mg::project_from_json(b, "seed.mgproj", fixtures); });
    {  // the same project with a transition reviewed in it
      std::string reviewed = file(fixtures / "t_pose.mgproj");
      reviewed.insert(reviewed.rfind('}'),
                      R"(, "reviews": [{"from_take": "t_pose", "from_frame": 3, "to_take": "t_pose", "to_frame": 9, )"
                      R"("mark": "rejected", "note": "the feet slide"}])");
      seed("fuzz_project", "reviewed.mgproj", reviewed,
           [&](const std::string& b) { mg::project_from_json(b, "seed.mgproj", fixtures); });
    }
    seed("fuzz_graph", "small.mggraph", file(fixtures / "small.mggraph"),
         [](const std::string& b) { mg::graph_from_json(b, "seed.mggraph"); });
    // The same graph as version 2 writes it (header, then packed columns).
    seed("fuzz_graph", "small_v2.mggraph",
         mg::serialise_graph(mg::graph_from_json(file(fixtures / "small.mggraph"), "small.mggraph")),
         [](const std::string& b) { mg::parse_graph(b, "seed.mggraph"); });
    // ... and as an approximate build's, whose parameters name the search.
    {
      mg::MotionGraph g = mg::graph_from_json(file(fixtures / "small.mggraph"), "small.mggraph");
      g.params.approximate = true;
      g.params.approximate_neighbours = 32;
      seed("fuzz_graph", "small_approximate_v2.mggraph", mg::serialise_graph(g),
           [](const std::string& b) { mg::parse_graph(b, "seed.mggraph"); });
    }
    const auto hid = [](const std::string& b) { mg::parse_hid_capture(b, "seed.txt"); };
    // Wii Remote reports as the remote sends them: each seed must decode as what it is.
    const auto decodes = [](const std::string& b) {
      const auto* p = reinterpret_cast<const std::uint8_t*>(b.data());
      const std::span<const std::uint8_t> r(p, b.size());
      if (!mg::wiimote::parse_core(r) && !mg::wiimote::parse_status(r) && !mg::wiimote::parse_read_reply(r) &&
          !mg::wiimote::parse_calibration(r))
        throw std::runtime_error("the seed does not decode");
    };
    seed("fuzz_wiimote", "core_0x31.bin", std::string("\x31\x40\x20\x86\x8a\xa5", 6), decodes);
    seed("fuzz_wiimote", "status_0x20.bin", std::string("\x20\x00\x00\x10\x00\x00\x78", 7), decodes);
    seed("fuzz_wiimote", "eeprom.bin", std::string("\x82\x82\x82\x15\x9c\x9c\x9e\x38\x40\x3e", 10), decodes);
    {
      std::string reply(22, '\0');
      reply[0] = 0x21;
      reply[3] = static_cast<char>(0x90);  // 10 bytes, no error
      reply[5] = 0x16;
      seed("fuzz_wiimote", "read_reply_0x21.bin", reply, decodes);
    }
    seed("fuzz_hid_capture", "recorder.hid",
         "# a hid-recorder file\nD: 0\nR: 3 05 01 09\nN: Nintendo RVL-CNT-01\nI: 5 057e 0306\n"
         "E: 000000.000000 6 31 00 00 80 80 98\nE: 000000.010012 3 30 00 08\n",
         hid);
    if (have_data) {
      for (const char* f : {"wii-remote-bt-0017AB-ubuntu-page.txt", "ds4-usb-clone1-run2.txt",
                            "wii-eeprom-calibration-wiibrew.txt", "dualsense-calibration-dualsense-ts.txt"})
        seed("fuzz_hid_capture", f, file(data / "hid-captures" / f), hid);
      // Sony and Switch reports as the real controllers sent them: each seed must decode.
      for (const char* f : {"ds4-bt-1C666D-steam.txt", "ds4-usb-clone1-run2.txt", "dualsense-bt-steam-ledchange.txt",
                            "dualsense-usb-nondebug.txt", "switch-pro-bt-E8DA20-steam.txt"}) {
        const mg::HidCapture c = mg::read_hid_capture(data / "hid-captures" / f);
        const auto kind = *mg::controller_kind(c.vendor_id, c.product_id);
        const auto first_motion = [&]() -> std::string {
          const auto d = mg::make_decoder(kind, c.bus);
          for (const auto& r : c.input)
            if (!d->decode(r.bytes, 0).empty()) return {r.bytes.begin(), r.bytes.end()};
          return {};
        };
        const auto decodes_pad = [&](const std::string& b) {
          const auto d = mg::make_decoder(kind, c.bus);
          const std::span<const std::uint8_t> r(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
          if (d->decode(r, 0).empty() && !d->take_feature(r) && !d->take_reply(r))
            throw std::runtime_error("the seed does not decode");
        };
        const std::string stem = fs::path(f).stem().string();
        seed("fuzz_pads", stem + "_motion.bin", first_motion(), decodes_pad);
        for (const auto* block : {&c.feature, &c.calibration})
          for (const auto& r : *block) {
            const std::string b(r.bytes.begin(), r.bytes.end());
            const auto d = mg::make_decoder(kind, c.bus);
            if (d->take_feature(r.bytes) || d->take_reply(r.bytes))
              seed("fuzz_pads", stem + "_line" + std::to_string(r.line) + ".bin", b, decodes_pad);
          }
      }
      for (const char* f : {"cmu-bvh/131_01.bvh", "cmu-bvh/131_02.bvh"})
        seed("fuzz_bvh", fs::path(f).stem().string() + "_4frames.bvh", cut_bvh(file(data / f), 4),
             [](const std::string& b) { mg::parse_bvh(b, "seed.bvh"); });
      for (const char* f : {"hdm05/HDM_dg.asf", "cmu-asf-amc/07-walk.asf"})
        seed("fuzz_asf", fs::path(f).filename().string(), file(data / f),
             [](const std::string& b) { mg::parse_asf(b, "seed.asf"); });
      const mg::AsfData hdm = mg::read_asf(data / "hdm05/HDM_dg.asf");
      seed("fuzz_amc", "HDM_dg_06-03_03_120_3frames.amc", cut_amc(file(data / "hdm05/HDM_dg_06-03_03_120.amc"), 3),
           [&](const std::string& b) { mg::parse_amc(b, "seed.amc", hdm); });
      for (const char* f : {"hdm05/HDM_dg_06-03_03_120.c3d", "gears-golf-c3d/C3D_TA_Iron.c3d"})
        seed("fuzz_c3d", fs::path(f).stem().string() + "_3frames.c3d", cut_c3d(file(data / f), 3),
             [](const std::string& b) {
               if (mg::parse_c3d(b, "seed.c3d").markers.frames != 3)
                 throw mg::InvalidArgument("the cut file does not hold 3 frames");
             });
      const auto nexus = lines_of(file(data / "utd-mhad/a01_s1_t1.trajectories.csv"));
      seed("fuzz_nexus_csv", "a01_s1_t1_30rows.trajectories.csv", join(nexus, 0, 5 + 30),
           [](const std::string& b) { mg::parse_nexus_csv(b, "seed.csv"); });
      const auto accel = lines_of(file(data / "utd-mhad/a01_s1_t1.accel.csv"));
      seed("fuzz_accel_csv", "a01_s1_t1_60rows.accel.csv", join(accel, 0, 61),
           [](const std::string& b) { mg::parse_accel_csv(b, "seed.csv"); });
      const auto manifest = lines_of(file(data / "utd-mhad/manifest.csv"));
      seed("fuzz_manifest", "utd_6rows.csv", join(manifest, 0, 7),
           [](const std::string& b) { mg::parse_manifest(b, "seed.csv", "/nonexistent"); });
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
  // Format detection: every seed's head, behind the byte that picks a name with its extension.
  const auto& names = mg::fuzz::kDetectNames;
  const auto snapshot = written;
  for (const auto& [name, bytes] : snapshot) {
    const std::string ext = fs::path(name).extension().string();
    std::size_t pick = 6;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (fs::path(names[i]).extension() == ext) pick = i;
    std::string input(1, static_cast<char>(pick));
    input += bytes.substr(0, 4096);
    seed("fuzz_detect", name, input, [&](const std::string& b) {
      const mg::FileFormat f = mg::detect_format(names[pick], std::string_view(b).substr(1));
      if (ext != ".mgproj" && ext != ".mggraph" && f == mg::FileFormat::unknown)
        throw mg::InvalidArgument("not recognised");
    });
  }
  if (!have_data) std::printf("make_seeds: %s not found: only the fixtures' seeds were written\n", data.c_str());
  return failures ? 1 : 0;
}
