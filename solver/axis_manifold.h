// A pose manifold with one translation direction held fixed: four-axis data (solver/four_axis.h)
// determine X except its translation along the rotation axis, so the refinement moves the
// constrained block (X, or Y when Y's offset along the axis is the constraint) only in the five
// other directions. Needs Ceres (used by solver/refine.cc only).
#pragma once

#include <ceres/manifold.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

namespace handeye {

// Wraps a 7-ambient / 6-tangent pose manifold whose tangent is (ω, δt): the tangent here is 5-dim,
// δ6 = B δ5 with B = [I₃ 0; 0 [u v]] (u, v unit, orthogonal to the axis and to each other).
class FixedAxisPoseManifold final : public ceres::Manifold {
 public:
  FixedAxisPoseManifold(std::unique_ptr<ceres::Manifold> pose, const Eigen::Vector3d& axis);

  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 5; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  // B: the 6x5 map from this tangent to the wrapped one (orthonormal columns).
  const Eigen::Matrix<double, 6, 5>& Basis() const { return basis_; }

 private:
  std::unique_ptr<ceres::Manifold> pose_;
  Eigen::Matrix<double, 6, 5> basis_;
};

}  // namespace handeye
