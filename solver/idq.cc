#include "solver/idq.h"

#include <Eigen/QR>
#include <Eigen/SVD>

#include "solver/chebyshev_lp.h"
#include "solver/streaming_qr.h"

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
  // The right singular vector of the stacked L for its smallest singular value, through the R of a
  // streaming QR: O(1) memory like the 4x4 accumulator Σ KᵢᵀKᵢ, without squaring L's condition.
  StreamingQr<4> qr;
  for (const MotionDualQuats& m : motions) qr.Add(KMatrix(m.a.real, m.b.real));
  Eigen::JacobiSVD<Eigen::Matrix4d> svd(qr.R(), Eigen::ComputeFullV);
  QuatWxyz q = svd.matrixV().col(3).normalized();
  if (q(0) < 0) q = -q;
  return {q, svd.singularValues()};
}

IdqTranslationSystem BuildIdqTranslationSystem(std::span<const MotionDualQuats> motions,
                                               const QuatWxyz& q) {
  const auto n = static_cast<Eigen::Index>(motions.size());
  IdqTranslationSystem system{ComplementBasis(q), Eigen::MatrixXd(4 * n, 3),
                              Eigen::VectorXd(4 * n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const MotionDualQuats& m = motions[static_cast<std::size_t>(i)];
    system.LZ.middleRows<4>(4 * i) = KMatrix(m.a.real, m.b.real) * system.Z;
    system.c.segment<4>(4 * i) = -KMatrix(m.a.dual, m.b.dual) * q;
  }
  return system;
}

Result<IdqDualPart> IdqDualPartFor(std::span<const MotionDualQuats> motions, const QuatWxyz& q,
                                   TranslationNorm norm) {
  const auto [Z, LZ, c] = BuildIdqTranslationSystem(motions, q);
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
