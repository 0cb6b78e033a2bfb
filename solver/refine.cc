#include "solver/refine.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>

#include "solver/axis_manifold.h"
#include "solver/idq.h"
#include "solver/residuals.h"

namespace handeye {

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using PoseBlock = std::array<double, 7>;   // qw qx qy qz tx ty tz
using ErrorBlock = std::array<double, 6>;  // ω (rad), δt (m)

// Median of χ² with 6 degrees of freedom.
constexpr double kChi2Median6 = 5.348120627;

// ---------------------------------------------------------------- templated pose algebra

template <typename T>
struct RigidT {
  Eigen::Matrix<T, 3, 3> R;
  Eigen::Matrix<T, 3, 1> t;
};

template <typename T>
RigidT<T> Compose(const RigidT<T>& a, const RigidT<T>& b) {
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

// Error coordinates (ω, δt) of E = [Exp(ω), δt].
template <typename T>
void ToError(const RigidT<T>& E, T* out) {
  const Eigen::Matrix<T, 3, 3> R = E.R;
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(static_cast<const T*>(R.data())),
                                   out);
  out[3] = E.t(0);
  out[4] = E.t(1);
  out[5] = E.t(2);
}

// The camera error E_C = inv(C_pred) C_obs for latent robot error e (G = G_obs inv(E)):
// eye-in-hand C_pred = inv(X) inv(G) Y, eye-to-hand C_pred = inv(X) G Y.
template <typename T>
void CameraError(const RigidT<T>& X, const RigidT<T>& Y, const RigidT<T>& G_obs,
                 const RigidT<T>& C_obs, const T* e, bool in_hand, T* out) {
  RigidT<T> G = G_obs;
  if (e != nullptr) G = Compose(G_obs, Inverse(FromError(e)));
  const RigidT<T> left = in_hand ? Compose(Inverse(Y), G) : Compose(Inverse(Y), Inverse(G));
  ToError(Compose(Compose(left, X), C_obs), out);
}

struct Weights {
  double robot_rotation, robot_translation, camera_rotation, camera_translation;  // 1/σ
};

// ---------------------------------------------------------------- cost functions

struct EivStopCost {
  Pose G_obs, C_obs;
  bool in_hand;
  Weights w;

  template <typename T>
  bool operator()(const T* x, const T* y, const T* e, T* r) const {
    for (int k = 0; k < 3; ++k) {
      r[k] = e[k] * T(w.robot_rotation);
      r[3 + k] = e[3 + k] * T(w.robot_translation);
    }
    T c[6];
    CameraError(FromBlock(x), FromBlock(y), Cast<T>(G_obs), Cast<T>(C_obs), e, in_hand, c);
    for (int k = 0; k < 3; ++k) {
      r[6 + k] = c[k] * T(w.camera_rotation);
      r[9 + k] = c[3 + k] * T(w.camera_translation);
    }
    return true;
  }
};

struct WeightedStopCost {
  Pose G_obs, C_obs;
  bool in_hand;
  Matrix6d W;  // whitening: WᵀW = Σ⁻¹

  template <typename T>
  bool operator()(const T* x, const T* y, T* r) const {
    T c[6];
    CameraError<T>(FromBlock(x), FromBlock(y), Cast<T>(G_obs), Cast<T>(C_obs), nullptr, in_hand, c);
    for (int i = 0; i < 6; ++i) {
      r[i] = T(0.0);
      for (int j = 0; j < 6; ++j) r[i] += T(W(i, j)) * c[j];
    }
    return true;
  }
};

// A pose block on SE(3) with the error coordinates of refine.h: Plus(x, (ω, δt)) = [Exp(ω) R, t +
// δt].
class LeftPoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }

  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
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

  bool PlusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 7, 6, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    // q' = q_ω ⊗ q = R(q) q_ω with q_ω ≈ (1, ω/2).
    const Eigen::Matrix4d right = QuatRightMatrix(QuatWxyz(x[0], x[1], x[2], x[3]));
    J.block<4, 3>(0, 0) = 0.5 * right.block<4, 3>(0, 1);
    J.block<3, 3>(4, 3).setIdentity();
    return true;
  }

  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    const double x_conj[4] = {x[0], -x[1], -x[2], -x[3]};
    double q[4];
    ceres::QuaternionProduct(y, x_conj, q);
    ceres::QuaternionToAngleAxis(q, y_minus_x);
    for (int k = 0; k < 3; ++k) y_minus_x[3 + k] = y[4 + k] - x[4 + k];
    return true;
  }

  bool MinusJacobian(const double* x, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> J(jacobian);
    J.setZero();
    const Eigen::Matrix4d right = QuatRightMatrix(QuatWxyz(x[0], x[1], x[2], x[3]));
    J.block<3, 4>(0, 0) = 2.0 * right.block<4, 3>(0, 1).transpose();
    J.block<3, 3>(3, 4).setIdentity();
    return true;
  }
};

