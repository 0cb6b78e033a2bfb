#include "solver/time_offset_fit.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solver/refine_problem.h"

namespace handeye {

namespace {

using refine_detail::CameraError;
using refine_detail::Cast;
using refine_detail::FromBlock;
using refine_detail::PoseBlock;
using refine_detail::RigidT;
using Vector6d = Eigen::Matrix<double, 6, 1>;

constexpr int kUnknowns = 13;  // X (6), Y (6), δ: tangent coordinates
// Median of χ² with one degree of freedom: a robust σ² is the median squared residual over it.
constexpr double kMedianChi2OneDof = 0.454936;

double ScalarPart(double v) { return v; }
template <typename T, int N>
double ScalarPart(const ceres::Jet<T, N>& v) {
  return v.a;
}

struct GroupWeights {
  double rotation = 1.0;     // 1/σ, rad⁻¹
  double translation = 1.0;  // 1/σ, m⁻¹
};

// One camera sample against the robot pose interpolated at its camera time + δ (the segment is
// chosen at δ's value; within it the pose is differentiable in δ). robot->size() >= 2.
struct OffsetSampleCost {
  const PoseTrajectory* robot;
  double t_camera_s;
  Pose C_obs;
  bool in_hand;
  const GroupWeights* w;

  template <typename T>
  bool operator()(const T* x, const T* y, const T* offset, T* r) const {
    const T t = T(t_camera_s) + offset[0];
    // Outside the robot stream the end segment extrapolates: no wall for the minimiser there (the
    // samples used in the end are checked at the final δ).
    const std::size_t i = robot->NearestSegment(ScalarPart(t));
    const std::vector<double>& times = robot->times_s();
    const std::vector<Pose>& poses = robot->poses();
    const T s = (t - T(times[i])) / T(times[i + 1] - times[i]);
    const Eigen::Vector3d& w_i = robot->SegmentRotation(i);
    const T angle_axis[3] = {s * w_i(0), s * w_i(1), s * w_i(2)};
    Eigen::Matrix<T, 3, 3> step;
    ceres::AngleAxisToRotationMatrix(angle_axis, ceres::ColumnMajorAdapter3x3(step.data()));
    RigidT<T> G;
    G.R = poses[i].linear().template cast<T>() * step;
    G.t = (T(1.0) - s) * poses[i].translation().template cast<T>() +
          s * poses[i + 1].translation().template cast<T>();
    CameraError(FromBlock(x), FromBlock(y), G, Cast<double>(C_obs), static_cast<const T*>(nullptr),
                in_hand, r);
    for (int k = 0; k < 3; ++k) r[k] *= T(w->rotation);
    for (int k = 3; k < 6; ++k) r[k] *= T(w->translation);
    return true;
  }
};

struct Unknowns {
  PoseBlock x{}, y{};
  double offset_s = 0.0;
};

class OffsetProblem {
 public:
  OffsetProblem(const PoseTrajectory& robot, std::span<const double> camera_t_s,
                std::span<const Pose> camera_poses, bool in_hand, bool estimate_offset)
      : robot_(robot),
        camera_t_s_(camera_t_s),
        camera_poses_(camera_poses),
        in_hand_(in_hand),
        estimate_offset_(estimate_offset) {}

  // Least squares over the samples `use` (time order) with weights w, in place on `u`.
  bool Solve(const std::vector<std::size_t>& use, const GroupWeights& w, Unknowns& u) {
    weights_ = w;
    problem_ = std::make_unique<ceres::Problem>();
    residual_blocks_.clear();
    problem_->AddParameterBlock(u.x.data(), 7, new refine_detail::LeftPoseManifold);
    problem_->AddParameterBlock(u.y.data(), 7, new refine_detail::LeftPoseManifold);
    problem_->AddParameterBlock(&u.offset_s, 1);
    if (!estimate_offset_) problem_->SetParameterBlockConstant(&u.offset_s);
    for (const std::size_t k : use) {
      auto* cost = new ceres::AutoDiffCostFunction<OffsetSampleCost, 6, 7, 7, 1>(
          new OffsetSampleCost{&robot_, camera_t_s_[k], camera_poses_[k], in_hand_, &weights_});
      residual_blocks_.push_back(
          problem_->AddResidualBlock(cost, nullptr, u.x.data(), u.y.data(), &u.offset_s));
    }
    ceres::Solver::Options options;
    options.logging_type = ceres::SILENT;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 100;
    options.function_tolerance = 1e-10;
    options.parameter_tolerance = 1e-10;
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, problem_.get(), &summary);
    unknowns_ = &u;
    return summary.IsSolutionUsable();
  }

