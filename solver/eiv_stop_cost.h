// The errors-in-variables residual of one stop (solver/refine_problem.h, "Residual layout") with
// its Jacobians written out: the refinement's hot loop. EivStopCost there is the same residual by
// automatic differentiation, kept as the definition this one is tested against
// (tests/eiv_stop_cost_test.cc).
//
// Derivatives are taken in tangent coordinates - X and Y perturbed on the left (R' = Exp(ω) R,
// t' = t + δt, as LeftPoseManifold), the latent error e directly - and handed to Ceres in the
// 7-parameter (quaternion w x y z, translation) ambient coordinates of X and Y as J_tangent ·
// MinusJacobian, which LeftPoseManifold::PlusJacobian maps back to J_tangent exactly.
#pragma once

#include <ceres/sized_cost_function.h>

#include "solver/geometry.h"
#include "solver/refine_problem.h"

namespace handeye::refine_detail {

class EivStopAnalyticCost final : public ceres::SizedCostFunction<kEivResiduals, 7, 7, 6> {
 public:
  // `w`: the stage's weights, read at every evaluation (Stage::SetWeights re-weights in place).
  EivStopAnalyticCost(const Pose& G_obs, const Pose& C_obs, bool in_hand, const Weights* w);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  RigidT<double> G_obs_, C_obs_;
  bool in_hand_;
  const Weights* w_;
};

}  // namespace handeye::refine_detail
