// Internal to the refinement (solver/refine.cc): the least-squares problem over X, Y and the latent
// robot errors, its cost functions, one solve of it (Stage), and the statistics of its normal
// equations at a solution: the covariance of X and Y and the redundancy of each variance component.
// Frames, units and the noise model as in solver/refine.h and solver/noise_model.h.
//
// Residual layout (every residual divided by its σ, so a good fit has residuals ~ N(0, 1)):
//
// Errors-in-variables (RefineForm::kErrorsInVariables), 12 per stop, unknowns x = (X, Y) and the
// stop's latent robot error e = (e_ω, e_t), the robot pose being G = G_obs · inv([Exp(e_ω), e_t]):
//   rows [0, 3)   robot rotation      e_ω (rad, flange frame)                       σ_rr
//   rows [3, 6)   robot translation   e_t (m, flange frame)                         σ_rt
//   rows [6, 9)   camera rotation     log(R_predᵀ R_obs) (rad)                      σ_cr
//   rows [9, 11)  camera lateral      (t_obs - t_pred) x, y (m, camera frame)       σ_cl
//   row  11       camera depth        (t_obs - t_pred) z (m, along the camera's +z) σ_cd
// with C_pred = T_cam_target that X, Y and G imply: eye-in-hand inv(X) inv(G) Y, eye-to-hand
// inv(X) G Y. Row r belongs to the variance component kEivRowComponent[r].
//
// Weighted poses (RefineForm::kWeightedPoses), 6 per stop, unknowns x only: the camera rows above
// at e = 0, whitened by Σ_camera + J Σ_robot Jᵀ (J = their derivative by e, at the stage's start).
//
// Tangent coordinates of X and Y (LeftPoseManifold): (ω, δt) with R' = Exp(ω) R, t' = t + δt; with
// four-axis data one of them moves only in the five directions of FixedAxisPoseManifold, and the
// statistics below keep the 12 coordinates with that direction projected out.
#pragma once

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/noise_model.h"
#include "solver/refine.h"

namespace handeye::refine_detail {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using PoseBlock = std::array<double, 7>;   // qw qx qy qz tx ty tz
using ErrorBlock = std::array<double, 6>;  // ω (rad), δt (m)

constexpr int kEivResiduals = 12;
constexpr std::array<NoiseComponent, kEivResiduals> kEivRowComponent = {
    NoiseComponent::kRobotRotation,     NoiseComponent::kRobotRotation,
    NoiseComponent::kRobotRotation,     NoiseComponent::kRobotTranslation,
    NoiseComponent::kRobotTranslation,  NoiseComponent::kRobotTranslation,
    NoiseComponent::kCameraRotation,    NoiseComponent::kCameraRotation,
    NoiseComponent::kCameraRotation,    NoiseComponent::kCameraTranslation,
    NoiseComponent::kCameraTranslation, NoiseComponent::kCameraDepth};

// 1/σ of each component (rad⁻¹, m⁻¹), indexed by NoiseComponent.
using Weights = std::array<double, kNoiseComponentCount>;
Weights WeightsFor(const NoiseModel& noise);

// ---------------------------------------------------------------- templated pose algebra

template <typename T>
struct RigidT {
  Eigen::Matrix<T, 3, 3> R;
  Eigen::Matrix<T, 3, 1> t;
};

// A pose of unknowns (Jets) composed with a measured one (double) keeps the constant's products
// scalar by Jet: half the arithmetic of Jet by Jet.
template <typename A, typename B>
using Promoted = typename Eigen::ScalarBinaryOpTraits<A, B>::ReturnType;

template <typename A, typename B>
RigidT<Promoted<A, B>> Compose(const RigidT<A>& a, const RigidT<B>& b) {
  return {a.R * b.R, a.R * b.t + a.t};
}

template <typename T>
RigidT<T> Inverse(const RigidT<T>& a) {
  const Eigen::Matrix<T, 3, 3> Rt = a.R.transpose();
  return {Rt, -(Rt * a.t)};
}

template <typename T>
RigidT<T> FromBlock(const T* block) {
  RigidT<T> p;
  ceres::QuaternionToRotation(block, ceres::ColumnMajorAdapter3x3(p.R.data()));
  p.t = Eigen::Matrix<T, 3, 1>(block[4], block[5], block[6]);
  return p;
}

template <typename T>
RigidT<T> FromError(const T* e) {
  RigidT<T> p;
  ceres::AngleAxisToRotationMatrix(e, ceres::ColumnMajorAdapter3x3(p.R.data()));
  p.t = Eigen::Matrix<T, 3, 1>(e[3], e[4], e[5]);
  return p;
}

template <typename T>
RigidT<T> Cast(const Pose& pose) {
  return {pose.linear().template cast<T>(), pose.translation().template cast<T>()};
}

// The camera rows of the layout above (unwhitened): rotation of R_predᵀ R_obs, then t_obs - t_pred
// in the camera frame. `e` is the latent robot error (nullptr: e = 0). G_obs is measured (TG =
// double) or interpolated at an unknown time (TG = T); C_obs is always measured.
template <typename T, typename TG>
void CameraError(const RigidT<T>& X, const RigidT<T>& Y, const RigidT<TG>& G_obs,
                 const RigidT<double>& C_obs, const T* e, bool in_hand, T* out) {
  const RigidT<T> inv_y = Inverse(Y);
  RigidT<T> left;
  if (e != nullptr) {
    const RigidT<T> G = Compose(G_obs, Inverse(FromError(e)));
    left = in_hand ? Compose(inv_y, G) : Compose(inv_y, Inverse(G));
  } else {
    left = in_hand ? Compose(inv_y, G_obs) : Compose(inv_y, Inverse(G_obs));
  }
  const RigidT<T> inv_pred = Compose(left, X);  // inv(C_pred)
  const Eigen::Matrix<T, 3, 3> R = inv_pred.R * C_obs.R;
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(static_cast<const T*>(R.data())),
                                   out);
  const Eigen::Matrix<T, 3, 1> t_pred = -(inv_pred.R.transpose() * inv_pred.t);
  for (int k = 0; k < 3; ++k) out[3 + k] = C_obs.t(k) - t_pred(k);
}

