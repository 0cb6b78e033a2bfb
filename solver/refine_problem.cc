#include "solver/refine_problem.h"

#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <utility>

#include "solver/axis_manifold.h"
#include "solver/eiv_stop_cost.h"

namespace handeye::refine_detail {

Weights WeightsFor(const NoiseModel& noise) {
  Weights w{};
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    w[static_cast<std::size_t>(k)] = 1.0 / NoiseSigma(noise, static_cast<NoiseComponent>(k));
  }
  return w;
}

// ---------------------------------------------------------------- the manifold

bool LeftPoseManifold::Plus(const double* x, const double* delta, double* x_plus_delta) const {
  double q_delta[4];
  ceres::AngleAxisToQuaternion(delta, q_delta);
  ceres::QuaternionProduct(q_delta, x, x_plus_delta);
  const double norm =
      std::sqrt(x_plus_delta[0] * x_plus_delta[0] + x_plus_delta[1] * x_plus_delta[1] +
                x_plus_delta[2] * x_plus_delta[2] + x_plus_delta[3] * x_plus_delta[3]);
  for (int k = 0; k < 4; ++k) x_plus_delta[k] /= norm;
  for (int k = 0; k < 3; ++k) x_plus_delta[4 + k] = x[4 + k] + delta[3 + k];
  return true;
}

bool LeftPoseManifold::PlusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  // q' = q_ω ⊗ q = R(q) q_ω with q_ω ≈ (1, ω/2).
  const Eigen::Matrix4d right = QuatRightMatrix(QuatWxyz(x[0], x[1], x[2], x[3]));
  J.block<4, 3>(0, 0) = 0.5 * right.block<4, 3>(0, 1);
  J.block<3, 3>(4, 3).setIdentity();
  return true;
}

bool LeftPoseManifold::Minus(const double* y, const double* x, double* y_minus_x) const {
  const double x_conj[4] = {x[0], -x[1], -x[2], -x[3]};
  double q[4];
  ceres::QuaternionProduct(y, x_conj, q);
  ceres::QuaternionToAngleAxis(q, y_minus_x);
  for (int k = 0; k < 3; ++k) y_minus_x[3 + k] = y[4 + k] - x[4 + k];
  return true;
}

bool LeftPoseManifold::MinusJacobian(const double* x, double* jacobian) const {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  const Eigen::Matrix4d right = QuatRightMatrix(QuatWxyz(x[0], x[1], x[2], x[3]));
  J.block<3, 4>(0, 0) = 2.0 * right.block<4, 3>(0, 1).transpose();
  J.block<3, 3>(3, 4).setIdentity();
  return true;
}

// ---------------------------------------------------------------- blocks and marginal whitening

PoseBlock ToBlock(const Pose& pose) {
  const QuatWxyz q = QuatFromRotation(pose.linear());
  const Eigen::Vector3d& t = pose.translation();
  return {q(0), q(1), q(2), q(3), t(0), t(1), t(2)};
}

Pose FromBlockPose(const PoseBlock& block) {
  return MakePose(RotationFromQuat(QuatWxyz(block[0], block[1], block[2], block[3])),
                  Eigen::Vector3d(block[4], block[5], block[6]));
}

namespace {

double Var(const Weights& w, NoiseComponent c) {
  const double weight = w[static_cast<std::size_t>(c)];
  return 1.0 / (weight * weight);
}

}  // namespace

