#include "solver/park_martin.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <vector>

namespace handeye {

namespace {

Eigen::Matrix3d PolarRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixV() * D * svd.matrixU().transpose();
}

// Rank of M = Σ β αᵀ is at least 2 exactly when two motions rotate about different axes.
bool FixesRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M);
  const auto& s = svd.singularValues();
  return s(0) > 0.0 && s(1) > 1e-6 * s(0);
}

Eigen::Matrix3d LogMapCorrelation(std::span<const Motion> motions, double max_angle_rad) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const Motion& m : motions) {
    const Eigen::Vector3d alpha = RotationVectorFromRotation(m.A.linear());
    const Eigen::Vector3d beta = RotationVectorFromRotation(m.B.linear());
    if (alpha.norm() > max_angle_rad || beta.norm() > max_angle_rad) continue;
    M += beta * alpha.transpose();
  }
  return M;
}

}  // namespace

Eigen::Matrix3d ParkMartinRotation(std::span<const Motion> motions) {
  return PolarRotation(LogMapCorrelation(motions, kPi));
}

Eigen::Matrix3d SignFreeRotationEstimate(std::span<const Motion> motions) {
  const Eigen::Matrix3d M = LogMapCorrelation(motions, DegToRad(170.0));
  return FixesRotation(M) ? PolarRotation(M) : ParkMartinRotation(motions);
}

Eigen::Vector3d LeastSquaresTranslation(std::span<const Motion> motions,
                                        const Eigen::Matrix3d& R_X) {
  // Normal equations accumulated in 3x3: O(1) memory in the number of motions.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Motion& m : motions) {
    const Eigen::Matrix3d C = m.A.linear() - Eigen::Matrix3d::Identity();
    const Eigen::Vector3d d = R_X * m.B.translation() - m.A.translation();
    normal += C.transpose() * C;
    rhs += C.transpose() * d;
  }
  return normal.ldlt().solve(rhs);
}

Result<HandEyeEstimate> SolveParkMartin(std::span<const Motion> motions) {
  const Eigen::Matrix3d R_X = ParkMartinRotation(motions);
  HandEyeEstimate estimate;
  estimate.X = MakePose(R_X, LeastSquaresTranslation(motions, R_X));
  return estimate;
}

}  // namespace handeye
