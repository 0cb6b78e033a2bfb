// Which camera samples of a stream become pose pairs (issue 16): those whose robot pose can be
// interpolated reliably, and of those at most a cap, spread over the orientations seen.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "solver/geometry.h"
#include "solver/pose_interpolation.h"

namespace handeye {

struct TrustCounts {
  int trusted = 0;
  int outside_stream = 0;  // camera time + δ before the first or after the last robot sample
  int gap = 0;
  int fast_rotation = 0;
  int fast_acceleration = 0;
};

struct TrustedSamples {
  std::vector<std::size_t> camera;  // indices of the trusted camera samples, in time order
  TrustCounts counts;
};

// The camera samples (times on the camera's clock, same origin as the trajectory's) whose robot
// pose at camera time + offset_s passes CheckInterpolation.
TrustedSamples TrustworthySamples(const PoseTrajectory& robot, std::span<const double> camera_t_s,
                                  double offset_s, const InterpolationLimits& limits);

// Translation in the selection's distance counts this many metres as one radian of rotation:
// orientations decide, positions only separate poses that share one.
inline constexpr double kSelectionMetresPerRadian = 0.5;

// Up to max_samples of `candidates` (indices into camera_T_cam_target), chosen by farthest-point
// sampling: from the earliest, each next is the candidate farthest from those already chosen, the
// distance of two camera poses being their rotation angle plus their translation apart over
// kSelectionMetresPerRadian. Well-separated orientations give the relative motions between the
// chosen stops large rotations about many axes, where the first max_samples of a stream would
// cover only its first seconds. Camera poses, not robot poses: they do not depend on the clock
// offset. Deterministic (ties go to the earlier sample); returned in time order. O(n · k).
std::vector<std::size_t> SelectDiverseSamples(std::span<const Pose> camera_T_cam_target,
                                              std::span<const std::size_t> candidates,
                                              int max_samples);

// At most `count` of `candidates`, evenly spread over their positions (all when fewer).
std::vector<std::size_t> EvenlySpacedSamples(std::span<const std::size_t> candidates,
                                             std::size_t count);

}  // namespace handeye
