#include "solver/verification.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace handeye {

double Chi2SurvivalDof6(double x) {
  if (!(x > 0)) return 1.0;
  const double h = x / 2;
  return std::exp(-h) * (1.0 + h + h * h / 2);
}

VerificationResult VerifyPair(Configuration configuration, const Pose& X, const Pose& Y,
                              const Matrix12d& xy_covariance, const NoiseModel& noise,
                              double noise_scale2, const Pose& G_obs, const Pose& C_obs,
                              double alpha) {
  const StopLinearisation stop = LineariseStop(configuration, X, Y, G_obs, C_obs, noise);
  const Matrix6d sigma =
      noise_scale2 * stop.covariance + stop.jacobian * xy_covariance * stop.jacobian.transpose();
  VerificationResult out;
  const Pose C_pred = PredictCamera(configuration, X, Y, G_obs);
  out.rotation_deg = RadToDeg(RotationDistance(C_obs.linear(), C_pred.linear()));
  out.translation_m = (C_obs.translation() - C_pred.translation()).norm();
  out.mahalanobis2 = stop.error.dot(Eigen::LLT<Matrix6d>(sigma).solve(stop.error));
  out.p_value = Chi2SurvivalDof6(out.mahalanobis2);
  out.drifted = out.p_value < alpha;
  return out;
}

}  // namespace handeye
