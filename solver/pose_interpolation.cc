#include "solver/pose_interpolation.h"

#include <algorithm>
#include <cassert>
#include <utility>

namespace handeye {

Pose InterpolatePose(const Pose& a, const Pose& b, double s) {
  const Eigen::Vector3d w = RotationVectorFromRotation(a.linear().transpose() * b.linear());
  return MakePose(a.linear() * RotationFromRotationVector(s * w),
                  (1.0 - s) * a.translation() + s * b.translation());
}

PoseTrajectory::PoseTrajectory(std::vector<double> t_s, std::vector<Pose> poses)
    : t_s_(std::move(t_s)), poses_(std::move(poses)) {
  assert(t_s_.size() == poses_.size() && !t_s_.empty());
  segment_rotation_.reserve(poses_.size());
  for (std::size_t i = 0; i + 1 < poses_.size(); ++i) {
    segment_rotation_.push_back(
        RotationVectorFromRotation(poses_[i].linear().transpose() * poses_[i + 1].linear()));
  }
}

std::optional<std::size_t> PoseTrajectory::Segment(double t_s) const {
  if (size() < 2 || t_s < start_s() || t_s > end_s()) return std::nullopt;
  const auto upper = std::upper_bound(t_s_.begin(), t_s_.end(), t_s);
  const auto i = static_cast<std::size_t>(upper - t_s_.begin());
  return i >= size() ? size() - 2 : i - 1;  // t_s == end_s: the last segment
}

std::size_t PoseTrajectory::NearestSegment(double t_s) const {
  if (t_s <= start_s()) return 0;
  if (t_s >= end_s()) return size() - 2;
  return *Segment(t_s);
}

Pose PoseTrajectory::At(double t_s) const {
  if (size() == 1 || t_s <= start_s()) return poses_.front();
  if (t_s >= end_s()) return poses_.back();
  const std::size_t i = *Segment(t_s);
  const double s = (t_s - t_s_[i]) / (t_s_[i + 1] - t_s_[i]);
  return MakePose(poses_[i].linear() * RotationFromRotationVector(s * segment_rotation_[i]),
                  (1.0 - s) * poses_[i].translation() + s * poses_[i + 1].translation());
}

namespace {

// Angular velocity (rad/s, in sample a's frame) between samples a < b.
Eigen::Vector3d AngularVelocity(const PoseTrajectory& trajectory, std::size_t a, std::size_t b) {
  const std::vector<Pose>& poses = trajectory.poses();
  const double dt = trajectory.times_s()[b] - trajectory.times_s()[a];
  return RotationVectorFromRotation(poses[a].linear().transpose() * poses[b].linear()) / dt;
}

}  // namespace

AngularRates AngularRatesAt(const PoseTrajectory& trajectory, double t_s) {
  const std::optional<std::size_t> segment = trajectory.Segment(t_s);
  if (!segment) return {};
  const std::vector<double>& t = trajectory.times_s();
  const std::size_t b = *segment, c = b + 1;
  // a: the last sample at or before t - W (else the first); d: the first at or after t + W.
  const auto before = std::upper_bound(t.begin(), t.end(), t_s - kAngularRateWindowS);
  const std::size_t a =
      std::min(b, before == t.begin() ? 0 : static_cast<std::size_t>(before - t.begin()) - 1);
  const auto after = std::lower_bound(t.begin(), t.end(), t_s + kAngularRateWindowS);
  const std::size_t d =
      std::max(c, after == t.end() ? t.size() - 1 : static_cast<std::size_t>(after - t.begin()));
  const Eigen::Vector3d w_before = AngularVelocity(trajectory, a, c);
  const Eigen::Vector3d w_after = AngularVelocity(trajectory, b, d);
  AngularRates rates;
  rates.speed_rad_s = std::max(w_before.norm(), w_after.norm());
  const double between_midpoints_s = 0.5 * ((t[b] + t[d]) - (t[a] + t[c]));
  if (between_midpoints_s > 0.0)
    rates.accel_rad_s2 = (w_after - w_before).norm() / between_midpoints_s;
  return rates;
}

InterpolationTrust CheckInterpolation(const PoseTrajectory& trajectory, double t_s,
                                      const InterpolationLimits& limits) {
  const std::optional<std::size_t> segment = trajectory.Segment(t_s);
  if (!segment) return InterpolationTrust::kOutsideStream;
  const std::vector<double>& t = trajectory.times_s();
  if (t_s - t[*segment] > limits.max_gap_s || t[*segment + 1] - t_s > limits.max_gap_s) {
    return InterpolationTrust::kGap;
  }
  const AngularRates rates = AngularRatesAt(trajectory, t_s);
  if (rates.speed_rad_s > limits.max_angular_speed_rad_s) return InterpolationTrust::kFastRotation;
  if (rates.accel_rad_s2 > limits.max_angular_accel_rad_s2) {
    return InterpolationTrust::kFastAcceleration;
  }
  return InterpolationTrust::kTrusted;
}

}  // namespace handeye