// ---------------------------------------------------------------- cost functions

struct EivStopCost {
  Pose G_obs, C_obs;
  bool in_hand;
  const Weights* w;  // the stage's, read at every evaluation

  template <typename T>
  bool operator()(const T* x, const T* y, const T* e, T* r) const {
    T c[6];
    CameraError(FromBlock(x), FromBlock(y), Cast<double>(G_obs), Cast<double>(C_obs), e, in_hand,
                c);
    for (int k = 0; k < 6; ++k) r[k] = e[k];
    for (int k = 0; k < 6; ++k) r[6 + k] = c[k];
    for (int k = 0; k < kEivResiduals; ++k) {
      r[k] *= T((*w)[static_cast<std::size_t>(kEivRowComponent[static_cast<std::size_t>(k)])]);
    }
    return true;
  }
};

struct WeightedStopCost {
  Pose G_obs, C_obs;
  bool in_hand;
  const Matrix6d* W;  // whitening, WᵀW = Σ⁻¹; the stage's, read at every evaluation

  template <typename T>
  bool operator()(const T* x, const T* y, T* r) const {
    T c[6];
    CameraError(FromBlock(x), FromBlock(y), Cast<double>(G_obs), Cast<double>(C_obs),
                static_cast<const T*>(nullptr), in_hand, c);
    for (int i = 0; i < 6; ++i) {
      r[i] = T(0.0);
      for (int j = 0; j < 6; ++j) r[i] += T((*W)(i, j)) * c[j];
    }
    return true;
  }
};

// A pose block on SE(3) with the tangent coordinates above.
class LeftPoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

// ---------------------------------------------------------------- state and one stage

PoseBlock ToBlock(const Pose& pose);
Pose FromBlockPose(const PoseBlock& block);

struct ProblemData {
  std::span<const PosePair> pairs;
  bool in_hand = true;
  RefineForm form = RefineForm::kErrorsInVariables;
  // Four-axis data: X's (or Y's) translation along the axis held (solver/axis_manifold.h); its
  // Jacobian column is projected out, so the covariance is zero along it.
  std::optional<FixedAxisTranslation> fixed_axis;
};

struct State {
  PoseBlock x{}, y{};
  std::vector<ErrorBlock> e;  // latent robot errors, one per pair (errors-in-variables)
};