  // Unweighted residual of camera sample k at u (past the robot stream's ends, against its end
  // segment extrapolated: the samples used in the end are checked at the final δ by the caller).
  Vector6d Residual(std::size_t k, const Unknowns& u) const {
    const GroupWeights unit;
    const OffsetSampleCost cost{&robot_, camera_t_s_[k], camera_poses_[k], in_hand_, &unit};
    Vector6d r;
    cost(u.x.data(), u.y.data(), &u.offset_s, r.data());
    return r;
  }

  // The whitened residuals and their Jacobian in the tangent coordinates, at the last solution.
  bool Linearise(Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
    ceres::Problem::EvaluateOptions evaluate;
    evaluate.parameter_blocks = {unknowns_->x.data(), unknowns_->y.data(), &unknowns_->offset_s};
    evaluate.residual_blocks = residual_blocks_;
    std::vector<double> residuals;
    ceres::CRSMatrix jacobian;
    if (!problem_->Evaluate(evaluate, nullptr, &residuals, nullptr, &jacobian)) return false;
    if (jacobian.num_cols != kUnknowns) return false;
    r = Eigen::Map<const Eigen::VectorXd>(residuals.data(),
                                          static_cast<Eigen::Index>(residuals.size()));
    J = Eigen::MatrixXd::Zero(jacobian.num_rows, jacobian.num_cols);
    for (int row = 0; row < jacobian.num_rows; ++row) {
      for (int e = jacobian.rows[static_cast<std::size_t>(row)];
           e < jacobian.rows[static_cast<std::size_t>(row) + 1]; ++e) {
        J(row, jacobian.cols[static_cast<std::size_t>(e)]) =
            jacobian.values[static_cast<std::size_t>(e)];
      }
    }
    return true;
  }

 private:
  const PoseTrajectory& robot_;
  std::span<const double> camera_t_s_;
  std::span<const Pose> camera_poses_;
  bool in_hand_;
  bool estimate_offset_;
  GroupWeights weights_;
  std::unique_ptr<ceres::Problem> problem_;
  std::vector<ceres::ResidualBlockId> residual_blocks_;
  Unknowns* unknowns_ = nullptr;
};

double Median(std::vector<double> values) {
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The variance of δ from the linearisation at the solution: the covariance (JᵀJ)⁻¹ scaled by the
// residual variance, or its Newey–West form over the samples in time order (Bartlett weights,
// bandwidth 4 (n/100)^(2/9)) where larger.
std::optional<double> OffsetVariance(const Eigen::VectorXd& r, const Eigen::MatrixXd& J) {
  const Eigen::Index rows = r.size();
  if (rows <= kUnknowns) return std::nullopt;
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0).all()) return std::nullopt;
  const Eigen::MatrixXd H_inv = ldlt.solve(Eigen::MatrixXd::Identity(kUnknowns, kUnknowns));
  const double variance_factor = r.squaredNorm() / static_cast<double>(rows - kUnknowns);
  const double model = H_inv(kUnknowns - 1, kUnknowns - 1) * variance_factor;

  const Eigen::Index n = rows / 6;
  Eigen::MatrixXd scores(kUnknowns, n);  // per sample: Jₖᵀ rₖ
  for (Eigen::Index k = 0; k < n; ++k) {
    scores.col(k) = J.middleRows(6 * k, 6).transpose() * r.segment(6 * k, 6);
  }
  const auto bandwidth = static_cast<Eigen::Index>(
      std::floor(4.0 * std::pow(static_cast<double>(n) / 100.0, 2.0 / 9.0)));
  Eigen::MatrixXd meat = scores * scores.transpose();
  for (Eigen::Index lag = 1; lag <= bandwidth && lag < n; ++lag) {
    const double weight = 1.0 - static_cast<double>(lag) / static_cast<double>(bandwidth + 1);
    const Eigen::MatrixXd cross = scores.leftCols(n - lag) * scores.rightCols(n - lag).transpose();
    meat += weight * (cross + cross.transpose());
  }
  const double hac = (H_inv * meat * H_inv)(kUnknowns - 1, kUnknowns - 1);
  return std::max(model, hac);
}

}  // namespace

