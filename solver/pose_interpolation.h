// The robot stream as a trajectory: its pose at any time between its samples (linear translation,
// SLERP rotation), and whether that interpolated pose can be trusted (issue 16).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "solver/geometry.h"

namespace handeye {

// Linear in translation, SLERP in rotation: s = 0 gives a, s = 1 gives b; the rotation is
// R_a Exp(s log(R_aᵀ R_b)), so a constant angular velocity in the pose's own frame is exact.
Pose InterpolatePose(const Pose& a, const Pose& b, double s);

// Samples at strictly increasing times (seconds, any common origin).
class PoseTrajectory {
 public:
  PoseTrajectory(std::vector<double> t_s, std::vector<Pose> poses);

  std::size_t size() const { return t_s_.size(); }
  double start_s() const { return t_s_.front(); }
  double end_s() const { return t_s_.back(); }
  const std::vector<double>& times_s() const { return t_s_; }
  const std::vector<Pose>& poses() const { return poses_; }

  // The segment i with t_i <= t <= t_{i+1}, or nothing outside [start_s, end_s].
  std::optional<std::size_t> Segment(double t_s) const;
  // Segment(t_s), or the first or last segment outside [start_s, end_s] (for extrapolation, which
  // keeps a fit of the time offset smooth where a sample's time + δ crosses an end). size() >= 2.
  std::size_t NearestSegment(double t_s) const;
  // The interpolated pose (clamped to the first and last samples outside them).
  Pose At(double t_s) const;
  // Rotation vector of R_iᵀ R_{i+1} (rad, in sample i's own frame): segment i's rotation.
  const Eigen::Vector3d& SegmentRotation(std::size_t i) const { return segment_rotation_[i]; }

 private:
  std::vector<double> t_s_;
  std::vector<Pose> poses_;
  std::vector<Eigen::Vector3d> segment_rotation_;
};

// When an interpolated robot pose is close enough to the true one. A timing error e turns into a
// pose error of about |ω| e, and linear interpolation errs by about |α| h² / 8 over a gap h.
struct InterpolationLimits {
  double max_gap_s = 0.05;                // a robot sample on each side within this
  double max_angular_speed_rad_s = 1.0;   // |ω| near the time
  double max_angular_accel_rad_s2 = 5.0;  // |α| near the time
};

// Angular velocities for the limits are taken over this much on each side of the time: over
// single periods of a 250 Hz stream, 1 ms timestamp jitter would make them 35 % noise.
inline constexpr double kAngularRateWindowS = 0.04;

enum class InterpolationTrust {
  kTrusted,
  kOutsideStream,    // before the first or after the last robot sample
  kGap,              // the nearest robot sample on one side is farther than max_gap_s
  kFastRotation,     // |ω| above max_angular_speed_rad_s
  kFastAcceleration  // |α| above max_angular_accel_rad_s2
};

struct AngularRates {
  double speed_rad_s = 0.0;
  double accel_rad_s2 = 0.0;
};
// |ω| and |α| around time t (inside the trajectory): ω over [t - W, t] and [t, t + W] stretched
// to the nearest samples, W = kAngularRateWindowS; |ω| the larger, |α| their difference over the
// time between their midpoints.
AngularRates AngularRatesAt(const PoseTrajectory& trajectory, double t_s);

InterpolationTrust CheckInterpolation(const PoseTrajectory& trajectory, double t_s,
                                      const InterpolationLimits& limits);

}  // namespace handeye
