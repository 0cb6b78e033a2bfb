// The fine clock offset (issue 16): δ estimated jointly with X and Y by least squares over the
// camera samples, each compared with the robot pose interpolated at its camera time + δ
// (robot time = camera time + δ). Residuals and frames as the camera rows of
// solver/refine_problem.h (rotation log(R_predᵀ R_obs) in rad, translation t_obs - t_pred in m in
// the camera frame); the robot's errors and the interpolation's are folded into them.
#pragma once

#include <span>
#include <vector>

#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/noise_model.h"
#include "solver/pose_interpolation.h"
#include "solver/status.h"

namespace handeye {

struct TimeOffsetFit {
  Pose X = Pose::Identity();
  Pose Y = Pose::Identity();
  double offset_s = 0.0;
  // Standard error of offset_s: the larger of the least-squares covariance scaled by the residual
  // variance and its Newey–West (serial-correlation consistent) form, since neighbouring samples
  // share interpolation and model errors.
  double sd_s = 0.0;
  int samples = 0;   // camera samples in the final fit
  int outliers = 0;  // left out of it: whitened squared residual above kOffsetOutlierChi2
  double rotation_sigma_rad = 0.0;  // residual scatter of the final fit, per axis
  double translation_sigma_m = 0.0;
};

// A sample is left out of the final fit above this whitened squared residual (χ² with 6 degrees
// of freedom; p ≈ 4e-5 for a good sample, as RefineOptions::outlier_chi2).
inline constexpr double kOffsetOutlierChi2 = 30.0;

// Starts from (X0, Y0, offset0_s); `prior` gives the first weights (camera σ with the robot's
// added), then each of rotation and translation is weighted by its own residual scatter (robust
// first, to find outliers, then from the kept samples). camera_t_s on the camera's clock, from
// the trajectory's origin; every camera_t_s + offset0_s inside the trajectory.
// With estimate_offset false δ stays offset0_s (sd 0): X and Y and the scatter alone, for the
// consistency screen below.
Result<TimeOffsetFit> FitTimeOffset(const PoseTrajectory& robot, std::span<const double> camera_t_s,
                                    std::span<const Pose> camera_T_cam_target,
                                    Configuration configuration, const Pose& X0, const Pose& Y0,
                                    double offset0_s, const NoiseModel& prior,
                                    bool estimate_offset = true);

// Fewer than 3 of the trustworthy camera samples agree with the joint fit (the fit's own screen
// and the stream's after it): the data cannot fix X, Y and δ.
Error TooFewAgreeingSamples(std::size_t agreeing, std::size_t trustworthy);

// Each camera sample's whitened squared residual at the fit's X, Y and δ, whitened by the fit's
// scatter (≈ χ² with 6 degrees of freedom for a sample consistent with the others).
std::vector<double> SampleChi2(const PoseTrajectory& robot, std::span<const double> camera_t_s,
                               std::span<const Pose> camera_T_cam_target,
                               Configuration configuration, const TimeOffsetFit& fit);

}  // namespace handeye
