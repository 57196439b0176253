#include "core/eval/test_stream.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

#include "core/base/error.h"
#include "core/base/index.h"
#include "core/base/random.h"
#include "core/sensors/live_input.h"

namespace mg {

namespace {

bool still_at(const SensorStream& s, int i, int half, const StillParams& p) {
  const int n = s.samples();
  const int a = std::max(0, i - half), b = std::min(n, i + half + 1);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = a; k < b; ++k) mean += s.acc_g[ix(k)];
  mean /= b - a;
  for (int k = a; k < b; ++k) {
    if (((s.acc_g[ix(k)] - mean).cwiseAbs().array() > p.acc_range_g).any()) return false;
    if (s.has_gyro() && s.gyro_dps[ix(k)].norm() > p.gyro_dps) return false;
  }
  return true;
}

}  // namespace

StillEnds still_ends(const SensorStream& s, const StillParams& p) {
  StillEnds e;
  const int n = s.samples();
  if (n == 0 || s.rate_hz <= 0) return e;
  const int half = std::max(1, static_cast<int>(std::lround(p.window_s * s.rate_hz / 2)));
  while (e.head < n && still_at(s, e.head, half, p)) ++e.head;
  if (e.head == n) return {n, n};
  while (e.tail < n && still_at(s, n - 1 - e.tail, half, p)) ++e.tail;
  return e;
}