// ---------------------------------------------------------------- state and stages

PoseBlock ToBlock(const Pose& pose) {
  const QuatWxyz q = QuatFromRotation(pose.linear());
  const Eigen::Vector3d& t = pose.translation();
  return {q(0), q(1), q(2), q(3), t(0), t(1), t(2)};
}

Pose FromBlockPose(const PoseBlock& block) {
  return MakePose(RotationFromQuat(QuatWxyz(block[0], block[1], block[2], block[3])),
                  Eigen::Vector3d(block[4], block[5], block[6]));
}

struct Context {
  std::span<const PosePair> pairs;
  bool in_hand = true;
  RefineOptions options;
  Weights w{};
};

struct State {
  PoseBlock x{}, y{};
  std::vector<ErrorBlock> e;  // latent robot errors (errors-in-variables)
};

Weights WeightsFor(const NoiseModel& noise) {
  return {1.0 / DegToRad(noise.robot_rotation_deg), 1.0 / noise.robot_translation_m,
          1.0 / DegToRad(noise.camera_rotation_deg), 1.0 / noise.camera_translation_m};
}

// Whitening of the camera error at (X, Y) with the robot error marginalised to first order.
Matrix6d MarginalWhitening(const Context& ctx, const PosePair& pair, const RigidT<double>& X,
                           const RigidT<double>& Y) {
  const RigidT<double> G = Cast<double>(pair.T_base_flange), C = Cast<double>(pair.T_cam_target);
  Matrix6d J;
  constexpr double h = 1e-7;
  for (int k = 0; k < 6; ++k) {
    double plus[6] = {0, 0, 0, 0, 0, 0}, minus[6] = {0, 0, 0, 0, 0, 0};
    plus[k] = h;
    minus[k] = -h;
    double cp[6], cm[6];
    CameraError(X, Y, G, C, plus, ctx.in_hand, cp);
    CameraError(X, Y, G, C, minus, ctx.in_hand, cm);
    for (int i = 0; i < 6; ++i) J(i, k) = (cp[i] - cm[i]) / (2 * h);
  }
  Vector6d robot_var, camera_var;
  for (int k = 0; k < 3; ++k) {
    robot_var(k) = 1.0 / (ctx.w.robot_rotation * ctx.w.robot_rotation);
    robot_var(3 + k) = 1.0 / (ctx.w.robot_translation * ctx.w.robot_translation);
    camera_var(k) = 1.0 / (ctx.w.camera_rotation * ctx.w.camera_rotation);
    camera_var(3 + k) = 1.0 / (ctx.w.camera_translation * ctx.w.camera_translation);
  }
  const Matrix6d sigma =
      Matrix6d(camera_var.asDiagonal()) + J * robot_var.asDiagonal() * J.transpose();
  const Eigen::LLT<Matrix6d> llt(sigma);
  return llt.matrixL().solve(Matrix6d::Identity());
}

