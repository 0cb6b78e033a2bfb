// IDQ against an independent implementation of docs/conventions.md "Methods", written here from the
// formulas alone: K from its printed block form, the rotation by an SVD of the stacked L, and the
// L∞ step by enumerating the vertices of the Chebyshev problem instead of a simplex solver.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>

#include "solver/idq.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

using Vec4 = Eigen::Vector4d;

// K(a, b) = [[a0-b0, -(av-bv)ᵀ], [av-bv, (a0-b0) I3 + [av+bv]x]]
Eigen::Matrix4d ReferenceK(const Vec4& a, const Vec4& b) {
  const Eigen::Vector3d d = a.tail<3>() - b.tail<3>(), s = a.tail<3>() + b.tail<3>();
  Eigen::Matrix3d S;
  S << 0, -s.z(), s.y(), s.z(), 0, -s.x(), -s.y(), s.x(), 0;
  Eigen::Matrix4d K;
  K(0, 0) = a(0) - b(0);
  K.block<1, 3>(0, 1) = -d.transpose();
  K.block<3, 1>(1, 0) = d;
  K.block<3, 3>(1, 1) = (a(0) - b(0)) * Eigen::Matrix3d::Identity() + S;
  return K;
}

// (real, dual) of a pose, Hamilton, scalar first, real.w >= 0.
std::pair<Vec4, Vec4> ReferenceDualQuat(const Pose& T) {
  Eigen::Quaterniond r(T.linear());
  if (r.w() < 0) r.coeffs() = -r.coeffs();
  const Eigen::Quaterniond t(0, T.translation().x(), T.translation().y(), T.translation().z());
  const Eigen::Quaterniond d = t * r;
  return {Vec4(r.w(), r.x(), r.y(), r.z()), 0.5 * Vec4(d.w(), d.x(), d.y(), d.z())};
}

struct ReferenceResult {
  Pose X;
  double tau;
};

// min_y max_k |(M y - c)_k| by enumerating every vertex: 4 active rows with signs, s_k (M_k y -
// c_k) = τ, solved exactly; the feasible vertex of least τ is the optimum.
std::pair<Eigen::Vector3d, double> ChebyshevByVertices(const Eigen::MatrixXd& M,
                                                       const Eigen::VectorXd& c) {
  const int n = static_cast<int>(M.rows());
  double best_tau = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_y = Eigen::Vector3d::Zero();
  int rows[4];
  for (rows[0] = 0; rows[0] < n; ++rows[0])
    for (rows[1] = rows[0] + 1; rows[1] < n; ++rows[1])
      for (rows[2] = rows[1] + 1; rows[2] < n; ++rows[2])
        for (rows[3] = rows[2] + 1; rows[3] < n; ++rows[3])
          for (int signs = 0; signs < 16; ++signs) {
            Eigen::Matrix4d A;
            Eigen::Vector4d rhs;
            for (int k = 0; k < 4; ++k) {
              const double s = ((signs >> k) & 1) ? 1.0 : -1.0;
              A.block<1, 3>(k, 0) = s * M.row(rows[k]);
              A(k, 3) = -1.0;
              rhs(k) = s * c(rows[k]);
            }
            Eigen::FullPivLU<Eigen::Matrix4d> lu(A);
            if (!lu.isInvertible()) continue;
            const Eigen::Vector4d x = lu.solve(rhs);
            if (x(3) < 0 || x(3) >= best_tau) continue;
            const double tau = (M * x.head<3>() - c).cwiseAbs().maxCoeff();
            if (tau <= x(3) * (1 + 1e-9) + 1e-15) {
              best_tau = x(3);
              best_y = x.head<3>();
            }
          }
  return {best_y, best_tau};
}