// Whitening of the camera rows at (X, Y) with the robot error marginalised to first order.
Matrix6d MarginalWhitening(const ProblemData& data, const Weights& w, const PosePair& pair,
                           const RigidT<double>& X, const RigidT<double>& Y);
// Whitened squared camera residual of each stop, robot error marginalised (≈ χ²₆ for a good stop).
std::vector<double> MarginalChi2(const ProblemData& data, const Weights& w, const PoseBlock& x,
                                 const PoseBlock& y);

// The problem linearised at a point, per used stop: residuals and Jacobians before whitening
// (errors-in-variables) or as whitened by the stage (weighted poses, rows 6..11 zero). A by the
// tangent coordinates of (X, Y), B by the latent error (zero for weighted poses).
struct StopLinearisation {
  Eigen::Matrix<double, kEivResiduals, 1> r;
  Eigen::Matrix<double, kEivResiduals, 12> A;
  Eigen::Matrix<double, kEivResiduals, 6> B;
};
struct Linearisation {
  RefineForm form = RefineForm::kErrorsInVariables;
  std::vector<StopLinearisation> stops;
};

// The weighted linear least squares of a linearisation: its Gauss-Newton step eliminated, the
// statistics at the step's end. Covariances are at the given σ (no scale applied).
struct FitStatistics {
  bool ok = false;
  Matrix12d covariance = Matrix12d::Zero();  // of (X, Y)'s tangent coordinates
  // Errors-in-variables only, per variance component: the sum of squared whitened residuals, its
  // redundancy r_k = Σ over its rows of (1 - h_ii), h the hat matrix of the whitened problem
  // (Σ_k r_k = 6·stops - 12), and its part of the covariance (they sum to `covariance`).
  std::array<double, kNoiseComponentCount> weighted_ss{};
  std::array<double, kNoiseComponentCount> redundancy{};
  std::array<Matrix12d, kNoiseComponentCount> contribution{};
  double total_ss = 0.0;  // Σ of all squared whitened residuals
  // Errors-in-variables: rows per component, and ln det of the whitened information matrix of all
  // unknowns (X, Y and the latent errors), for the restricted likelihood of the σ's.
  std::array<double, kNoiseComponentCount> rows{};
  double log_det_information = 0.0;
  // Serial correlation of the stops' errors in the order given (a drifting cell, a slow time
  // offset): z score of the lag-1 correlation of consecutive stops' whitened residuals (≈ N(0, 1)
  // for independent stops), that correlation, and the heteroscedasticity-and-autocorrelation
  // consistent covariance of (X, Y) (Newey–West sandwich, Bartlett weights, Andrews' AR(1)
  // bandwidth).
  double serial_z = 0.0;
  double serial_correlation = 0.0;
  Matrix12d hac_covariance = Matrix12d::Zero();
};
// How much of FitStatistics to compute: a variance-component step needs only the sums, the
// redundancies and the likelihood terms (kNoiseStep leaves contribution, serial_z,
// serial_correlation and hac_covariance at zero: most of the cost at few stops).
enum class FitDetail { kNoiseStep, kFull };
FitStatistics WeightedFit(const Linearisation& lin, const Weights& w,
                          FitDetail detail = FitDetail::kFull);

// One least-squares problem over the stops with use[k], on `state` (solved in place). Cost
// functions read the stage's weights, so SetWeights re-weights without rebuilding.
class Stage {
 public:
  // cauchy_a > 0: Cauchy loss of that scale (whitened norm units); kPlainLeastSquares: none.
  static constexpr double kPlainLeastSquares = 0.0;
  Stage(const ProblemData& data, State& state, std::vector<bool> use, const Weights& w,
        double cauchy_a);
  void SetWeights(const Weights& w);  // the weighted form re-linearises its whitening here
  // Returns whether the solution is usable; adds the iterations taken to *iterations.
  bool Solve(int max_iterations, double function_tolerance, int* iterations);
  Linearisation Linearise() const;
  FitStatistics Statistics() const { return WeightedFit(Linearise(), w_); }

 private:
  const ProblemData& data_;
  State& state_;
  std::vector<bool> use_;
  Weights w_;
  std::vector<Matrix6d> whitening_;  // weighted form, one per pair
  std::vector<ceres::CostFunction*>
      costs_;  // one per pair (nullptr when not used); owned by problem_
  std::unique_ptr<ceres::Problem> problem_;
};

}  // namespace handeye::refine_detail