// Whitened squared camera residual of each stop at (x, y), robot error marginalised (≈ χ²₆ at σ =
// 1).
std::vector<double> MarginalChi2(const Context& ctx, const PoseBlock& x, const PoseBlock& y) {
  const RigidT<double> X = FromBlock(x.data()), Y = FromBlock(y.data());
  std::vector<double> out;
  out.reserve(ctx.pairs.size());
  for (const PosePair& pair : ctx.pairs) {
    Vector6d c;
    CameraError(X, Y, Cast<double>(pair.T_base_flange), Cast<double>(pair.T_cam_target),
                static_cast<const double*>(nullptr), ctx.in_hand, c.data());
    out.push_back((MarginalWhitening(ctx, pair, X, Y) * c).squaredNorm());
  }
  return out;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// σ² factor from the median stop (robust to a minority of gross errors).
double RobustScale2(const std::vector<double>& chi2) {
  const double n = static_cast<double>(chi2.size());
  const double leverage = std::max(0.25, 1.0 - 2.0 / n);
  return std::max(Median(chi2) / (kChi2Median6 * leverage), 1e-12);
}

struct StageResult {
  bool usable = false;
  int iterations = 0;
  std::optional<Matrix6d> covariance;  // of x's error coordinates, at σ scale 1
};

// The manifold of X's (of_y false) or Y's block: the full pose, or with four-axis data the pose
// less its translation along the fixed axis; `basis` gets the map from its tangent to (ω, δt).
ceres::Manifold* BlockManifold(const Context& ctx, bool of_y, Eigen::MatrixXd* basis) {
  const std::optional<FixedAxisTranslation>& fixed = ctx.options.fixed_axis_translation;
  if (!fixed || fixed->of_y != of_y) {
    if (basis) *basis = Matrix6d::Identity();
    return new LeftPoseManifold;
  }
  auto* manifold = new FixedAxisPoseManifold(std::make_unique<LeftPoseManifold>(), fixed->axis);
  if (basis) *basis = manifold->Basis();
  return manifold;
}

// One least-squares solve over the stops with use[k]; Cauchy loss of scale `cauchy_a` (whitened
// norm units) when > 0.
StageResult SolveStage(const Context& ctx, State& state, const std::vector<bool>& use,
                       double cauchy_a, bool covariance) {
  ceres::Problem problem;
  Eigen::MatrixXd x_basis;  // X's tangent -> (ω, δt)
  problem.AddParameterBlock(state.x.data(), 7, BlockManifold(ctx, false, &x_basis));
  problem.AddParameterBlock(state.y.data(), 7, BlockManifold(ctx, true, nullptr));
  const bool eiv = ctx.options.form == RefineForm::kErrorsInVariables;
  const RigidT<double> X0 = FromBlock(state.x.data()), Y0 = FromBlock(state.y.data());
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (std::size_t k = 0; k < ctx.pairs.size(); ++k) {
    if (!use[k]) continue;
    const PosePair& pair = ctx.pairs[k];
    ceres::LossFunction* loss = cauchy_a > 0 ? new ceres::CauchyLoss(cauchy_a) : nullptr;
    if (eiv) {
      auto* cost = new ceres::AutoDiffCostFunction<EivStopCost, 12, 7, 7, 6>(
          new EivStopCost{pair.T_base_flange, pair.T_cam_target, ctx.in_hand, ctx.w});
      problem.AddResidualBlock(cost, loss, state.x.data(), state.y.data(), state.e[k].data());
      ordering->AddElementToGroup(state.e[k].data(), 0);
    } else {
      auto* cost = new ceres::AutoDiffCostFunction<WeightedStopCost, 6, 7, 7>(
          new WeightedStopCost{pair.T_base_flange, pair.T_cam_target, ctx.in_hand,
                               MarginalWhitening(ctx, pair, X0, Y0)});
      problem.AddResidualBlock(cost, loss, state.x.data(), state.y.data());
    }
  }
  ceres::Solver::Options solver_options;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  solver_options.max_num_iterations = ctx.options.max_iterations;
  solver_options.function_tolerance = 1e-12;
  solver_options.parameter_tolerance = 1e-12;
  solver_options.gradient_tolerance = 1e-14;
  solver_options.num_threads = 1;
  if (eiv) {
    ordering->AddElementToGroup(state.x.data(), 1);
    ordering->AddElementToGroup(state.y.data(), 1);
    solver_options.linear_solver_type = ceres::DENSE_SCHUR;
    solver_options.linear_solver_ordering.reset(ordering);
  } else {
    delete ordering;
    solver_options.linear_solver_type = ceres::DENSE_QR;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  StageResult result;
  result.usable = summary.IsSolutionUsable();
  result.iterations = static_cast<int>(summary.iterations.size());
  if (!result.usable || !covariance) return result;

  for (const ceres::CovarianceAlgorithmType algorithm : {ceres::SPARSE_QR, ceres::DENSE_SVD}) {
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = algorithm;
    covariance_options.num_threads = 1;
    ceres::Covariance estimator(covariance_options);
    const std::vector<std::pair<const double*, const double*>> blocks = {
        {state.x.data(), state.x.data()}};
    if (!estimator.Compute(blocks, &problem)) continue;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> cov(x_basis.cols(),
                                                                               x_basis.cols());
    if (!estimator.GetCovarianceBlockInTangentSpace(state.x.data(), state.x.data(), cov.data())) {
      continue;
    }
    result.covariance = Matrix6d(x_basis * cov * x_basis.transpose());
    break;
  }
  return result;
}

// Least median of squares over random 3-stop subsets: the start with the smallest median χ².
bool RansacStart(const Context& ctx, State& state) {
  const std::size_t n = ctx.pairs.size();
  const Configuration configuration =
      ctx.in_hand ? Configuration::kEyeInHand : Configuration::kEyeToHand;
  double best = Median(MarginalChi2(ctx, state.x, state.y));
  bool improved = false;
  std::mt19937_64 rng(ctx.options.ransac_seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (int trial = 0; trial < ctx.options.ransac_trials; ++trial) {
    std::array<std::size_t, 3> idx{pick(rng), pick(rng), pick(rng)};
    if (idx[0] == idx[1] || idx[0] == idx[2] || idx[1] == idx[2]) continue;
    const std::vector<PosePair> subset = {ctx.pairs[idx[0]], ctx.pairs[idx[1]], ctx.pairs[idx[2]]};
    const std::vector<Motion> motions = FormMotions(subset, configuration, Pairing::kAll);
    const Result<HandEyeEstimate> estimate = SolveIdq(motions, TranslationNorm::kL2);
    if (!estimate) continue;
    const Pose Y = MeanConstantTransform(subset, estimate->X, configuration);
    const PoseBlock x = ToBlock(estimate->X), y = ToBlock(Y);
    const double median = Median(MarginalChi2(ctx, x, y));
    if (std::isfinite(median) && median < best) {
      best = median;
      state.x = x;
      state.y = y;
      improved = true;
    }
  }
  return improved;
}

Context MakeContext(std::span<const PosePair> pairs, Configuration configuration,
                    const RefineOptions& options) {
  Context ctx;
  ctx.pairs = pairs;
  ctx.in_hand = configuration == Configuration::kEyeInHand;
  ctx.options = options;
  ctx.w = WeightsFor(options.noise);
  return ctx;
}

}  // namespace

Eigen::Vector3d PoseUncertainty::rotation_std_rad() const {
  return covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
}
Eigen::Vector3d PoseUncertainty::translation_std_m() const {
  return covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
}
double PoseUncertainty::rotation_total_rad() const {
  return std::sqrt(std::max(0.0, covariance.block<3, 3>(0, 0).trace()));
}
double PoseUncertainty::translation_total_m() const {
  return std::sqrt(std::max(0.0, covariance.block<3, 3>(3, 3).trace()));
}

Result<Refinement> Refine(std::span<const PosePair> pairs, Configuration configuration,
                          const Pose& X0, const Pose& Y0, const RefineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = pairs.size();
  if (n < 3) return Error::Degenerate("refinement needs at least 3 stops");
  const NoiseModel& noise = options.noise;
  if (!(noise.robot_rotation_deg > 0 && noise.robot_translation_m > 0 &&
        noise.camera_rotation_deg > 0 && noise.camera_translation_m > 0)) {
    return Error::InvalidInput("/noise", "noise standard deviations must be positive");
  }
  const Context ctx = MakeContext(pairs, configuration, options);
  State state;
  state.x = ToBlock(X0);
  state.y = ToBlock(Y0);
  state.e.assign(n, ErrorBlock{0, 0, 0, 0, 0, 0});

  Refinement out;
  if (options.ransac_trials > 0) out.used_ransac_start = RansacStart(ctx, state);

  std::vector<bool> use(n, true);
  double scale2 = 1.0;
  std::vector<double> chi2 = MarginalChi2(ctx, state.x, state.y);
  if (options.robust) {
    if (options.estimate_scale) scale2 = RobustScale2(chi2);
    for (int pass = 0; pass < 2; ++pass) {
      const double a = options.cauchy_scale * std::sqrt(6.0 * scale2);
      const StageResult stage = SolveStage(ctx, state, use, a, false);
      out.iterations += stage.iterations;
      if (!stage.usable) return Error::Numerical("robust refinement did not converge");
      chi2 = MarginalChi2(ctx, state.x, state.y);
      if (options.estimate_scale) scale2 = RobustScale2(chi2);
    }
    for (std::size_t k = 0; k < n; ++k) use[k] = chi2[k] / scale2 <= options.outlier_chi2;
  }

  // Final least squares over the kept stops; the flags are re-checked at its optimum until stable.
  std::optional<Matrix6d> covariance;
  for (int round = 0; round < 3; ++round) {
    std::vector<bool> kept = use;
    if (!options.exclude_outliers) std::fill(kept.begin(), kept.end(), true);
    const std::size_t kept_count =
        static_cast<std::size_t>(std::count(kept.begin(), kept.end(), true));
    if (kept_count < 3) return Error::Degenerate("fewer than 3 stops are not outliers");
    for (std::size_t k = 0; k < n; ++k) {
      if (!kept[k]) state.e[k] = ErrorBlock{0, 0, 0, 0, 0, 0};
    }
    const StageResult stage = SolveStage(ctx, state, kept, 0.0, options.compute_covariance);
    out.iterations += stage.iterations;
    if (!stage.usable) return Error::Numerical("refinement did not converge");
    covariance = stage.covariance;
    chi2 = MarginalChi2(ctx, state.x, state.y);
    if (options.estimate_scale) {
      double sum = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (kept[k]) sum += chi2[k];
      }
      const double unknowns = options.fixed_axis_translation ? 11.0 : 12.0;
      const double dof = 6.0 * static_cast<double>(kept_count) - unknowns;
      scale2 = std::max(sum / std::max(dof, 1.0), 1e-12);
    }
    if (!options.robust) break;
    std::vector<bool> next(n);
    for (std::size_t k = 0; k < n; ++k) next[k] = chi2[k] / scale2 <= options.outlier_chi2;
    if (next == use) break;
    use = next;
  }

  out.X = FromBlockPose(state.x);
  out.Y = FromBlockPose(state.y);
  out.noise_scale = std::sqrt(scale2);
  for (std::size_t k = 0; k < n; ++k) {
    StopFit fit;
    fit.index = pairs[k].index;
    fit.chi2 = chi2[k] / scale2;
    fit.outlier = options.robust && !use[k];
    out.outlier_count += fit.outlier ? 1 : 0;
    out.stops.push_back(fit);
  }
  if (covariance) {
    PoseUncertainty u;
    u.covariance = *covariance * scale2;
    out.uncertainty = u;
  }
  out.duration_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

PoseUncertainty CramerRaoBound(std::span<const PosePair> pairs, Configuration configuration,
                               const Pose& X, const Pose& Y, const NoiseModel& noise,
                               const std::optional<FixedAxisTranslation>& fixed_axis) {
  const bool in_hand = configuration == Configuration::kEyeInHand;
  std::vector<PosePair> consistent(pairs.begin(), pairs.end());
  for (PosePair& pair : consistent) {
    const Pose& G = pair.T_base_flange;
    pair.T_cam_target = in_hand ? Pose(X.inverse() * G.inverse() * Y) : Pose(X.inverse() * G * Y);
  }
  RefineOptions options;
  options.noise = noise;
  options.form = RefineForm::kErrorsInVariables;
  options.max_iterations = 0;
  options.fixed_axis_translation = fixed_axis;
  const Context ctx = MakeContext(consistent, configuration, options);
  State state;
  state.x = ToBlock(X);
  state.y = ToBlock(Y);
  state.e.assign(consistent.size(), ErrorBlock{0, 0, 0, 0, 0, 0});
  const StageResult stage =
      SolveStage(ctx, state, std::vector<bool>(consistent.size(), true), 0.0, true);
  PoseUncertainty bound;
  if (stage.covariance) bound.covariance = *stage.covariance;
  return bound;
}

}  // namespace handeye
