#include "solver/idq.h"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "solver/chebyshev_lp.h"

namespace handeye {

namespace {

// Z: a 4x3 orthonormal basis of q's orthogonal complement, so that q' = Z y satisfies q·q' = 0.
Eigen::Matrix<double, 4, 3> ComplementBasis(const QuatWxyz& q) {
  Eigen::HouseholderQR<Eigen::Matrix<double, 4, 1>> qr(q);
  const Eigen::Matrix4d Q = qr.householderQ() * Eigen::Matrix4d::Identity();
  return Q.rightCols<3>();
}

}  // namespace

IdqRotation IdqRealPart(std::span<const MotionDualQuats> motions) {
  Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
  for (const MotionDualQuats& m : motions) {
    const Eigen::Matrix4d K = KMatrix(m.a.real, m.b.real);
    normal.noalias() += K.transpose() * K;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(normal);
  QuatWxyz q = eigen.eigenvectors().col(0).normalized();
  if (q(0) < 0) q = -q;
  return {q, eigen.eigenvalues()};
}

Result<IdqDualPart> IdqDualPartFor(std::span<const MotionDualQuats> motions, const QuatWxyz& q,
                                   TranslationNorm norm) {
  const Eigen::Index n = static_cast<Eigen::Index>(motions.size());
  const Eigen::Matrix<double, 4, 3> Z = ComplementBasis(q);
  Eigen::MatrixXd LZ(4 * n, 3);
  Eigen::VectorXd c(4 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const MotionDualQuats& m = motions[static_cast<std::size_t>(i)];
    LZ.middleRows<4>(4 * i) = KMatrix(m.a.real, m.b.real) * Z;
    c.segment<4>(4 * i) = -KMatrix(m.a.dual, m.b.dual) * q;
  }
  Eigen::Vector3d y;
  if (norm == TranslationNorm::kL2) {
    y = LZ.colPivHouseholderQr().solve(c);
  } else {
    Result<ChebyshevFit> fit = SolveChebyshev(LZ, c);
    if (!fit) return fit.error();
    y = fit->y;
  }
  IdqDualPart out;
  out.q_dual = Z * y;
  out.tau = (LZ * y - c).cwiseAbs().maxCoeff();
  return out;
}

Result<HandEyeEstimate> SolveIdq(std::span<const Motion> motions, TranslationNorm norm) {
  const std::vector<MotionDualQuats> dual_quats = NormalisedMotionDualQuats(motions);
  const IdqRotation rotation = IdqRealPart(dual_quats);
  Result<IdqDualPart> dual = IdqDualPartFor(dual_quats, rotation.q, norm);
  if (!dual) return dual.error();
  HandEyeEstimate estimate;
  estimate.X = PoseFromDualQuat({rotation.q, dual->q_dual});
  estimate.tau = dual->tau;
  return estimate;
}

}  // namespace handeye
