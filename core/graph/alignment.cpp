#include "core/graph/alignment.h"

#include <cmath>

#include "core/base/error.h"

namespace mg {

Eigen::Vector3d apply_alignment(const Alignment& t, const Eigen::Vector3d& b) {
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  return {c * b.x() + s * b.z() + t.dx, b.y(), -s * b.x() + c * b.z() + t.dz};
}

Alignment align_point_clouds(const Eigen::Vector3f* a, const Eigen::Vector3f* b, const float* w, int n) {
  // Weighted sums (Kovar et al. 2002, eq. 2 to 4, in double precision).
  double sw = 0, xa = 0, za = 0, xb = 0, zb = 0, cross = 0, dot = 0;
  for (int i = 0; i < n; ++i) {
    const double wi = w[i];
    sw += wi;
    xa += wi * a[i].x();
    za += wi * a[i].z();
    xb += wi * b[i].x();
    zb += wi * b[i].z();
    cross += wi * (a[i].x() * b[i].z() - b[i].x() * a[i].z());
    dot += wi * (a[i].x() * b[i].x() + a[i].z() * b[i].z());
  }
  if (!(sw > 0)) throw InvalidArgument("alignment needs positive weights");
  Alignment t;
  t.theta = std::atan2(cross - (xa * zb - xb * za) / sw, dot - (xa * xb + za * zb) / sw);
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  t.dx = (xa - c * xb - s * zb) / sw;
  t.dz = (za + s * xb - c * zb) / sw;
  // The residuals after apply_alignment(t, b[i]), its cosine and sine taken once.
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d v = b[i].cast<double>();
    const Eigen::Vector3d moved(c * v.x() + s * v.z() + t.dx, v.y(), -s * v.x() + c * v.z() + t.dz);
    t.distance += w[i] * (a[i].cast<double>() - moved).squaredNorm();
  }
  return t;
}

}  // namespace mg
