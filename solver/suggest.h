// Where to stop next (issue 15): candidate robot poses that keep the target in view, ranked by the
// 1σ uncertainty of X predicted after adding each (one Gauss–Newton information update per
// candidate at the current estimate, solver/pose_information.h), and before any solve a default
// plan around the first stop. Frames and units as in solver/pose_information.h (metres, radians).
#pragma once

#include <optional>
#include <random>
#include <span>
#include <vector>

#include "solver/pose_information.h"
#include "solver/view.h"

namespace handeye {

// 1σ totals of X: sqrt of the traces of its rotation (rad) and translation (m) covariance blocks.
struct UncertaintyTotals {
  double rotation_rad = 0.0;
  double translation_m = 0.0;
};

// With a target: max(σ_rot / target_rot, σ_trans / target_trans) (≤ 1: reached). Without: σ_rot
// in degrees plus σ_trans in millimetres.
double GuidanceObjective(const UncertaintyTotals& sigma,
                         const std::optional<UncertaintyTotals>& target);

struct SuggestProblem {
  Configuration configuration = Configuration::kEyeInHand;
  Pose X = Pose::Identity(), Y = Pose::Identity();  // the current estimate
  Matrix12d information = Matrix12d::Zero();        // of the stops so far (unscaled noise)
  double noise_scale2 = 1.0;
  NoiseModel noise;
  std::optional<UncertaintyTotals> target;
};

// The totals of the current information; nullopt when it is singular.
std::optional<UncertaintyTotals> CurrentTotals(const SuggestProblem& problem);

struct Suggestion {
  Pose robot = Pose::Identity();               // T_base_flange to move to
  Pose camera_expected = Pose::Identity();     // T_cam_target X and Y predict there
  std::optional<UncertaintyTotals> predicted;  // after adding this stop; none in a default plan
  double objective = 0.0;
};

// Ranks `robots` (best first) and keeps `count`, skipping any within 5° and 10 mm of one kept.
std::vector<Suggestion> RankCandidates(const SuggestProblem& problem, std::span<const Pose> robots,
                                       int count);

// Robot poses whose predicted camera pose is in view (and the flange in the workspace, if given):
// `count` samples of SampleView, the target's z side and the roll reference from `cameras` (the
// stops' camera poses, the first one the roll reference). The limits are narrowed by 3σ of the
// estimate's error, so that the camera where the robot really goes stays in view.
std::vector<Pose> ViewCandidates(const SuggestProblem& problem, std::span<const Pose> cameras,
                                 const ViewSettings& view,
                                 const std::optional<Workspace>& workspace, int count,
                                 std::mt19937_64& rng);

// Greedy: how many stops, each the best of `robots` at the information so far, until the target is
// reached; nullopt without a target or when `max_stops` do not reach it. 0: reached already.
std::optional<int> StopsToTarget(const SuggestProblem& problem, std::span<const Pose> robots,
                                 int max_stops);

// Before a solve: rotations of 20–40° about two- and three-axis directions of the camera frame
// about the target origin, from the first stop, with the camera assumed on the flange with the
// flange's axes (eye-in-hand) or the target on the flange origin (eye-to-hand); only those whose
// camera pose stays in view. `first` is the first stop's pair.
std::vector<Suggestion> DefaultPlan(Configuration configuration, const PosePair& first,
                                    const ViewSettings& view, const DistanceRange& distance,
                                    const std::optional<Workspace>& workspace, int count);

}  // namespace handeye
