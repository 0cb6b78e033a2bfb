#include "solver/eiv_stop_cost.h"

#include <ceres/rotation.h>

#include <cmath>

namespace handeye::refine_detail {

namespace {

using Matrix3x6 = Eigen::Matrix<double, 3, 6>;
using Matrix12x6 = Eigen::Matrix<double, kEivResiduals, 6>;

// SO(3) left Jacobian: Exp(φ + δ) ≈ Exp(J_l(φ) δ) Exp(φ).
Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d K = Skew(phi);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(theta)) / t2 * K +
         (theta - std::sin(theta)) / (t2 * theta) * K * K;
}

// Its inverse: Log(Exp(ψ) Exp(φ)) ≈ φ + J_l(φ)⁻¹ ψ.
Eigen::Matrix3d InverseLeftJacobian(const Eigen::Vector3d& phi) {
  const double theta = phi.norm();
  const Eigen::Matrix3d K = Skew(phi);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * K + K * K / 12.0;
  const double c = 1 / (theta * theta) - (1 + std::cos(theta)) / (2 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * K + c * K * K;
}

// The whitened Jacobian in tangent coordinates as Ceres' row-major ambient block (J · P⁺).
void WriteAmbient(const Matrix12x6& tangent, const double* block, double* out) {
  Eigen::Matrix<double, 6, 7, Eigen::RowMajor> minus;
  LeftPoseManifold().MinusJacobian(block, minus.data());
  Eigen::Map<Eigen::Matrix<double, kEivResiduals, 7, Eigen::RowMajor>> ambient(out);
  ambient = tangent * minus;
}

}  // namespace

EivStopAnalyticCost::EivStopAnalyticCost(const Pose& G_obs, const Pose& C_obs, bool in_hand,
                                         const Weights* w)
    : G_obs_(Cast<double>(G_obs)), C_obs_(Cast<double>(C_obs)), in_hand_(in_hand), w_(w) {}

bool EivStopAnalyticCost::Evaluate(double const* const* parameters, double* residuals,
                                   double** jacobians) const {
  const double* e = parameters[2];
  const RigidT<double> X = FromBlock(parameters[0]), Y = FromBlock(parameters[1]);
  const Eigen::Vector3d e_rot(e[0], e[1], e[2]), e_t(e[3], e[4], e[5]);
  // G = G_obs · inv(E), E = (Exp(e_ω), e_t).
  const Eigen::Matrix3d R_inv_e = RotationFromRotationVector(-e_rot);
  const RigidT<double> G = Compose(G_obs_, RigidT<double>{R_inv_e, -(R_inv_e * e_t)});
  const RigidT<double> inv_y = Inverse(Y);
  const RigidT<double> left = in_hand_ ? Compose(inv_y, G) : Compose(inv_y, Inverse(G));
  const RigidT<double> M = Compose(left, X);  // inv(C_pred)
  const Eigen::Matrix3d R_err = M.R * C_obs_.R;
  Eigen::Vector3d r_rot;
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(R_err.data()), r_rot.data());
  const Eigen::Vector3d r_t = C_obs_.t + M.R.transpose() * M.t;  // t_obs - t_pred

  Eigen::Matrix<double, kEivResiduals, 1> weight;
  for (int k = 0; k < kEivResiduals; ++k) {
    weight(k) = (*w_)[static_cast<std::size_t>(kEivRowComponent[static_cast<std::size_t>(k)])];
  }
  Eigen::Map<Eigen::Matrix<double, kEivResiduals, 1>> r(residuals);
  r << e_rot, e_t, r_rot, r_t;
  r = weight.asDiagonal() * r;
  if (jacobians == nullptr) return true;

  // M perturbed as (Exp(ψ) R_M, t_M + τ): the camera rows move by J_l(r)⁻¹ ψ and
  // R_Mᵀ ([t_M]x ψ + τ). Each block gives ψ = Ψ δ and τ = T δ.
  const Eigen::Matrix3d Jr_inv = InverseLeftJacobian(r_rot);
  const Eigen::Matrix3d RMt = M.R.transpose();
  const Eigen::Matrix3d RMt_tM = RMt * Skew(M.t);
  const auto camera_rows = [&](const Matrix3x6& Psi, const Matrix3x6& T) {
    Matrix12x6 J = Matrix12x6::Zero();
    J.middleRows<3>(6) = Jr_inv * Psi;
    J.bottomRows<3>() = RMt_tM * Psi + RMt * T;
    return J;
  };
  const Eigen::Matrix3d Z = Eigen::Matrix3d::Zero();
  if (jacobians[0] != nullptr) {  // X: M = L · X
    Matrix3x6 Psi, T;
    Psi << left.R, Z;
    T << Z, left.R;
    WriteAmbient(weight.asDiagonal() * camera_rows(Psi, T), parameters[0], jacobians[0]);
  }
  if (jacobians[1] != nullptr) {  // Y: M = inv(Y) · N, t_M = R_Yᵀ (t_N - t_Y)
    const Eigen::Matrix3d RYt = inv_y.R;
    Matrix3x6 Psi, T;
    Psi << -RYt, Z;
    T << RYt * Skew(Y.R * M.t), -RYt;
    WriteAmbient(weight.asDiagonal() * camera_rows(Psi, T), parameters[1], jacobians[1]);
  }
  if (jacobians[2] != nullptr) {  // e: G perturbed as (Exp(φ) R_G, t_G + τ_G)
    const Eigen::Matrix3d Jl = LeftJacobian(e_rot);
    Matrix3x6 Phi, TG;
    Phi << -G.R * Jl, Z;
    TG << -G.R * Skew(e_t) * Jl, -G.R;
    Matrix3x6 Psi, T;
    if (in_hand_) {
      Psi = inv_y.R * Phi;
      T = inv_y.R * (-Skew(G.R * X.t) * Phi + TG);
    } else {
      const Eigen::Matrix3d RYt_RGt = inv_y.R * G.R.transpose();
      Psi = -RYt_RGt * Phi;
      T = RYt_RGt * (Skew(X.t - G.t) * Phi - TG);
    }
    Matrix12x6 J = camera_rows(Psi, T);
    J.topRows<6>().setIdentity();
    Eigen::Map<Eigen::Matrix<double, kEivResiduals, 6, Eigen::RowMajor>> by_error(jacobians[2]);
    by_error = weight.asDiagonal() * J;
  }
  return true;
}

}  // namespace handeye::refine_detail
