#include "solver/suggest.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handeye {

namespace {

std::optional<UncertaintyTotals> TotalsOf(const Matrix12d& information, double scale2) {
  const std::optional<Matrix12d> covariance = CovarianceOf(information, scale2);
  if (!covariance) return std::nullopt;
  const PoseUncertainty u = XUncertainty(*covariance);
  return UncertaintyTotals{u.rotation_total_rad(), u.translation_total_m()};
}

// The information a stop at robot pose G would add, its camera pose taken as predicted.
Matrix12d CandidateInformation(const SuggestProblem& p, const Pose& G) {
  const Pose C = PredictCamera(p.configuration, p.X, p.Y, G);
  return StopInformation(LineariseStop(p.configuration, p.X, p.Y, G, C, p.noise));
}

bool Near(const Pose& a, const Pose& b) {
  return RotationDistance(a.linear(), b.linear()) < DegToRad(5.0) &&
         (a.translation() - b.translation()).norm() < 0.01;
}

}  // namespace

double GuidanceObjective(const UncertaintyTotals& sigma,
                         const std::optional<UncertaintyTotals>& target) {
  if (target) {
    return std::max(sigma.rotation_rad / target->rotation_rad,
                    sigma.translation_m / target->translation_m);
  }
  return RadToDeg(sigma.rotation_rad) + sigma.translation_m * 1e3;
}

std::optional<UncertaintyTotals> CurrentTotals(const SuggestProblem& problem) {
  return TotalsOf(problem.information, problem.noise_scale2);
}

std::vector<Suggestion> RankCandidates(const SuggestProblem& problem, std::span<const Pose> robots,
                                       int count) {
  std::vector<Suggestion> all;
  for (const Pose& G : robots) {
    const std::optional<UncertaintyTotals> after =
        TotalsOf(problem.information + CandidateInformation(problem, G), problem.noise_scale2);
    if (!after) continue;
    all.push_back({G, PredictCamera(problem.configuration, problem.X, problem.Y, G), after,
                   GuidanceObjective(*after, problem.target)});
  }
  std::stable_sort(all.begin(), all.end(), [](const Suggestion& a, const Suggestion& b) {
    return a.objective < b.objective;
  });
  std::vector<Suggestion> kept;
  for (const Suggestion& s : all) {
    if (static_cast<int>(kept.size()) >= count) break;
    const bool close = std::any_of(kept.begin(), kept.end(),
                                   [&](const Suggestion& k) { return Near(k.robot, s.robot); });
    if (!close) kept.push_back(s);
  }
  return kept;
}

std::vector<Pose> ViewCandidates(const SuggestProblem& problem, std::span<const Pose> cameras,
                                 const ViewSettings& view,
                                 const std::optional<Workspace>& workspace, int count,
                                 std::mt19937_64& rng) {
  std::vector<Pose> out;
  if (cameras.empty()) return out;
  const DistanceRange distance = ResolveDistance(view, cameras);
  // The robot goes where the estimate says; the camera lands where the truth says. Keep 3σ of the
  // estimate's error (X and Y together) inside the limits, so that the true view stays within.
  double rotation_margin_rad = DegToRad(5.0), translation_margin_m = 0.02;
  if (const std::optional<Matrix12d> cov =
          CovarianceOf(problem.information, problem.noise_scale2)) {
    const double rot2 = cov->block<3, 3>(0, 0).trace() + cov->block<3, 3>(6, 6).trace();
    const double trans2 = cov->block<3, 3>(3, 3).trace() + cov->block<3, 3>(9, 9).trace();
    rotation_margin_rad = std::min(rotation_margin_rad, 3.0 * std::sqrt(std::max(rot2, 0.0)));
    translation_margin_m = std::min(translation_margin_m, 3.0 * std::sqrt(std::max(trans2, 0.0)));
  }
  ViewSettings inner = view;
  const DistanceRange inner_distance{distance.min_m + translation_margin_m,
                                     distance.max_m - translation_margin_m};
  const double off_axis_margin_deg =
      RadToDeg(rotation_margin_rad + translation_margin_m / std::max(inner_distance.min_m, 1e-3));
  inner.max_off_axis_deg =
      std::max(0.5 * view.max_off_axis_deg, view.max_off_axis_deg - off_axis_margin_deg);
  inner.max_tilt_deg =
      std::max(0.5 * view.max_tilt_deg, view.max_tilt_deg - RadToDeg(rotation_margin_rad));
  if (inner.max_roll_deg) {
    inner.max_roll_deg =
        std::max(0.5 * *view.max_roll_deg, *view.max_roll_deg - RadToDeg(rotation_margin_rad));
  }
  if (!(inner_distance.max_m > inner_distance.min_m)) return out;
  int z_sum = 0;
  for (const Pose& C : cameras) z_sum += TargetZSign(C);
  const int z_sign = z_sum >= 0 ? 1 : -1;
  const double reference_roll = ViewOf(cameras.front()).roll_deg;
  // Rejection at the cone edges and the workspace box: a bounded number of tries.
  for (int attempt = 0; attempt < 50 * count && static_cast<int>(out.size()) < count; ++attempt) {
    const Pose C = SampleView(inner, inner_distance, reference_roll, z_sign, rng);
    if (!InView(C, inner, inner_distance, reference_roll)) continue;
    const Pose G = RobotForCamera(problem.configuration, problem.X, problem.Y, C);
    if (workspace && !InWorkspace(G, *workspace)) continue;
    out.push_back(G);
  }
  return out;
}

