// The refinement's analytic stop cost (solver/eiv_stop_cost.h) against its definition by
// automatic differentiation (EivStopCost, solver/refine_problem.h): the same residuals and the
// same Jacobians in tangent coordinates, at random poses and non-zero latent errors, in both
// configurations.
#include "solver/eiv_stop_cost.h"

#include <gtest/gtest.h>

#include <array>

#include "solver/refine_problem.h"
#include "solver/simulation.h"

namespace handeye::refine_detail {
namespace {

using AmbientJacobian = Eigen::Matrix<double, kEivResiduals, 7, Eigen::RowMajor>;
using ErrorJacobian = Eigen::Matrix<double, kEivResiduals, 6, Eigen::RowMajor>;
using TangentJacobian = Eigen::Matrix<double, kEivResiduals, 6>;

struct Evaluation {
  Eigen::Matrix<double, kEivResiduals, 1> r;
  TangentJacobian x, y, e;  // by the tangent coordinates of X and Y, and by e
};

Evaluation Evaluate(const ceres::CostFunction& cost, const PoseBlock& x, const PoseBlock& y,
                    const ErrorBlock& e) {
  AmbientJacobian jx, jy;
  ErrorJacobian je;
  const double* parameters[3] = {x.data(), y.data(), e.data()};
  double* jacobians[3] = {jx.data(), jy.data(), je.data()};
  Evaluation out;
  EXPECT_TRUE(cost.Evaluate(parameters, out.r.data(), jacobians));
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> px, py;
  LeftPoseManifold().PlusJacobian(x.data(), px.data());
  LeftPoseManifold().PlusJacobian(y.data(), py.data());
  out.x = jx * px;
  out.y = jy * py;
  out.e = je;
  return out;
}

void ExpectSameCost(bool in_hand, std::uint64_t seed) {
  Rng rng(seed);
  const Pose X = RandomPose(rng, 3.0, 0.2), Y = RandomPose(rng, 3.0, 1.0);
  const Pose G_obs = RandomPose(rng, 3.0, 1.0);
  const Pose C_obs =
      Perturb(in_hand ? Pose(X.inverse() * G_obs.inverse() * Y) : Pose(X.inverse() * G_obs * Y),
              2.0, 0.01, rng);
  ErrorBlock e{};
  const Eigen::Vector3d e_rot = 0.05 * RandomUnitVector(rng), e_t = 0.01 * RandomUnitVector(rng);
  for (std::size_t k = 0; k < 3; ++k) {
    e[k] = e_rot(static_cast<Eigen::Index>(k));
    e[3 + k] = e_t(static_cast<Eigen::Index>(k));
  }
  const Weights w = {1 / 3e-4, 1 / 2e-4, 1 / 2e-3, 1 / 5e-4, 1 / 9e-4};
  const ceres::AutoDiffCostFunction<EivStopCost, kEivResiduals, 7, 7, 6> automatic(
      new EivStopCost{G_obs, C_obs, in_hand, &w});
  const EivStopAnalyticCost analytic(G_obs, C_obs, in_hand, &w);
  const PoseBlock x = ToBlock(X), y = ToBlock(Y);
  const Evaluation a = Evaluate(automatic, x, y, e), b = Evaluate(analytic, x, y, e);
  const auto scale = [](const auto& m) { return std::max(1.0, m.cwiseAbs().maxCoeff()); };
  EXPECT_LT((a.r - b.r).cwiseAbs().maxCoeff(), 1e-9 * scale(a.r)) << "residuals, seed " << seed;
  EXPECT_LT((a.x - b.x).cwiseAbs().maxCoeff(), 1e-9 * scale(a.x)) << "by X, seed " << seed;
  EXPECT_LT((a.y - b.y).cwiseAbs().maxCoeff(), 1e-9 * scale(a.y)) << "by Y, seed " << seed;
  EXPECT_LT((a.e - b.e).cwiseAbs().maxCoeff(), 1e-9 * scale(a.e)) << "by e, seed " << seed;
}

TEST(EivStopCost, AnalyticEqualsAutomaticEyeInHand) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) ExpectSameCost(true, seed);
}

TEST(EivStopCost, AnalyticEqualsAutomaticEyeToHand) {
  for (std::uint64_t seed = 1; seed <= 50; ++seed) ExpectSameCost(false, seed);
}

TEST(EivStopCost, ResidualsOnlyWithoutJacobians) {
  Rng rng(3);
  const Pose G_obs = RandomPose(rng, 3.0, 1.0), C_obs = RandomPose(rng, 3.0, 1.0);
  const Weights w = {1, 1, 1, 1, 1};
  const EivStopAnalyticCost cost(G_obs, C_obs, true, &w);
  const PoseBlock x = ToBlock(Pose::Identity()), y = ToBlock(Pose::Identity());
  const ErrorBlock e{0.1, 0, 0, 0, 0, 0.2};
  const double* parameters[3] = {x.data(), y.data(), e.data()};
  std::array<double, kEivResiduals> r{};
  ASSERT_TRUE(cost.Evaluate(parameters, r.data(), nullptr));
  EXPECT_DOUBLE_EQ(r[0], 0.1);  // the robot rows are the latent error itself (unit weights)
  EXPECT_DOUBLE_EQ(r[5], 0.2);
}

}  // namespace
}  // namespace handeye::refine_detail
