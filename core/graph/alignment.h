#pragma once
// The rigid 2-D alignment of Kovar, Gleicher and Pighin (2002) that the frame distance uses:
// the rotation about the vertical axis and the ground-plane translation that best map one
// weighted point cloud onto another, in closed form.
#include <Eigen/Core>

namespace mg {

/// T(p) = R_y(theta) p + (dx, 0, dz), with R_y(theta) (x, y, z) = (x cos + z sin, y, -x sin + z cos).
struct Alignment {
  double theta = 0, dx = 0, dz = 0;
  double distance = 0;  ///< sum_i w_i |a_i - T(b_i)|^2 at the optimum
};

/// Minimises sum_i w_i |a_i - T(b_i)|^2 over theta, dx, dz (n points, weights >= 0, not all 0).
Alignment align_point_clouds(const Eigen::Vector3f* a, const Eigen::Vector3f* b, const float* w, int n);

/// The cloud b moved by an alignment.
Eigen::Vector3d apply_alignment(const Alignment& t, const Eigen::Vector3d& b);

}  // namespace mg
