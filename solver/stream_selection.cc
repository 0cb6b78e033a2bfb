#include "solver/stream_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handeye {

TrustedSamples TrustworthySamples(const PoseTrajectory& robot, std::span<const double> camera_t_s,
                                  double offset_s, const InterpolationLimits& limits) {
  TrustedSamples samples;
  for (std::size_t k = 0; k < camera_t_s.size(); ++k) {
    switch (CheckInterpolation(robot, camera_t_s[k] + offset_s, limits)) {
      case InterpolationTrust::kTrusted:
        samples.camera.push_back(k);
        ++samples.counts.trusted;
        break;
      case InterpolationTrust::kOutsideStream:
        ++samples.counts.outside_stream;
        break;
      case InterpolationTrust::kGap:
        ++samples.counts.gap;
        break;
      case InterpolationTrust::kFastRotation:
        ++samples.counts.fast_rotation;
        break;
      case InterpolationTrust::kFastAcceleration:
        ++samples.counts.fast_acceleration;
        break;
    }
  }
  return samples;
}

std::vector<std::size_t> SelectDiverseSamples(std::span<const Pose> camera_T_cam_target,
                                              std::span<const std::size_t> candidates,
                                              int max_samples) {
  const std::size_t n = candidates.size();
  const auto cap = static_cast<std::size_t>(std::max(max_samples, 0));
  if (n <= cap) return {candidates.begin(), candidates.end()};
  std::vector<Eigen::Quaterniond> q;
  std::vector<Eigen::Vector3d> t;
  q.reserve(n);
  t.reserve(n);
  for (const std::size_t k : candidates) {
    q.emplace_back(camera_T_cam_target[k].linear());
    t.emplace_back(camera_T_cam_target[k].translation());
  }
  const auto distance = [&](std::size_t a, std::size_t b) {
    const double dot = std::min(1.0, std::abs(q[a].dot(q[b])));
    return 2.0 * std::acos(dot) + (t[a] - t[b]).norm() / kSelectionMetresPerRadian;
  };
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  std::vector<bool> chosen(n, false);
  std::size_t next = 0;  // the earliest candidate first
  for (std::size_t round = 0; round < cap; ++round) {
    chosen[next] = true;
    std::size_t farthest = n;
    for (std::size_t k = 0; k < n; ++k) {
      if (chosen[k]) continue;
      nearest[k] = std::min(nearest[k], distance(k, next));
      if (farthest == n || nearest[k] > nearest[farthest]) farthest = k;
    }
    if (farthest == n) break;
    next = farthest;
  }
  std::vector<std::size_t> selected;
  selected.reserve(cap);
  for (std::size_t k = 0; k < n; ++k) {
    if (chosen[k]) selected.push_back(candidates[k]);
  }
  return selected;
}

std::vector<std::size_t> EvenlySpacedSamples(std::span<const std::size_t> candidates,
                                             std::size_t count) {
  if (candidates.size() <= count) return {candidates.begin(), candidates.end()};
  std::vector<std::size_t> spaced;
  spaced.reserve(count);
  for (std::size_t k = 0; k < count; ++k)
    spaced.push_back(candidates[k * candidates.size() / count]);
  return spaced;
}

}  // namespace handeye
