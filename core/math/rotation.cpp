#include "core/math/rotation.h"

#include <cmath>

#include "core/base/index.h"

namespace mg {
namespace {
double wrap_near(double angle, double hint) {
  const double two_pi = 2.0 * M_PI;
  return angle + two_pi * std::round((hint - angle) / two_pi);
}
}  // namespace

Eigen::Vector3d axis_vector(Axis a) { return Eigen::Vector3d::Unit(static_cast<int>(a)); }

Eigen::Quaterniond euler_to_quat(const EulerOrder& order, const Eigen::Vector3d& angles_rad) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int i = 0; i < 3; ++i) q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angles_rad[i], axis_vector(order[ix(i)])));
  return q.normalized();
}

Eigen::Vector3d quat_to_euler(const EulerOrder& order, const Eigen::Quaterniond& q, const Eigen::Vector3d& hint) {
  const int i = static_cast<int>(order[0]), j = static_cast<int>(order[1]), k = static_cast<int>(order[2]);
  const Eigen::Matrix3d m = q.normalized().toRotationMatrix();
  // Sign of the permutation (i, j, k): +1 for cyclic XYZ/YZX/ZXY, -1 otherwise.
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  // For R = Ri(a) Rj(b) Rk(c): m(i,k) = s*sin(b); m(j,k), m(k,k) give a; m(i,j), m(i,i) give c.
  const double sb = std::clamp(s * m(i, k), -1.0, 1.0);
  double a = 0, b = std::asin(sb), c = 0;
  const double cb = std::sqrt(std::max(0.0, 1.0 - sb * sb));
  if (cb > 1e-9) {
    a = std::atan2(-s * m(j, k), m(k, k));
    c = std::atan2(-s * m(i, j), m(i, i));
  } else {
    // Gimbal lock: only a +- c is determined; keep a at its hint and solve for c.
    a = hint[0];
    const Eigen::Quaterniond rest = Eigen::Quaterniond(Eigen::AngleAxisd(b, axis_vector(order[1]))).conjugate() *
                                    Eigen::Quaterniond(Eigen::AngleAxisd(a, axis_vector(order[0]))).conjugate() *
                                    q.normalized();
    const Eigen::Matrix3d r = rest.toRotationMatrix();
    const int kk = k;
    const int k1 = (kk + 1) % 3, k2 = (kk + 2) % 3;
    c = std::atan2(r(k2, k1), r(k1, k1));
  }
  // The other solution of a Tait-Bryan decomposition: (a + pi, pi - b, c + pi).
  Eigen::Vector3d s1(wrap_near(a, hint[0]), wrap_near(b, hint[1]), wrap_near(c, hint[2]));
  Eigen::Vector3d s2(wrap_near(a + M_PI, hint[0]), wrap_near(M_PI - b, hint[1]), wrap_near(c + M_PI, hint[2]));
  return (s1 - hint).squaredNorm() <= (s2 - hint).squaredNorm() ? s1 : s2;
}

std::optional<EulerOrder> parse_axis_order(std::string_view s) {
  if (s.size() != 3) return std::nullopt;
  EulerOrder o{};
  bool used[3] = {false, false, false};
  for (std::size_t n = 0; n < 3; ++n) {
    int a = -1;
    switch (s[n]) {
      case 'x':
      case 'X':
        a = 0;
        break;
      case 'y':
      case 'Y':
        a = 1;
        break;
      case 'z':
      case 'Z':
        a = 2;
        break;
      default:
        return std::nullopt;
    }
    if (used[a]) return std::nullopt;
    used[a] = true;
    o[n] = static_cast<Axis>(a);
  }
  return o;
}

double angular_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // atan2 form: accurate for tiny angles, where acos of the dot product loses half the digits.
  const Eigen::Quaterniond d = a.normalized().conjugate() * b.normalized();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

}  // namespace mg
