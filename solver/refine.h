// Maximum-likelihood refinement of X and Y over the absolute pose pairs (issue 5), started from a
// closed-form estimate, with a robust stage, per-stop outlier flags and the covariance of X.
//
// Measurement model (solver/noise_model.h; solver/simulation.h draws from it): Gaussian errors on
// the robot pose G_i (rotation and translation in the flange frame) and on the camera pose C_i
// (rotation; translation lateral and along the optical axis, in the camera frame). The true poses
// satisfy G_i X C_i = Y (eye-in-hand) or inv(G_i) X C_i = Y (eye-to-hand).
//
// Noise model (issue 13): by default its five σ's are estimated jointly with X and Y by
// variance-component estimation (solver/noise_estimation.h) from 6 kept stops on; components the
// user fixed keep their value. A fully fixed model is tested against the residuals (the
// a-posteriori variance factor) and the uncertainty scaled by that factor when the test rejects it.
// The residual layout is documented in solver/refine_problem.h.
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
#include "solver/noise_model.h"
#include "solver/status.h"

namespace handeye {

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

// A start from an earlier solve of the same cell (the daemon's previous calibration of a session,
// issue 18): X and Y in the frames of Refine's X0 and Y0 (X = T_flange_cam eye-in-hand,
// T_base_cam eye-to-hand; Y = T_base_target, T_flange_target), translations in metres, and the
// noise model that solve estimated (NoiseModel's units), the start of the variance-component
// iteration. It is only a start: Refine begins at whichever of it and (X0, Y0) fits the current
// pairs better (the median of the stops' marginal χ² at the prior noise model), so a camera that
// has moved since falls back to the closed form, and the optimum reached is the same either way up
// to the refinement's tolerances. The noise model is used only with the warm X and Y, and only for
// the components the user did not fix.
struct WarmStart {
  Pose X = Pose::Identity();
  Pose Y = Pose::Identity();
  // The previous solve's free estimate (Refinement::noise.free_model): the estimation starts free
  // and chooses the ties again, so that is the start nearest its first fixed point.
  std::optional<NoiseModel> noise;
};

struct RefineOptions {
  RefineForm form = RefineForm::kErrorsInVariables;
  // The start of the estimation, and the value of the components in `noise_fixed`.
  NoiseModel noise;
  NoiseFlags noise_fixed{};  // components the user fixed (indexed by NoiseComponent)
  // Estimate the components not fixed from the residuals (errors-in-variables form, from
  // `noise_min_stops` kept stops on). All fixed: the model is the user's, tested by the residuals.
  // Otherwise (off, too few stops, weighted form): `noise` with an overall scale.
  bool estimate_noise = true;
  int noise_min_stops = 6;
  int max_noise_iterations = 20;
  double noise_tolerance = 0.01;  // stop when no σ changes by more than this fraction
  // When the noise is not estimated: multiply the σ of `noise` by a factor from the residuals
  // (χ²/dof over the kept stops) - always for the defaults, and for a fully fixed model only when
  // the χ² test rejects it. Off: `noise` is taken as exact. The robust
  // stage always scales its Cauchy loss robustly.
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
  // Not used with fixed_axis_translation: the held translation must stay the closed form's (or
  // the constraint's).
  std::optional<WarmStart> warm_start;
};

// Covariance of X's error coordinates (see above), order (ω_x, ω_y, ω_z, t_x, t_y, t_z).
struct PoseUncertainty {
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Vector3d rotation_std_rad() const;
  Eigen::Vector3d translation_std_m() const;
  double rotation_total_rad() const;   // sqrt of the trace of the rotation block: RMS angle
  double translation_total_m() const;  // sqrt of the trace of the translation block
  // Radius that holds the rotation (translation) error with probability 0.95: the χ² quantile of
  // the 3-D Gaussian (Satterthwaite's scaled χ² for unequal axes). Per axis, 95 % is 1.96 σ.
  double rotation_radius95_rad() const;
  double translation_radius95_m() const;
};

struct StopFit {
  int index = 0;      // arrival index of the pair
  double chi2 = 0.0;  // whitened squared residual, after the scale (≈ χ²₆ for a good stop)
  bool outlier = false;
};

// The noise model the final fit used.
struct NoiseFit {
  NoiseModel model;  // σ's of the final fit, before any variance factor
  // Estimated: the free estimate (no ties) the ties were tested against; otherwise `model`. The
  // start of the next warm-started estimation (WarmStart::noise).
  NoiseModel free_model;
  bool estimated = false;  // some components were estimated from the data
  NoiseFlags estimated_components{};
  NoiseFlags fixed_components{};  // the user's
  bool robot_translation_held =
      false;                   // not separable from camera translation (noise_estimation.h)
  bool rotation_tied = false;  // robot rotation σ estimated in the prior's ratio to the camera's
  bool depth_tied = false;     // camera depth σ estimated in the prior's ratio to the lateral σ
  // A-posteriori variance factor σ0²: squared whitened residuals over their redundancy (≈ 1 when
  // the model fits).
  double variance_factor = 1.0;
  bool scaled = false;  // uncertainty and outlier test scaled by variance_factor
  // Estimated model: the variances of X's rotation and translation multiplied by these Student-t
  // factors ν/(ν-2), ν the Satterthwaite degrees of freedom of the estimated σ's they rest on.
  double inflation_rotation = 1.0, inflation_translation = 1.0;
  // Lag-1 correlation of consecutive stops' whitened residuals (order given). When significant
  // (z > 2.576), the variances are also multiplied by these factors: the Newey–West covariance
  // over the model's, where larger (1 otherwise).
  double serial_correlation = 0.0;
  double serial_inflation_rotation = 1.0, serial_inflation_translation = 1.0;
  int iterations = 0;  // variance-component iterations
};

struct Refinement {
  Pose X = Pose::Identity();
  Pose Y = Pose::Identity();
  std::vector<StopFit> stops;  // one per pair, in the order given
  int outlier_count = 0;
  double noise_scale = 1.0;  // factor applied to noise.model's σ (√variance_factor when scaled)
  NoiseFit noise;
  std::optional<PoseUncertainty> uncertainty;
  int iterations = 0;  // Ceres iterations of all stages together (noise.iterations: the σ steps)
  bool used_ransac_start = false;
  bool warm_started = false;  // began at options.warm_start (it fit the pairs better than X0, Y0)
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
