#include "solver/motion_selection.h"

#include <algorithm>
#include <cmath>

#include "solver/geometry.h"

namespace handeye {

namespace {

// Lets the rotation angle decide among candidates whose axes are all parallel to those chosen.
constexpr double kAxisFloor = 1.0;
// 1/φ: the offsets m/φ mod 1 spread evenly over (0, 1) for every count (a Kronecker sequence).
constexpr double kGoldenFraction = 0.6180339887498949;

// The partner offsets in 1..n-1 shared by every stop: 1 first, then the golden-ratio sequence;
// all of them when there are at most kCandidatesPerStop.
std::vector<int> CandidateOffsets(int n) {
  std::vector<int> offsets;
  if (n - 1 <= kCandidatesPerStop) {
    for (int offset = 1; offset < n; ++offset) offsets.push_back(offset);
    return offsets;
  }
  std::vector<bool> taken(static_cast<std::size_t>(n), false);
  offsets.push_back(1);
  taken[1] = true;
  // Distinct offsets come fast (n - 1 > kCandidatesPerStop); the bound only guards the loop.
  for (int m = 1; static_cast<int>(offsets.size()) < kCandidatesPerStop && m < 64 * n; ++m) {
    const double fraction = std::fmod(m * kGoldenFraction, 1.0);
    const int offset = 1 + static_cast<int>(fraction * (n - 1));
    if (offset < n && !taken[static_cast<std::size_t>(offset)]) {
      taken[static_cast<std::size_t>(offset)] = true;
      offsets.push_back(offset);
    }
  }
  return offsets;
}

struct Candidate {
  int partner = 0;
  double weight = 0.0;     // sin(θ/2) of the robot motion
  Eigen::Vector3d axis;    // its unit rotation axis
  double diversity = 1.0;  // min sin φ to the axes chosen so far (1 while none is)
};

// The robot motion's rotation between stops a < b (docs/conventions.md "Motions").
Eigen::Matrix3d RobotRotation(const PosePair& a, const PosePair& b, Configuration configuration) {
  const Eigen::Matrix3d& R_a = a.T_base_flange.linear();
  const Eigen::Matrix3d& R_b = b.T_base_flange.linear();
  return configuration == Configuration::kEyeInHand ? Eigen::Matrix3d(R_a.transpose() * R_b)
                                                    : Eigen::Matrix3d(R_a * R_b.transpose());
}

// Stop i's usable candidates with their weights and axes, leaving out partners already in
// kMaxMotionsPerPartner motions (`motions_of`).
std::vector<Candidate> ScoreCandidates(std::span<const PosePair> pairs, int i,
                                       std::span<const int> offsets, Configuration configuration,
                                       double min_rotation_rad, std::span<const int> motions_of) {
  const int n = static_cast<int>(pairs.size());
  std::vector<Candidate> candidates;
  candidates.reserve(offsets.size());
  for (int offset : offsets) {
    const int j = (i + offset) % n;
    if (motions_of[static_cast<std::size_t>(j)] >= kMaxMotionsPerPartner) continue;
    const PosePair& first = pairs[static_cast<std::size_t>(std::min(i, j))];
    const PosePair& second = pairs[static_cast<std::size_t>(std::max(i, j))];
    const Eigen::Matrix3d R_A = RobotRotation(first, second, configuration);
    const Eigen::Matrix3d R_B =
        first.T_cam_target.linear() * second.T_cam_target.linear().transpose();
    const double angle_A = RotationAngle(R_A);
    if (angle_A < min_rotation_rad || RotationAngle(R_B) < min_rotation_rad) continue;
    candidates.push_back(
        {j, std::sin(0.5 * angle_A), RotationVectorFromRotation(R_A) / angle_A, 1.0});
  }
  return candidates;
}

}  // namespace

std::vector<StopPair> SelectInformativePairs(std::span<const PosePair> pairs,
                                             Configuration configuration, double min_rotation_deg) {
  const int n = static_cast<int>(pairs.size());
  std::vector<StopPair> selected;
  if (n < 2) return selected;
  const std::vector<int> offsets = CandidateOffsets(n);
  const double min_rotation_rad = DegToRad(min_rotation_deg);
  selected.reserve(static_cast<std::size_t>(n) * kPartnersPerStop);
  std::vector<int> motions_of(static_cast<std::size_t>(n), 0);  // selected motions per stop
  for (int i = 0; i < n; ++i) {
    std::vector<Candidate> candidates =
        ScoreCandidates(pairs, i, offsets, configuration, min_rotation_rad, motions_of);
    for (int chosen = 0; chosen < kPartnersPerStop && !candidates.empty(); ++chosen) {
      const auto score = [](const Candidate& c) { return c.weight * (kAxisFloor + c.diversity); };
      // max_element keeps the first of equal scores: the smaller offset wins a tie.
      const auto best = std::max_element(
          candidates.begin(), candidates.end(),
          [&](const Candidate& a, const Candidate& b) { return score(a) < score(b); });
      selected.push_back({std::min(i, best->partner), std::max(i, best->partner)});
      ++motions_of[static_cast<std::size_t>(i)];
      ++motions_of[static_cast<std::size_t>(best->partner)];
      const Eigen::Vector3d axis = best->axis;
      candidates.erase(best);
      for (Candidate& c : candidates) {
        const double sin_phi = c.axis.cross(axis).norm();  // sign-free: lines, not directions
        c.diversity = std::min(c.diversity, sin_phi);
      }
    }
  }
  std::sort(selected.begin(), selected.end());
  selected.erase(std::unique(selected.begin(), selected.end()), selected.end());
  return selected;
}

}  // namespace handeye
