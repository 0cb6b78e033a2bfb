// The Gauss–Newton information of X and Y from absolute pose pairs, with the measurement model of
// solver/refine.h (robot noise marginalised to first order: the refinement's "weighted poses"
// form), and the camera pose X and Y predict. Shared by verifications and suggestions.
//
// Error coordinates, as refine.h: a pose T = (R, t) is perturbed as (Exp(ω) R, t + δt), ω in rad
// in T's parent frame, δt in m. The 12 unknowns are ordered (ω_X, δt_X, ω_Y, δt_Y). The camera
// error of a stop is E = inv(C_pred) C_obs as (ω, δt) in the target frame.
#pragma once

#include <Eigen/Core>
#include <span>

#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/refine.h"

namespace handeye {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Matrix6x12d = Eigen::Matrix<double, 6, 12>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// T_cam_target that X, Y and the robot pose G = T_base_flange imply: eye-in-hand inv(X) inv(G) Y,
// eye-to-hand inv(X) G Y.
Pose PredictCamera(Configuration configuration, const Pose& X, const Pose& Y, const Pose& G);
// The inverse: the robot pose that puts the camera at C = T_cam_target (eye-in-hand
// Y inv(C) inv(X), eye-to-hand X C inv(Y)).
Pose RobotForCamera(Configuration configuration, const Pose& X, const Pose& Y, const Pose& C);

// (ω, δt) of E = inv(C_pred) C_obs.
Vector6d CameraError(const Pose& C_pred, const Pose& C_obs);

// One stop linearised at (X, Y): the camera error, its Jacobian in the 12 unknowns, and its
// covariance from the camera and robot noise (σ of `noise`, unscaled).
struct StopLinearisation {
  Vector6d error = Vector6d::Zero();
  Matrix6x12d jacobian = Matrix6x12d::Zero();
  Matrix6d covariance = Matrix6d::Identity();
};
StopLinearisation LineariseStop(Configuration configuration, const Pose& X, const Pose& Y,
                                const Pose& G_obs, const Pose& C_obs, const NoiseModel& noise);

// Σ Jᵀ Σ⁻¹ J over the stops (unscaled noise), and the σ² factor χ²/(6n - 12) of their residuals
// (1 when n <= 2).
struct Information {
  Matrix12d matrix = Matrix12d::Zero();
  double noise_scale2 = 1.0;
  int stops = 0;
};
Information StopsInformation(std::span<const PosePair> pairs, Configuration configuration,
                             const Pose& X, const Pose& Y, const NoiseModel& noise);
// The information one stop adds (the Gauss–Newton update of a candidate).
Matrix12d StopInformation(const StopLinearisation& stop);

// Covariance of the 12 unknowns, scale2 · inverse(information); nullopt when singular.
std::optional<Matrix12d> CovarianceOf(const Matrix12d& information, double scale2);
// X's block of a 12x12 covariance as refine.h's PoseUncertainty.
PoseUncertainty XUncertainty(const Matrix12d& covariance);

}  // namespace handeye
