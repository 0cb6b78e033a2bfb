#include "solver/axis_manifold.h"

namespace handeye {

FixedAxisPoseManifold::FixedAxisPoseManifold(std::unique_ptr<ceres::Manifold> pose,
                                             const Eigen::Vector3d& axis)
    : pose_(std::move(pose)) {
  const Eigen::Vector3d k = axis.normalized();
  const Eigen::Vector3d helper =
      std::abs(k.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = (helper - helper.dot(k) * k).normalized();
  const Eigen::Vector3d v = k.cross(u);
  basis_.setZero();
  basis_.topLeftCorner<3, 3>().setIdentity();
  basis_.block<3, 1>(3, 3) = u;
  basis_.block<3, 1>(3, 4) = v;
}

bool FixedAxisPoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  const Eigen::Matrix<double, 6, 1> full =
      basis_ * Eigen::Map<const Eigen::Matrix<double, 5, 1>>(delta);
  return pose_->Plus(x, full.data(), x_plus_delta);
}

bool FixedAxisPoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> full;
  if (!pose_->PlusJacobian(x, full.data())) return false;
  Eigen::Map<Eigen::Matrix<double, 7, 5, Eigen::RowMajor>> out(jacobian);
  out = full * basis_;
  return true;
}

bool FixedAxisPoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  Eigen::Matrix<double, 6, 1> full;
  if (!pose_->Minus(y, x, full.data())) return false;
  Eigen::Map<Eigen::Matrix<double, 5, 1>> out(y_minus_x);
  out = basis_.transpose() * full;
  return true;
}

bool FixedAxisPoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> full;
  if (!pose_->MinusJacobian(x, full.data())) return false;
  Eigen::Map<Eigen::Matrix<double, 5, 7, Eigen::RowMajor>> out(jacobian);
  out = basis_.transpose() * full;
  return true;
}

}  // namespace handeye