TestStream make_test_stream(const std::vector<TestTake>& takes, const StreamParams& params) {
  if (takes.empty()) throw InvalidArgument("no test takes");
  const std::size_t sites = takes.front().sensors.size();
  if (sites == 0) throw InvalidArgument(fmt::format("test take {} has no sensor", takes.front().name));
  const double rate = takes.front().sensors.front().rate_hz;
  for (const auto& t : takes) {
    if (t.sensors.size() != sites)
      throw InvalidArgument(fmt::format("test take {} has {} sensors, the others {}", t.name, t.sensors.size(), sites));
    for (const auto& s : t.sensors)
      if (s.samples() < 2 || std::abs(s.rate_hz - rate) > 1e-6 * rate)
        throw InvalidArgument(
            fmt::format("test take {}: sensor {} is not at {} Hz like the first take's", t.name, s.name, rate));
  }
  // Still pieces, per site the same samples (sites of a take are worn together).
  struct Piece {
    std::size_t take;
    int first, count;
  };
  std::vector<Piece> pieces;
  const int min_piece = std::max(2, static_cast<int>(std::ceil(kMinStillPiece_s * rate)));
  for (std::size_t t = 0; t < takes.size(); ++t) {
    StillEnds e{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    for (const auto& s : takes[t].sensors) {
      const StillEnds se = still_ends(s, params.still);
      e.head = std::min(e.head, se.head), e.tail = std::min(e.tail, se.tail);
    }
    const int n = takes[t].sensors.front().samples();
    if (e.head >= min_piece) pieces.push_back({t, 0, std::min(e.head, n)});
    if (e.tail >= min_piece && e.head < n) pieces.push_back({t, n - e.tail, e.tail});
  }
  if (pieces.empty())
    throw InvalidArgument("no test take starts or ends still for at least 0.1 s: no rest to join the takes with");

  SeededRandom rng(params.seed);
  std::vector<std::size_t> order(takes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);

  // Assemble at the sensor rate: samples per site, segment bounds in samples.
  std::vector<std::vector<Eigen::Vector3d>> raw(sites), raw_gyro(sites);
  const bool gyro = std::all_of(takes.begin(), takes.end(), [](const TestTake& t) {
    return std::all_of(t.sensors.begin(), t.sensors.end(), [](const SensorStream& s) { return s.has_gyro(); });
  });
  struct Span {
    SegmentKind kind;
    std::size_t take;
    std::size_t begin, end;
  };
  std::vector<Span> spans;
  const int fade = std::max(1, static_cast<int>(std::lround(0.1 * rate)));
  auto copy = [&](const std::vector<Eigen::Vector3d>& src, std::vector<Eigen::Vector3d>& dst, int first, int count,
                  bool cross_fade) {
    for (int k = 0; k < count; ++k) {
      const Eigen::Vector3d& v = src[ix(first + k)];  // src is never dst
      if (cross_fade && k < fade && !dst.empty()) {
        // Blend from the last sample written towards the piece over `fade` samples (evaluated
        // before dst grows: emplace_back would read dst.back() after a reallocation).
        const double w = static_cast<double>(k + 1) / (fade + 1);
        const Eigen::Vector3d blended = (1 - w) * dst.back() + w * v;
        dst.push_back(blended);
      } else {
        dst.push_back(v);
      }
    }
  };
  auto append = [&](std::size_t t, int first, int count, bool cross_fade) {
    for (std::size_t s = 0; s < sites; ++s) {
      copy(takes[t].sensors[s].acc_g, raw[s], first, count, cross_fade);
      if (gyro) copy(takes[t].sensors[s].gyro_dps, raw_gyro[s], first, count, cross_fade);
    }
  };
  const std::size_t rest_samples = static_cast<std::size_t>(std::lround(params.rest_s * rate));
  // Rest: pieces drawn at random among those that start where the last one ended (every site's
  // mean acceleration over a few samples within kRestJoin_g), else the closest; a person
  // standing still does not jump between postures.
  auto piece_start = [&](const Piece& p, std::size_t s) {
    const int n = std::min(p.count, 5);
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int k = 0; k < n; ++k) m += takes[p.take].sensors[s].acc_g[ix(p.first + k)];
    return Eigen::Vector3d(m / n);
  };
  auto fill_rest = [&](std::size_t begin) {
    while (raw[0].size() - begin < rest_samples) {
      std::size_t pick = rng.below(pieces.size());
      if (!raw[0].empty()) {
        std::vector<std::size_t> close;
        std::size_t nearest = 0;
        double nearest_d = std::numeric_limits<double>::infinity();
        std::vector<Eigen::Vector3d> last(sites, Eigen::Vector3d::Zero());  // where the rest is now
        for (std::size_t s = 0; s < sites; ++s) {
          const std::size_t n = std::min<std::size_t>(5, raw[s].size());
          for (std::size_t k = 0; k < n; ++k) last[s] += raw[s][raw[s].size() - 1 - k];
          last[s] /= static_cast<double>(n);
        }
        for (std::size_t i = 0; i < pieces.size(); ++i) {
          double d = 0;
          for (std::size_t s = 0; s < sites; ++s) d = std::max(d, (last[s] - piece_start(pieces[i], s)).norm());
          if (d < kRestJoin_g) close.push_back(i);
          if (d < nearest_d) nearest_d = d, nearest = i;
        }
        pick = close.empty() ? nearest : close[rng.below(close.size())];
      }
      const Piece& p = pieces[pick];
      const int count = static_cast<int>(
          std::min<std::size_t>(static_cast<std::size_t>(p.count), rest_samples - (raw[0].size() - begin)));
      append(p.take, p.first, count, true);
    }
  };
  for (const std::size_t t : order) {
    const std::size_t begin = raw[0].size();
    fill_rest(begin);
    spans.push_back({SegmentKind::rest, 0, begin, raw[0].size()});
    const std::size_t tb = raw[0].size();
    append(t, 0, takes[t].sensors.front().samples(), true);
    spans.push_back({takes[t].unknown ? SegmentKind::unknown : SegmentKind::action, t, tb, raw[0].size()});
  }
  // A last rest, so the final take's lag and outcome are seen.
  {
    const std::size_t begin = raw[0].size();
    fill_rest(begin);
    spans.push_back({SegmentKind::rest, 0, begin, raw[0].size()});
  }

  // As the live path sees it: causal low-pass at the sensor rate, then the stream rate.
  std::vector<SensorStream> assembled(sites);
  for (std::size_t s = 0; s < sites; ++s) {
    auto& st = assembled[s];
    st.name = takes.front().sensors[s].name;
    st.rate_hz = rate;
    st.times_s.resize(raw[s].size());
    for (std::size_t k = 0; k < raw[s].size(); ++k) st.times_s[k] = static_cast<double>(k) / rate;
    st.acc_g = std::move(raw[s]);
    if (gyro) st.gyro_dps = std::move(raw_gyro[s]);
  }
  TestStream out{to_live_frames(assembled, params.rate_hz), {}};
  for (const auto& sp : spans) {
    StreamSegment seg;
    seg.kind = sp.kind;
    if (sp.kind != SegmentKind::rest) seg.take = takes[sp.take].name, seg.label = takes[sp.take].label;
    seg.first = static_cast<int>(std::ceil(static_cast<double>(sp.begin) / rate * params.rate_hz - 1e-9));
    const int end =
        std::min(out.frames, static_cast<int>(std::ceil(static_cast<double>(sp.end) / rate * params.rate_hz - 1e-9)));
    seg.frames = end - seg.first;
    out.segments.push_back(seg);
  }
  return out;
}

}  // namespace mg