Matrix6d MarginalWhitening(const ProblemData& data, const Weights& w, const PosePair& pair,
                           const RigidT<double>& X, const RigidT<double>& Y) {
  const RigidT<double> G = Cast<double>(pair.T_base_flange), C = Cast<double>(pair.T_cam_target);
  Matrix6d J;
  constexpr double h = 1e-7;
  for (int k = 0; k < 6; ++k) {
    double plus[6] = {0, 0, 0, 0, 0, 0}, minus[6] = {0, 0, 0, 0, 0, 0};
    plus[k] = h;
    minus[k] = -h;
    double cp[6], cm[6];
    CameraError(X, Y, G, C, plus, data.in_hand, cp);
    CameraError(X, Y, G, C, minus, data.in_hand, cm);
    for (int i = 0; i < 6; ++i) J(i, k) = (cp[i] - cm[i]) / (2 * h);
  }
  Vector6d robot_var, camera_var;
  for (int k = 0; k < 3; ++k) {
    robot_var(k) = Var(w, NoiseComponent::kRobotRotation);
    robot_var(3 + k) = Var(w, NoiseComponent::kRobotTranslation);
    camera_var(k) = Var(w, NoiseComponent::kCameraRotation);
    camera_var(3 + k) =
        Var(w, k < 2 ? NoiseComponent::kCameraTranslation : NoiseComponent::kCameraDepth);
  }
  const Matrix6d sigma =
      Matrix6d(camera_var.asDiagonal()) + J * robot_var.asDiagonal() * J.transpose();
  const Eigen::LLT<Matrix6d> llt(sigma);
  return llt.matrixL().solve(Matrix6d::Identity());
}

std::vector<double> MarginalChi2(const ProblemData& data, const Weights& w, const PoseBlock& x,
                                 const PoseBlock& y) {
  const RigidT<double> X = FromBlock(x.data()), Y = FromBlock(y.data());
  std::vector<double> out;
  out.reserve(data.pairs.size());
  for (const PosePair& pair : data.pairs) {
    Vector6d c;
    CameraError(X, Y, Cast<double>(pair.T_base_flange), Cast<double>(pair.T_cam_target),
                static_cast<const double*>(nullptr), data.in_hand, c.data());
    out.push_back((MarginalWhitening(data, w, pair, X, Y) * c).squaredNorm());
  }
  return out;
}

// ---------------------------------------------------------------- the stage

namespace {

// X's (of_y false) or Y's manifold: the full pose, or with four-axis data less the held direction.
ceres::Manifold* BlockManifold(const ProblemData& data, bool of_y) {
  if (!data.fixed_axis || data.fixed_axis->of_y != of_y) return new LeftPoseManifold;
  return new FixedAxisPoseManifold(std::make_unique<LeftPoseManifold>(), data.fixed_axis->axis);
}

// The projector onto the directions a block may move in: I, or B Bᵀ of FixedAxisPoseManifold.
Matrix6d BlockProjector(const ProblemData& data, bool of_y) {
  if (!data.fixed_axis || data.fixed_axis->of_y != of_y) return Matrix6d::Identity();
  const FixedAxisPoseManifold manifold(std::make_unique<LeftPoseManifold>(), data.fixed_axis->axis);
  return manifold.Basis() * manifold.Basis().transpose();
}

}  // namespace

Stage::Stage(const ProblemData& data, State& state, std::vector<bool> use, const Weights& w,
             double cauchy_a)
    : data_(data),
      state_(state),
      use_(std::move(use)),
      w_(w),
      problem_(std::make_unique<ceres::Problem>()) {
  const std::size_t n = data.pairs.size();
  costs_.assign(n, nullptr);
  whitening_.assign(n, Matrix6d::Identity());
  problem_->AddParameterBlock(state.x.data(), 7, BlockManifold(data, false));
  problem_->AddParameterBlock(state.y.data(), 7, BlockManifold(data, true));
  const bool eiv = data.form == RefineForm::kErrorsInVariables;
  if (!eiv) SetWeights(w);
  for (std::size_t k = 0; k < n; ++k) {
    if (!use_[k]) continue;
    const PosePair& pair = data.pairs[k];
    ceres::LossFunction* loss = cauchy_a > 0 ? new ceres::CauchyLoss(cauchy_a) : nullptr;
    if (eiv) {
      costs_[k] = new EivStopAnalyticCost(pair.T_base_flange, pair.T_cam_target, data.in_hand, &w_);
      problem_->AddResidualBlock(costs_[k], loss, state.x.data(), state.y.data(),
                                 state.e[k].data());
    } else {
      costs_[k] = new ceres::AutoDiffCostFunction<WeightedStopCost, 6, 7, 7>(new WeightedStopCost{
          pair.T_base_flange, pair.T_cam_target, data.in_hand, &whitening_[k]});
      problem_->AddResidualBlock(costs_[k], loss, state.x.data(), state.y.data());
    }
  }
}

