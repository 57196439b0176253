#pragma once
// A small C3D writer for tests: builds files in any processor format and storage that the
// shared recordings do not cover (integer storage, DEC and MIPS byte orders, gaps).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/base/index.h"

namespace mg::test {

struct C3dSpec {
  int processor = 84;  // 84 Intel, 85 DEC, 86 MIPS
  bool float_storage = true;
  float scale = 0.1f;  // magnitude; sign is set from float_storage
  float rate = 100.f;
  int first_frame = 1;
  std::string units = "mm";
  std::vector<std::string> labels;
  // frames x markers x 4 (x, y, z, residual); residual -1 = gap
  std::vector<std::vector<std::array<float, 4>>> frames;
};

class C3dBytes {
 public:
  explicit C3dBytes(int proc) : proc_(proc) {}
  void u8(int v) { b.push_back(static_cast<char>(v & 0xFF)); }
  void i16(int v) {
    const auto u = static_cast<std::uint16_t>(v);
    if (proc_ == 86) {
      u8(u >> 8);
      u8(u & 0xFF);
    } else {
      u8(u & 0xFF);
      u8(u >> 8);
    }
  }
  void f32(float f) {
    if (proc_ == 85) f *= 4.0f;
    unsigned char c[4];
    std::memcpy(c, &f, 4);
    if (proc_ == 84) {
      u8(c[0]);
      u8(c[1]);
      u8(c[2]);
      u8(c[3]);
    } else if (proc_ == 86) {
      u8(c[3]);
      u8(c[2]);
      u8(c[1]);
      u8(c[0]);
    } else {
      u8(c[2]);
      u8(c[3]);
      u8(c[0]);
      u8(c[1]);
    }  // VAX word order
  }
  void pad_to_block() {
    while (b.size() % 512) u8(0);
  }
  std::string b;

 private:
  int proc_;
};

inline std::string make_c3d(const C3dSpec& s) {
  const int points = static_cast<int>(s.labels.size());
  const int nframes = static_cast<int>(s.frames.size());
  const float scale = s.float_storage ? -s.scale : s.scale;
  // Parameters first, to know where the data starts.
  C3dBytes p(s.processor);
  p.u8(1);
  p.u8(0x50);
  p.u8(0);
  p.u8(s.processor);
  auto group = [&](int id, const std::string& name) {
    p.u8(static_cast<int>(name.size()));
    p.u8(-id);
    p.b += name;
    p.i16(3);
    p.u8(0);
  };
  auto param = [&](int gid, const std::string& name, int type, std::vector<int> dims, const std::string& data) {
    p.u8(static_cast<int>(name.size()));
    p.u8(gid);
    p.b += name;
    p.i16(static_cast<int>(2 + 2 + dims.size() + data.size() + 1));
    p.u8(type);
    p.u8(static_cast<int>(dims.size()));
    for (int d : dims) p.u8(d);
    p.b += data;
    p.u8(0);
  };
  auto i16s = [&](int v) {
    C3dBytes t(s.processor);
    t.i16(v);
    return t.b;
  };
  auto f32s = [&](float v) {
    C3dBytes t(s.processor);
    t.f32(v);
    return t.b;
  };
  group(1, "POINT");
  param(1, "USED", 2, {}, i16s(points));
  param(1, "SCALE", 4, {}, f32s(scale));
  param(1, "RATE", 4, {}, f32s(s.rate));
  param(1, "FRAMES", 2, {}, i16s(nframes));
  std::string units = s.units;
  param(1, "UNITS", -1, {static_cast<int>(units.size())}, units);
  std::string labels;
  for (const auto& l : s.labels) labels += (l + "    ").substr(0, 4);
  param(1, "LABELS", -1, {4, points}, labels);
  const std::size_t data_start_at = p.b.size();
  param(1, "DATA_START", 2, {}, i16s(0));  // patched below
  p.u8(0);
  p.u8(0);
  p.pad_to_block();
  const int param_blocks = static_cast<int>(p.b.size() / 512);
  p.b[2] = static_cast<char>(param_blocks);
  const int data_block = 2 + param_blocks;  // 1-based: header, parameters, data
  const std::string ds = i16s(data_block);
  p.b.replace(data_start_at + 2 + 10 + 2 + 2, 2, ds);
  C3dBytes h(s.processor);
  h.u8(2);
  h.u8(0x50);
  h.i16(points);
  h.i16(0);
  h.i16(s.first_frame);
  h.i16(s.first_frame + nframes - 1);
  h.i16(0);
  h.f32(scale);
  h.i16(data_block);
  h.i16(0);
  h.f32(s.rate);
  h.pad_to_block();
  C3dBytes d(s.processor);
  for (const auto& fr : s.frames)
    for (const auto& m : fr)
      for (int k = 0; k < 4; ++k) {
        if (s.float_storage)
          d.f32(m[ix(k)]);
        else
          d.i16(k == 3 ? static_cast<int>(m[3]) : static_cast<int>(std::lround(m[ix(k)] / s.scale)));
      }
  d.pad_to_block();
  return h.b + p.b + d.b;
}

}  // namespace mg::test