ReferenceResult ReferenceIdq(const std::vector<Motion>& motions) {
  const int n = static_cast<int>(motions.size());
  Eigen::MatrixXd L(4 * n, 4), L_dual(4 * n, 4);
  for (int i = 0; i < n; ++i) {
    const auto [a, a_dual] = ReferenceDualQuat(motions[i].A);
    const auto [b, b_dual] = ReferenceDualQuat(motions[i].B);
    L.middleRows<4>(Eigen::Index{4} * i) = ReferenceK(a, b);
    L_dual.middleRows<4>(Eigen::Index{4} * i) = ReferenceK(a_dual, b_dual);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(L, Eigen::ComputeFullV);
  Vec4 q = svd.matrixV().col(3);
  if (q(0) < 0) q = -q;
  // q' = Z y with Z the other right singular vectors: an orthonormal basis of q's complement.
  const Eigen::Matrix<double, 4, 3> Z = svd.matrixV().leftCols<3>();
  const Eigen::VectorXd c = -L_dual * q;
  const auto [y, tau] = ChebyshevByVertices(L * Z, c);
  const Vec4 q_dual = Z * y;
  const Eigen::Quaterniond qq(q(0), q(1), q(2), q(3)),
      qd(q_dual(0), q_dual(1), q_dual(2), q_dual(3));
  const Eigen::Quaterniond t = qd * qq.conjugate();
  return {MakePose(qq.toRotationMatrix(), 2.0 * Eigen::Vector3d(t.x(), t.y(), t.z())), tau};
}

class IdqReference : public ::testing::TestWithParam<Configuration> {};

TEST_P(IdqReference, XAndTauAgreeWithIndependentImplementationOnNoisyData) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Rng rng(seed);
    RunScenario scenario;
    scenario.configuration = GetParam();
    scenario.stops = 5;  // 10 motions, 40 rows: the vertex enumeration stays fast
    scenario.camera_rotation_noise_deg = 0.2;
    scenario.camera_translation_noise_m = 1e-3;
    scenario.robot_rotation_noise_deg = 0.05;
    scenario.robot_translation_noise_m = 0.3e-3;
    const SimulatedRun run = SimulateRun(scenario, rng);
    const std::vector<Motion> motions = FormMotions(run.pairs, GetParam(), Pairing::kAll);

    const ReferenceResult reference = ReferenceIdq(motions);
    const Result<HandEyeEstimate> ours = SolveIdq(motions, TranslationNorm::kLinf);
    ASSERT_TRUE(ours.ok()) << ours.error().ToString();
    EXPECT_TRUE(testing::PosesNear(ours->X, reference.X, 1e-6, 1e-6)) << "seed " << seed;
    EXPECT_NEAR(ours->tau, reference.tau, 1e-6 * std::max(1.0, reference.tau)) << "seed " << seed;
    EXPECT_GT(reference.tau, 1e-6) << "noisy data must give a positive τ";
    // Sanity: near the truth (L∞ on 5 noisy stops is centimetre-level).
    EXPECT_TRUE(testing::PosesNear(ours->X, run.X, DegToRad(2.0), 0.05));
  }
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, IdqReference,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

TEST(IdqReference, L2VariantIsTheConstrainedLeastSquaresSolution) {
  Rng rng(9);
  RunScenario scenario;
  scenario.stops = 8;
  scenario.camera_rotation_noise_deg = 0.1;
  scenario.camera_translation_noise_m = 0.5e-3;
  const SimulatedRun run = SimulateRun(scenario, rng);
  const auto dual_quats =
      NormalisedMotionDualQuats(FormMotions(run.pairs, scenario.configuration, Pairing::kAll));
  const IdqRotation rotation = IdqRealPart(dual_quats);
  const Result<IdqDualPart> l2 = IdqDualPartFor(dual_quats, rotation.q, TranslationNorm::kL2);
  ASSERT_TRUE(l2.ok());
  EXPECT_NEAR(l2->q_dual.dot(rotation.q), 0.0, 1e-14);
  // Optimality: the residual L q' - c is orthogonal to every admissible direction (q's complement).
  Eigen::Vector4d gradient = Eigen::Vector4d::Zero();
  for (const MotionDualQuats& m : dual_quats) {
    const Eigen::Matrix4d K = KMatrix(m.a.real, m.b.real);
    gradient += K.transpose() * (K * l2->q_dual + KMatrix(m.a.dual, m.b.dual) * rotation.q);
  }
  const Eigen::Vector4d tangential = gradient - gradient.dot(rotation.q) * rotation.q;
  EXPECT_LT(tangential.norm(), 1e-12);
}

}  // namespace
}  // namespace handeye