void Stage::SetWeights(const Weights& w) {
  w_ = w;
  if (data_.form == RefineForm::kErrorsInVariables) return;
  const RigidT<double> X = FromBlock(state_.x.data()), Y = FromBlock(state_.y.data());
  for (std::size_t k = 0; k < data_.pairs.size(); ++k) {
    if (use_[k]) whitening_[k] = MarginalWhitening(data_, w_, data_.pairs[k], X, Y);
  }
}

bool Stage::Solve(int max_iterations, double function_tolerance, int* iterations) {
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = function_tolerance;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 1e-14;
  options.num_threads = 1;
  if (data_.form == RefineForm::kErrorsInVariables) {
    // Eliminate the latent robot errors first (block diagonal), then solve for X and Y.
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (std::size_t k = 0; k < data_.pairs.size(); ++k) {
      if (use_[k]) ordering->AddElementToGroup(state_.e[k].data(), 0);
    }
    ordering->AddElementToGroup(state_.x.data(), 1);
    ordering->AddElementToGroup(state_.y.data(), 1);
    options.linear_solver_type = ceres::DENSE_SCHUR;
    options.linear_solver_ordering = std::move(ordering);
  } else {
    options.linear_solver_type = ceres::DENSE_QR;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem_.get(), &summary);
  *iterations += static_cast<int>(summary.iterations.size());
  return summary.IsSolutionUsable();
}

