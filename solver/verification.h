// Does X still hold? One new pose pair tested against the camera pose X and Y predict: the
// camera error E = inv(C_pred) C_obs (solver/pose_information.h) with the covariance of the solve
// (X, Y) propagated to it plus the camera and robot noise, and a χ² test with 6 degrees of freedom.
#pragma once

#include <optional>

#include "solver/pose_information.h"

namespace handeye {

// P(χ²₆ > x), exact: e^(-x/2) (1 + x/2 + x²/8).
double Chi2SurvivalDof6(double x);

struct VerificationResult {
  double rotation_deg = 0.0;   // angle of E
  double translation_m = 0.0;  // |t_obs - t_pred| of T_cam_target
  double mahalanobis2 = 0.0;   // Eᵀ Σ⁻¹ E
  double p_value = 1.0;        // P(χ²₆ > mahalanobis2)
  bool drifted = false;        // p_value < alpha
};

// `xy_covariance` is the covariance of (X, Y) in the 12 error coordinates (already scaled);
// `noise` the σ of the camera and robot, multiplied by sqrt(noise_scale2).
VerificationResult VerifyPair(Configuration configuration, const Pose& X, const Pose& Y,
                              const Matrix12d& xy_covariance, const NoiseModel& noise,
                              double noise_scale2, const Pose& G_obs, const Pose& C_obs,
                              double alpha);

}  // namespace handeye
