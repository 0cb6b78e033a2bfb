#include "solver/tsai_lenz.h"

#include <Eigen/QR>
#include <cmath>

#include "solver/motion_quaternions.h"
#include "solver/park_martin.h"

namespace handeye {

namespace {

// Rotation of a modified Rodrigues vector P = 2 sin(θ/2) n (Tsai–Lenz eq. 10).
Eigen::Matrix3d RotationFromModifiedRodrigues(const Eigen::Vector3d& P) {
  const double p2 = P.squaredNorm();
  return (1.0 - 0.5 * p2) * Eigen::Matrix3d::Identity() +
         0.5 * (P * P.transpose() + std::sqrt(std::max(0.0, 4.0 - p2)) * Skew(P));
}

}  // namespace

Result<HandEyeEstimate> SolveTsaiLenz(std::span<const Motion> motions) {
  const std::vector<MotionDualQuats> dual_quats = NormalisedMotionDualQuats(motions);
  const auto n = static_cast<Eigen::Index>(dual_quats.size());
  Eigen::MatrixXd lhs(3 * n, 3);
  Eigen::VectorXd rhs(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const MotionDualQuats& m = dual_quats[static_cast<std::size_t>(i)];
    const Eigen::Vector3d P_A = 2.0 * m.a.real.tail<3>();
    const Eigen::Vector3d P_B = 2.0 * m.b.real.tail<3>();
    lhs.middleRows<3>(3 * i) = Skew(P_A + P_B);
    rhs.segment<3>(3 * i) = P_B - P_A;
  }
  const Eigen::Vector3d x = lhs.colPivHouseholderQr().solve(rhs);
  const Eigen::Vector3d P_X = 2.0 * x / std::sqrt(1.0 + x.squaredNorm());
  const Eigen::Matrix3d R_X = RotationFromModifiedRodrigues(P_X);
  HandEyeEstimate estimate;
  estimate.X = MakePose(R_X, LeastSquaresTranslation(motions, R_X));
  return estimate;
}

}  // namespace handeye
