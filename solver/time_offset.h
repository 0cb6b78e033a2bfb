// The coarse clock offset between two pose streams (issue 16): robot time = camera time + δ. The
// angular speed |ω| of a rigid body is the same in every frame, so the robot's (flange) and the
// camera's (camera or target) speed curves are one curve shifted by δ, eye-in-hand and
// eye-to-hand alike; δ is where their cross-correlation peaks.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "solver/timed_pose.h"

namespace handeye {

struct AngularSpeedSample {
  double t_s = 0.0;        // the midpoint of the two samples, on the stream's clock
  double rad_per_s = 0.0;  // rotation angle between them over their time apart
};

// Samples closer than this are merged into one step of the speed curve: 1 ms of timestamp jitter
// over a 4 ms period would be 35 % noise in the speed.
inline constexpr double kMinSpeedBaselineS = 0.01;

// The coarse search correlates speeds over steps of at least this: a camera's frame-to-frame
// rotation noise (ETH's SR300: ~0.3° per frame) over 33 ms is ~0.2 rad/s of speed noise, more than
// a calibration motion's typical 0.1–0.5 rad/s; over 0.1 s it is a third of that.
inline constexpr double kCorrelationBaselineS = 0.1;

// The angular-speed curve of a stream (any order; duplicate times keep the first), times on the
// stream's own clock: for the dashboard, which plots the camera's shifted by δ over the robot's.
std::vector<AngularSpeedSample> AngularSpeedCurve(std::span<const TimedPose> stream);
// The same for a sorted stream, times relative to its reference, steps of min_baseline_s at least.
std::vector<AngularSpeedSample> AngularSpeedCurve(const SortedStream& stream,
                                                  double min_baseline_s = kMinSpeedBaselineS);

struct CoarseOffset {
  double seconds = 0.0;      // δ, robot time = camera time + δ
  double correlation = 0.0;  // Pearson correlation of the speed curves at the peak
  double grid_s = 0.0;       // the common grid's step
  bool at_edge = false;      // the peak is at ±max_offset_s: the true δ may lie beyond
};

// δ in [-max_offset_s, max_offset_s] that best aligns the speed curves (same time origin): both
// resampled on a common grid (step half the shorter median sampling period, 1 ms at least) and
// smoothed alike, the lag of the largest Pearson correlation, refined between grid points by a
// parabola. Nothing when the curves overlap for less than a second at every lag or are flat.
std::optional<CoarseOffset> CoarseTimeOffset(std::span<const AngularSpeedSample> robot,
                                             std::span<const AngularSpeedSample> camera,
                                             double max_offset_s);

}  // namespace handeye
