// Maximum-likelihood refinement of X and Y over the absolute pose pairs (issue 5), started from a
// closed-form estimate, with a robust stage, per-stop outlier flags and the covariance of X.
//
// Measurement model (the one solver/simulation.h draws from): each observed pose is the true pose
// times a Gaussian error in its own frame, T_obs = T · [Exp(ω), δt] with ω ~ N(0, σ_r² I) (rad) and
// δt ~ N(0, σ_t² I) (m), independently for the robot pose G_i (σ_r, σ_t of the robot) and the
// camera pose C_i (those of the camera). The true poses satisfy G_i X C_i = Y (eye-in-hand) or
// inv(G_i) X C_i = Y (eye-to-hand).
//
// Two forms of the likelihood:
// - errors-in-variables (default): unknowns X, Y and one latent robot pose per stop; residuals are
//   the robot error (observed vs latent G_i) and the camera error (observed C_i vs the C_i that X,
//   Y and the latent G_i predict), each whitened by its σ. This is the exact likelihood.
// - weighted poses: unknowns X and Y only; the camera error at the observed G_i, whitened by the
//   camera covariance plus the robot covariance propagated to first order (at the start estimate).
//   The latent poses marginalised to first order: nearly the same optimum, far fewer unknowns.
//
// Uncertainty and flags are in "error coordinates" of X: rotation vector ω with R_est = Exp(ω)
// R_true (rad, in X's parent frame: the flange eye-in-hand, the base eye-to-hand) and t_est -
// t_true (m).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/status.h"

namespace handeye {

// Standard deviations per axis of the pose errors. Only their ratios shape the estimate; their
// overall size is rescaled from the residuals when RefineOptions::estimate_scale is set. The
// defaults are a typical industrial cell (docs/conventions.md "Simulation scenarios").
struct NoiseModel {
  double robot_rotation_deg = 0.02;
  double robot_translation_m = 0.2e-3;
  double camera_rotation_deg = 0.1;
  double camera_translation_m = 0.5e-3;
};

enum class RefineForm {
  kErrorsInVariables,  // X, Y and latent robot poses: the exact likelihood
  kWeightedPoses,      // X, Y only: robot noise propagated into the camera residual's covariance
};

// Four-axis data (solver/four_axis.h): the block whose translation along `axis` the refinement
// holds at its start value (X's, or Y's when `of_y`); the other directions are estimated.
struct FixedAxisTranslation {
  bool of_y = false;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the block's parent frame
};

struct RefineOptions {
  RefineForm form = RefineForm::kErrorsInVariables;
  NoiseModel noise;
  // Multiply the σ of `noise` by a factor estimated from the residuals (robustly in the robust
  // stage, by χ²/dof over the kept stops at the end). Off: `noise` is taken as exact.
  bool estimate_scale = true;
  // A Cauchy-loss stage before the final least squares, then per-stop outlier flags.
  bool robust = true;
  // Cauchy scale, in units of a typical inlier stop's whitened residual norm (σ-scaled sqrt(6)).
  double cauchy_scale = 1.5;
  // A stop is an outlier when its whitened squared residual (≈ χ² with 6 degrees of freedom for a
  // good stop) exceeds this, after the scale is estimated. 30: p ≈ 4e-5 per good stop.
  double outlier_chi2 = 30.0;
  // Leave flagged stops out of the final least squares (the served X). They stay flagged either
  // way.
  bool exclude_outliers = true;
  // Least-median-of-squares over random 3-stop subsets (closed form on each) for a start that gross
  // errors do not drag: used when its median residual beats the given start's. 0: off.
  int ransac_trials = 0;
  unsigned ransac_seed = 1;
  bool compute_covariance = true;
  int max_iterations = 100;
  std::optional<FixedAxisTranslation> fixed_axis_translation;  // four-axis data only
};

// Covariance of X's error coordinates (see above), order (ω_x, ω_y, ω_z, t_x, t_y, t_z).
struct PoseUncertainty {
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d rotation_std_rad() const;
  Eigen::Vector3d translation_std_m() const;
  double rotation_total_rad() const;   // sqrt of the trace of the rotation block: RMS angle
  double translation_total_m() const;  // sqrt of the trace of the translation block
};

struct StopFit {
  int index = 0;      // arrival index of the pair
  double chi2 = 0.0;  // whitened squared residual, after the scale (≈ χ²₆ for a good stop)
  bool outlier = false;
};

struct Refinement {
  Pose X = Pose::Identity();
  Pose Y = Pose::Identity();
  std::vector<StopFit> stops;  // one per pair, in the order given
  int outlier_count = 0;
  double noise_scale = 1.0;  // factor applied to NoiseModel's σ
  std::optional<PoseUncertainty> uncertainty;
  int iterations = 0;  // all stages together
  bool used_ransac_start = false;
  double duration_ms = 0.0;
};

// Refines (X0, Y0). Fails (kFailed-like errors) when the solver cannot produce a usable solution or
// fewer than 3 stops remain.
Result<Refinement> Refine(std::span<const PosePair> pairs, Configuration configuration,
                          const Pose& X0, const Pose& Y0, const RefineOptions& options = {});

// The Cramér–Rao bound on X's error coordinates for the measurement model above with the given σ
// (the inverse Fisher information of X, Y and the robot poses, X's block). The Fisher information
// is evaluated at the given X, Y and robot poses G_i, with the camera poses made consistent with
// them (C_i = the pose X, Y and G_i imply), so simulated noisy pairs with the true X, Y may be
// passed.
// With `fixed_axis`, the bound of the constrained four-axis problem (zero along a fixed X axis).
PoseUncertainty CramerRaoBound(std::span<const PosePair> pairs, Configuration configuration,
                               const Pose& X, const Pose& Y, const NoiseModel& noise,
                               const std::optional<FixedAxisTranslation>& fixed_axis = {});

}  // namespace handeye
