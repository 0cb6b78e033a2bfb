#include "solver/pose_information.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>

namespace handeye {

namespace {

// Left perturbation of refine.h: (Exp(ω) R, t + δt).
Pose PerturbLeft(const Pose& T, const Vector6d& delta) {
  return MakePose(RotationFromRotationVector(delta.head<3>()) * T.linear(),
                  T.translation() + delta.tail<3>());
}

// Right perturbation, the noise model: T · (Exp(ω), δt).
Pose PerturbRight(const Pose& T, const Vector6d& delta) {
  return T * MakePose(RotationFromRotationVector(delta.head<3>()), delta.tail<3>());
}

// Central differences: errors are smooth and the step is far above the rounding of poses.
constexpr double kStep = 1e-6;

}  // namespace

Pose PredictCamera(Configuration configuration, const Pose& X, const Pose& Y, const Pose& G) {
  return configuration == Configuration::kEyeInHand ? Pose(X.inverse() * G.inverse() * Y)
                                                    : Pose(X.inverse() * G * Y);
}

Pose RobotForCamera(Configuration configuration, const Pose& X, const Pose& Y, const Pose& C) {
  return configuration == Configuration::kEyeInHand ? Pose(Y * C.inverse() * X.inverse())
                                                    : Pose(X * C * Y.inverse());
}

Vector6d CameraError(const Pose& C_pred, const Pose& C_obs) {
  const Pose E = C_pred.inverse() * C_obs;
  Vector6d e;
  e << RotationVectorFromRotation(E.linear()), E.translation();
  return e;
}

StopLinearisation LineariseStop(Configuration configuration, const Pose& X, const Pose& Y,
                                const Pose& G_obs, const Pose& C_obs, const NoiseModel& noise) {
  StopLinearisation out;
  out.error = CameraError(PredictCamera(configuration, X, Y, G_obs), C_obs);
  Matrix6d robot_jacobian;
  for (int k = 0; k < 6; ++k) {
    const Vector6d h = Vector6d::Unit(k) * kStep;
    const auto x_plus =
        CameraError(PredictCamera(configuration, PerturbLeft(X, h), Y, G_obs), C_obs);
    const auto x_minus =
        CameraError(PredictCamera(configuration, PerturbLeft(X, -h), Y, G_obs), C_obs);
    out.jacobian.col(k) = (x_plus - x_minus) / (2 * kStep);
    const auto y_plus =
        CameraError(PredictCamera(configuration, X, PerturbLeft(Y, h), G_obs), C_obs);
    const auto y_minus =
        CameraError(PredictCamera(configuration, X, PerturbLeft(Y, -h), G_obs), C_obs);
    out.jacobian.col(6 + k) = (y_plus - y_minus) / (2 * kStep);
    // G_obs = G · Exp(e): the true G is G_obs · inv(Exp(e)).
    const auto g_plus =
        CameraError(PredictCamera(configuration, X, Y, PerturbRight(G_obs, -h)), C_obs);
    const auto g_minus =
        CameraError(PredictCamera(configuration, X, Y, PerturbRight(G_obs, h)), C_obs);
    robot_jacobian.col(k) = (g_plus - g_minus) / (2 * kStep);
  }
  Vector6d robot_var, camera_var;
  const double rr = DegToRad(noise.robot_rotation_deg), cr = DegToRad(noise.camera_rotation_deg);
  robot_var << rr * rr, rr * rr, rr * rr,
      Eigen::Vector3d::Constant(noise.robot_translation_m * noise.robot_translation_m);
  camera_var << cr * cr, cr * cr, cr * cr,
      Eigen::Vector3d::Constant(noise.camera_translation_m * noise.camera_translation_m);
  // The camera noise enters E on the right, to first order unchanged.
  out.covariance = Matrix6d(camera_var.asDiagonal()) +
                   robot_jacobian * robot_var.asDiagonal() * robot_jacobian.transpose();
  return out;
}

Matrix12d StopInformation(const StopLinearisation& stop) {
  const Eigen::LLT<Matrix6d> llt(stop.covariance);
  return stop.jacobian.transpose() * llt.solve(stop.jacobian);
}

Information StopsInformation(std::span<const PosePair> pairs, Configuration configuration,
                             const Pose& X, const Pose& Y, const NoiseModel& noise) {
  Information out;
  double chi2 = 0.0;
  for (const PosePair& pair : pairs) {
    const StopLinearisation stop =
        LineariseStop(configuration, X, Y, pair.T_base_flange, pair.T_cam_target, noise);
    out.matrix += StopInformation(stop);
    chi2 += stop.error.dot(Eigen::LLT<Matrix6d>(stop.covariance).solve(stop.error));
    ++out.stops;
  }
  const double dof = 6.0 * out.stops - 12.0;
  if (dof > 0) out.noise_scale2 = std::max(chi2 / dof, 1e-12);
  return out;
}

std::optional<Matrix12d> CovarianceOf(const Matrix12d& information, double scale2) {
  const Eigen::LDLT<Matrix12d> ldlt(information);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::nullopt;
  // A rank-deficient information (rotations about one axis) has a near-zero pivot.
  const auto d = ldlt.vectorD();
  if (d.minCoeff() <= 1e-12 * d.maxCoeff()) return std::nullopt;
  return Matrix12d(scale2 * ldlt.solve(Matrix12d::Identity()));
}

PoseUncertainty XUncertainty(const Matrix12d& covariance) {
  PoseUncertainty u;
  u.covariance = covariance.block<6, 6>(0, 0);
  return u;
}

}  // namespace handeye
