#include "core/sensors/calibration.h"

#include <Eigen/SVD>
#include <cmath>

#include "core/base/error.h"

namespace mg {
namespace {
double rms_residual(const Eigen::Quaterniond& q, const std::vector<Eigen::Vector3d>& m,
                    const std::vector<Eigen::Vector3d>& v) {
  double s = 0;
  for (std::size_t i = 0; i < m.size(); ++i) s += (q * m[i] - v[i]).squaredNorm();
  return std::sqrt(s / static_cast<double>(m.size()));
}
}  // namespace

Calibration calibrate_still(const std::vector<Eigen::Vector3d>& measured,
                            const std::vector<Eigen::Vector3d>& expected) {
  if (measured.empty() || measured.size() != expected.size())
    throw InvalidArgument("calibration needs matching, non-empty samples");
  Eigen::Vector3d m = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < measured.size(); ++i) m += measured[i], v += expected[i];
  if (m.norm() < 1e-9 || v.norm() < 1e-9) throw InvalidArgument("still calibration needs a gravity reading");
  Calibration c;
  c.orientation = Eigen::Quaterniond::FromTwoVectors(m, v);
  c.samples = static_cast<int>(measured.size());
  c.residual_g = rms_residual(c.orientation, measured, expected);
  return c;
}

Calibration calibrate_motion(const std::vector<Eigen::Vector3d>& measured, const std::vector<Eigen::Vector3d>& virt) {
  if (measured.size() < 3 || measured.size() != virt.size())
    throw InvalidArgument("calibration needs at least 3 matching samples");
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < measured.size(); ++i) h += virt[i] * measured[i].transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;  // a rotation, never a mirror
  const Eigen::Matrix3d r = svd.matrixU() * d * svd.matrixV().transpose();
  Calibration c;
  c.orientation = Eigen::Quaterniond(r).normalized();
  c.samples = static_cast<int>(measured.size());
  c.residual_g = rms_residual(c.orientation, measured, virt);
  return c;
}

}  // namespace mg