std::optional<int> StopsToTarget(const SuggestProblem& problem, std::span<const Pose> robots,
                                 int max_stops) {
  if (!problem.target || robots.empty()) return std::nullopt;
  std::vector<Matrix12d> added;
  added.reserve(robots.size());
  for (const Pose& G : robots) added.push_back(CandidateInformation(problem, G));
  Matrix12d information = problem.information;
  for (int stops = 0; stops <= max_stops; ++stops) {
    const std::optional<UncertaintyTotals> now = TotalsOf(information, problem.noise_scale2);
    if (now && GuidanceObjective(*now, problem.target) <= 1.0) return stops;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_k = 0;
    for (std::size_t k = 0; k < added.size(); ++k) {
      const std::optional<UncertaintyTotals> after =
          TotalsOf(information + added[k], problem.noise_scale2);
      const double objective = after ? GuidanceObjective(*after, problem.target) : best;
      if (objective < best) {
        best = objective;
        best_k = k;
      }
    }
    information += added[best_k];
  }
  return std::nullopt;
}

std::vector<Suggestion> DefaultPlan(Configuration configuration, const PosePair& first,
                                    const ViewSettings& view, const DistanceRange& distance,
                                    const std::optional<Workspace>& workspace, int count) {
  const Pose& G1 = first.T_base_flange;
  const Pose& C1 = first.T_cam_target;
  // The guess: eye-in-hand X = I (so Y = G1 C1); eye-to-hand Y = I (so X = G1 C1⁻¹).
  const bool in_hand = configuration == Configuration::kEyeInHand;
  const Pose X0 = in_hand ? Pose::Identity() : Pose(G1 * C1.inverse());
  const Pose Y0 = in_hand ? Pose(G1 * C1) : Pose::Identity();
  const double reference_roll = ViewOf(C1).roll_deg;
  // Directions about two and three axes, alternating so that consecutive stops differ.
  const Eigen::Vector3d axes[] = {{1, 1, 0},  {0, 1, 1},  {1, 0, 1}, {1, -1, 1}, {1, -1, 0},
                                  {0, 1, -1}, {-1, 0, 1}, {1, 1, 1}, {-1, 1, 1}, {1, 1, -1}};
  std::vector<Suggestion> plan;
  for (const double angle_deg : {30.0, 20.0, 40.0, 25.0, 35.0}) {
    for (std::size_t k = 0; k < std::size(axes) && static_cast<int>(plan.size()) < count; ++k) {
      const Eigen::Vector3d axis = axes[k].normalized();
      for (const double sign : {1.0, -1.0}) {
        const Eigen::Matrix3d delta = RotationFromRotationVector(sign * DegToRad(angle_deg) * axis);
        const Pose C = MakePose(delta * C1.linear(), C1.translation());
        if (!InView(C, view, distance, reference_roll)) continue;
        const Pose G = RobotForCamera(configuration, X0, Y0, C);
        if (workspace && !InWorkspace(G, *workspace)) continue;
        const bool repeated = std::any_of(plan.begin(), plan.end(),
                                          [&](const Suggestion& s) { return Near(s.robot, G); });
        if (repeated) continue;
        plan.push_back({G, C, std::nullopt, 0.0});
        break;
      }
    }
  }
  return plan;
}

}  // namespace handeye