Result<TimeOffsetFit> FitTimeOffset(const PoseTrajectory& robot, std::span<const double> camera_t_s,
                                    std::span<const Pose> camera_T_cam_target,
                                    Configuration configuration, const Pose& X0, const Pose& Y0,
                                    double offset0_s, const NoiseModel& prior,
                                    bool estimate_offset) {
  OffsetProblem problem(robot, camera_t_s, camera_T_cam_target,
                        configuration == Configuration::kEyeInHand, estimate_offset);
  Unknowns u{refine_detail::ToBlock(X0), refine_detail::ToBlock(Y0), offset0_s};
  std::vector<std::size_t> use(camera_t_s.size());
  for (std::size_t k = 0; k < use.size(); ++k) use[k] = k;
  const double rr = DegToRad(prior.robot_rotation_deg), cr = DegToRad(prior.camera_rotation_deg);
  GroupWeights w{1.0 / std::hypot(cr, rr),
                 1.0 / std::hypot(prior.camera_translation_m, prior.robot_translation_m)};
  // Rotation alone first: the translation residuals (outliers of centimetres in real data, lever
  // arms) give the joint cost local minima a few tens of ms apart, the rotation residuals (the
  // AX = XB angle mismatch) a single one over the coarse step's uncertainty.
  if (!problem.Solve(use, {w.rotation, 0.0}, u) || !problem.Solve(use, w, u)) {
    return Error::Numerical("the clock offset fit did not converge");
  }

  // Robust scatter of each group, then the samples far outside it left out.
  std::vector<Vector6d> residual(use.size());
  std::vector<double> rotation_sq, translation_sq;
  for (const std::size_t k : use) {
    residual[k] = problem.Residual(k, u);
    for (int i = 0; i < 3; ++i) rotation_sq.push_back(residual[k](i) * residual[k](i));
    for (int i = 3; i < 6; ++i) translation_sq.push_back(residual[k](i) * residual[k](i));
  }
  w.rotation = 1.0 / std::max(std::sqrt(Median(rotation_sq) / kMedianChi2OneDof), 1e-12);
  w.translation = 1.0 / std::max(std::sqrt(Median(translation_sq) / kMedianChi2OneDof), 1e-12);
  std::vector<std::size_t> kept;
  for (const std::size_t k : use) {
    const Vector6d& e = residual[k];
    const double chi2 =
        (e.head<3>() * w.rotation).squaredNorm() + (e.tail<3>() * w.translation).squaredNorm();
    if (chi2 <= kOffsetOutlierChi2) kept.push_back(k);
  }
  if (kept.size() < 3) return TooFewAgreeingSamples(kept.size(), use.size());

  // Least squares on the kept samples, reweighted once by their own scatter.
  TimeOffsetFit fit;
  for (int pass = 0; pass < 2; ++pass) {
    if (!problem.Solve(kept, w, u))
      return Error::Numerical("the clock offset fit did not converge");
    double rotation_ss = 0.0, translation_ss = 0.0;
    for (const std::size_t k : kept) {
      const Vector6d e = problem.Residual(k, u);
      rotation_ss += e.head<3>().squaredNorm();
      translation_ss += e.tail<3>().squaredNorm();
    }
    const auto axes = static_cast<double>(3 * kept.size());
    fit.rotation_sigma_rad = std::sqrt(rotation_ss / axes);
    fit.translation_sigma_m = std::sqrt(translation_ss / axes);
    if (pass == 0) {
      w.rotation = 1.0 / std::max(fit.rotation_sigma_rad, 1e-12);
      w.translation = 1.0 / std::max(fit.translation_sigma_m, 1e-12);
    }
  }
  fit.X = refine_detail::FromBlockPose(u.x);
  fit.Y = refine_detail::FromBlockPose(u.y);
  fit.offset_s = u.offset_s;
  if (estimate_offset) {
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    if (!problem.Linearise(r, J)) return Error::Numerical("the clock offset fit's Jacobian failed");
    const std::optional<double> variance = OffsetVariance(r, J);
    if (!variance) {
      return Error::Degenerate(
          "the clock offset is not determined: the streams do not rotate enough while both record");
    }
    fit.sd_s = std::sqrt(*variance);
  }
  fit.samples = static_cast<int>(kept.size());
  fit.outliers = static_cast<int>(use.size() - kept.size());
  return fit;
}

Error TooFewAgreeingSamples(std::size_t agreeing, std::size_t trustworthy) {
  return Error::Degenerate("only " + std::to_string(agreeing) + " of the " +
                           std::to_string(trustworthy) +
                           " trustworthy camera samples agree with the joint fit of X, Y and the "
                           "clock offset (at least 3 are needed)");
}

std::vector<double> SampleChi2(const PoseTrajectory& robot, std::span<const double> camera_t_s,
                               std::span<const Pose> camera_T_cam_target,
                               Configuration configuration, const TimeOffsetFit& fit) {
  const GroupWeights w{1.0 / std::max(fit.rotation_sigma_rad, 1e-12),
                       1.0 / std::max(fit.translation_sigma_m, 1e-12)};
  const PoseBlock x = refine_detail::ToBlock(fit.X), y = refine_detail::ToBlock(fit.Y);
  std::vector<double> chi2;
  chi2.reserve(camera_t_s.size());
  for (std::size_t k = 0; k < camera_t_s.size(); ++k) {
    const OffsetSampleCost cost{&robot, camera_t_s[k], camera_T_cam_target[k],
                                configuration == Configuration::kEyeInHand, &w};
    Vector6d r;
    cost(x.data(), y.data(), &fit.offset_s, r.data());
    chi2.push_back(r.squaredNorm());
  }
  return chi2;
}

}  // namespace handeye
