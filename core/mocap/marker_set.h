#pragma once
// Labelled 3-D marker trajectories (C3D, Vicon Nexus CSV). Metres, Y up. Gaps are NaN.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/base/index.h"

namespace mg {

struct MarkerSet {
  double rate_hz = 100.0;
  int frames = 0;
  std::int64_t first_frame = 1;            ///< frame number of the first frame as stored in the file
  std::vector<std::string> names;          ///< one per marker
  std::vector<Eigen::Vector3d> positions;  ///< frames * markers, frame-major; NaN = gap

  int markers() const { return static_cast<int>(names.size()); }
  double duration_s() const { return frames > 0 ? frames / rate_hz : 0.0; }
  const Eigen::Vector3d& at(int frame, int marker) const {
    return positions[ix(frame) * names.size() + static_cast<std::size_t>(marker)];
  }
  Eigen::Vector3d& at(int frame, int marker) {
    return positions[ix(frame) * names.size() + static_cast<std::size_t>(marker)];
  }
  bool valid(int frame, int marker) const { return !std::isnan(at(frame, marker).x()); }
  /// Index of a marker by exact name, or by the part after "Subject:" when unambiguous; -1 if none.
  int find(std::string_view name) const;
  /// Fraction of samples that are gaps.
  double gap_fraction() const;
};

inline Eigen::Vector3d gap_value() { return Eigen::Vector3d::Constant(std::nan("")); }

}  // namespace mg