namespace {

using Matrix12x6 = Eigen::Matrix<double, 12, 6>;

// Inverse of a symmetric positive semi-definite matrix, directions below 1e-12 of the largest
// eigenvalue left out (a gauge freedom of degenerate data rather than a huge variance).
// *log_det: Σ ln of the eigenvalues kept.
Matrix12d PseudoInverse(const Matrix12d& N, double* log_det) {
  // Well-conditioned (the usual case): the plain inverse by pivoted LDLᵀ, several times cheaper
  // than the eigen-decomposition and the same matrix, since no eigenvalue would be left out.
  const Eigen::LDLT<Matrix12d> ldlt(N);
  const Eigen::Matrix<double, 12, 1> pivots = ldlt.vectorD();
  if (ldlt.info() == Eigen::Success && pivots.minCoeff() > 1e-9 * pivots.maxCoeff()) {
    *log_det += pivots.array().log().sum();
    return ldlt.solve(Matrix12d::Identity());
  }
  const Eigen::SelfAdjointEigenSolver<Matrix12d> eig(N);
  const double top = eig.eigenvalues().maxCoeff();
  Eigen::Matrix<double, 12, 1> inv = Eigen::Matrix<double, 12, 1>::Zero();
  for (int k = 0; k < 12; ++k) {
    if (eig.eigenvalues()(k) > 1e-12 * top) {
      inv(k) = 1.0 / eig.eigenvalues()(k);
      *log_det += std::log(eig.eigenvalues()(k));
    }
  }
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

std::size_t RowComponent(int row) {
  return static_cast<std::size_t>(kEivRowComponent[static_cast<std::size_t>(row)]);
}

// serial_z, serial_correlation and hac_covariance of FitStatistics from the stops' whitened
// residuals and scores, in order.
void SerialCorrelation(const std::vector<Eigen::Matrix<double, kEivResiduals, 1>>& v,
                       const std::vector<Eigen::Matrix<double, 12, 1>>& g, FitStatistics& out) {
  const std::size_t n = v.size();
  if (n < 4) return;
  double lagged = 0, lagged2 = 0, total = 0;
  for (std::size_t s = 0; s < n; ++s) {
    total += v[s].squaredNorm();
    if (s + 1 == n) continue;
    const double a = v[s].dot(v[s + 1]);
    lagged += a;
    lagged2 += a * a;
  }
  if (!(total > 0) || !(lagged2 > 0)) return;
  out.serial_z = lagged / std::sqrt(lagged2);
  const double rho = std::clamp(lagged / total, 0.0, 0.95);
  out.serial_correlation = lagged / total;
  // Andrews (1991): bandwidth 1.1447 (α n)^(1/3), α = 4ρ² / ((1-ρ)² (1+ρ)²), for AR(1) errors.
  const double alpha = 4 * rho * rho / std::pow((1 - rho) * (1 + rho), 2);
  const auto lags = static_cast<std::size_t>(
      std::clamp(std::floor(1.1447 * std::cbrt(alpha * static_cast<double>(n))), 1.0,
                 std::floor(0.5 * static_cast<double>(n))));
  Matrix12d meat = Matrix12d::Zero();
  for (std::size_t s = 0; s < n; ++s) meat += g[s] * g[s].transpose();
  for (std::size_t l = 1; l <= lags; ++l) {
    const double weight = 1.0 - static_cast<double>(l) / static_cast<double>(lags + 1);
    for (std::size_t s = 0; s + l < n; ++s) {
      const Matrix12d cross = g[s] * g[s + l].transpose();
      meat += weight * (cross + cross.transpose());
    }
  }
  out.hac_covariance = out.covariance * meat * out.covariance;
}

}  // namespace

Linearisation Stage::Linearise() const {
  Linearisation out;
  out.form = data_.form;
  const bool eiv = data_.form == RefineForm::kErrorsInVariables;
  const int rows = eiv ? kEivResiduals : 6;
  const LeftPoseManifold manifold;
  Eigen::Matrix<double, 7, 6, Eigen::RowMajor> px, py;
  manifold.PlusJacobian(state_.x.data(), px.data());
  manifold.PlusJacobian(state_.y.data(), py.data());
  const Matrix6d project_x = BlockProjector(data_, false), project_y = BlockProjector(data_, true);
  out.stops.reserve(data_.pairs.size());
  for (std::size_t k = 0; k < data_.pairs.size(); ++k) {
    if (costs_[k] == nullptr) continue;
    StopLinearisation lin;
    lin.r.setZero();
    lin.A.setZero();
    lin.B.setZero();
    Eigen::Matrix<double, kEivResiduals, 7, Eigen::RowMajor> jx, jy;
    Eigen::Matrix<double, kEivResiduals, 6, Eigen::RowMajor> je;
    const double* parameters[3] = {state_.x.data(), state_.y.data(), state_.e[k].data()};
    double* jacobians[3] = {jx.data(), jy.data(), je.data()};
    costs_[k]->Evaluate(parameters, lin.r.data(), jacobians);
    lin.A.topLeftCorner(rows, 6) = jx.topRows(rows) * px * project_x;
    lin.A.topRightCorner(rows, 6) = jy.topRows(rows) * py * project_y;
    if (eiv) {
      lin.B = je;
      // Undo the whitening, so that WeightedFit can apply other weights.
      for (int i = 0; i < rows; ++i) {
        const double w = w_[RowComponent(i)];
        lin.r(i) /= w;
        lin.A.row(i) /= w;
        lin.B.row(i) /= w;
      }
    }
    out.stops.push_back(lin);
  }
  return out;
}

FitStatistics WeightedFit(const Linearisation& lin, const Weights& w, FitDetail detail) {
  FitStatistics out;
  const bool full = detail == FitDetail::kFull;
  const bool eiv = lin.form == RefineForm::kErrorsInVariables;
  Eigen::Matrix<double, kEivResiduals, 1> row_weight =
      Eigen::Matrix<double, kEivResiduals, 1>::Ones();
  if (eiv) {
    for (int i = 0; i < kEivResiduals; ++i) row_weight(i) = w[RowComponent(i)];
  }
  // Per stop, whitened; the latent error eliminated: S = Σ AᵀA - K BᵀA with K = AᵀB (BᵀB)⁻¹.
  // Only six rows of A depend on (X, Y) - the camera rows; the robot rows (errors-in-variables)
  // and the unused rows (weighted poses) are zero there - so the products skip the other six.
  const int x_rows = eiv ? 6 : 0;  // the first of them
  struct StopTerms {
    StopLinearisation white;
    Matrix6d Nee_inv;
    Matrix12x6 K;
  };
  // Reused across calls (a noise estimation makes dozens): a fresh ~3 KB per stop each time cost
  // page faults, slow on a loaded machine.
  thread_local std::vector<StopTerms> terms;
  terms.resize(lin.stops.size());
  Matrix12d S = Matrix12d::Zero();
  Eigen::Matrix<double, 12, 1> g = Eigen::Matrix<double, 12, 1>::Zero();  // reduced right side
  for (std::size_t s = 0; s < lin.stops.size(); ++s) {
    StopTerms& t = terms[s];
    t.white.r = row_weight.asDiagonal() * lin.stops[s].r;
    t.white.A = row_weight.asDiagonal() * lin.stops[s].A;
    t.white.B = row_weight.asDiagonal() * lin.stops[s].B;
    const auto Ax = t.white.A.middleRows<6>(x_rows);
    S.noalias() += Ax.transpose() * Ax;
    g.noalias() += Ax.transpose() * t.white.r.segment<6>(x_rows);
    if (eiv) {
      const Eigen::LLT<Matrix6d> llt(t.white.B.transpose() * t.white.B);
      t.Nee_inv = llt.solve(Matrix6d::Identity());
      out.log_det_information += 2.0 * Matrix6d(llt.matrixL()).diagonal().array().log().sum();
      const Matrix12x6 AtB = Ax.transpose() * t.white.B.middleRows<6>(x_rows);
      t.K = AtB * t.Nee_inv;
      S.noalias() -= t.K * AtB.transpose();
      g.noalias() -= t.K * (t.white.B.transpose() * t.white.r);
    }
  }
  if (terms.empty() || !S.allFinite()) return out;
  out.covariance = PseudoInverse(0.5 * (S + S.transpose()), &out.log_det_information);
  out.ok = out.covariance.allFinite();
  if (!out.ok) return out;
  const Eigen::Matrix<double, 12, 1> dx = -(out.covariance * g);
  std::array<Matrix12d, kNoiseComponentCount> information{};  // Σ_s D_kᵀ D_k per component
  for (Matrix12d& m : information) m.setZero();
  std::vector<Eigen::Matrix<double, kEivResiduals, 1>> residuals;
  std::vector<Eigen::Matrix<double, 12, 1>> scores;  // per stop: Dᵀ v, Σ = 0 at the optimum
  for (const StopTerms& t : terms) {
    Eigen::Matrix<double, kEivResiduals, 1> v = t.white.r;
    v.segment<6>(x_rows).noalias() += t.white.A.middleRows<6>(x_rows) * dx;
    if (eiv) {
      const Vector6d de = -(t.Nee_inv * (t.white.B.transpose() * v));
      v += t.white.B * de;
    }
    out.total_ss += v.squaredNorm();
    // D = A - B Kᵀ: the stop's rows with the latent error eliminated (B = 0 for weighted poses).
    const Eigen::Matrix<double, kEivResiduals, 12> D =
        eiv ? Eigen::Matrix<double, kEivResiduals, 12>(t.white.A - t.white.B * t.K.transpose())
            : t.white.A;
    if (full) {
      residuals.push_back(v);
      scores.emplace_back(D.transpose() * v);
    }
    if (!eiv) continue;
    // Hat matrix diagonal: D S⁻¹ Dᵀ + B N_ee⁻¹ Bᵀ.
    const Eigen::Matrix<double, kEivResiduals, 12> DS = D * out.covariance;
    const Eigen::Matrix<double, kEivResiduals, 6> BN = t.white.B * t.Nee_inv;
    for (int i = 0; i < kEivResiduals; ++i) {
      const std::size_t k = RowComponent(i);
      out.weighted_ss[k] += v(i) * v(i);
      out.rows[k] += 1.0;
      out.redundancy[k] += 1.0 - DS.row(i).dot(D.row(i)) - BN.row(i).dot(t.white.B.row(i));
      if (full) information[k] += D.row(i).transpose() * D.row(i);
    }
  }
  if (!full) return out;
  for (std::size_t k = 0; k < information.size(); ++k) {
    out.contribution[k] = out.covariance * information[k] * out.covariance;
  }
  SerialCorrelation(residuals, scores, out);
  return out;
}

}  // namespace handeye::refine_detail
