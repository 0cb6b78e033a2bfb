// Calibration from two pose streams (issue 16): the robot's T_base_flange at 100–500 Hz and the
// camera's T_cam_target at 10–30 Hz, each on its own clock, with robot time = camera time + δ.
//
// 1. Both streams sorted (duplicate times: the first kept), times taken from a common reference.
// 2. δ: fixed by the user, or coarse from the cross-correlation of the streams' angular speeds
//    (solver/time_offset.h), then fine jointly with X and Y by least squares over the camera
//    samples against the robot interpolated at camera time + δ (solver/time_offset_fit.h).
// 3. The camera samples whose robot pose at camera time + δ can be trusted
//    (solver/pose_interpolation.h) and that agree with the joint fit of X, Y and δ (χ²₆ within 30;
//    with a fixed δ the fit is of X and Y alone), at most max_samples of them spread over the
//    orientations seen (solver/stream_selection.h), paired with the interpolated robot poses.
// 4. Calibrate (solver/calibrate.h) on those pairs: residuals, refinement, noise, outliers and
//    uncertainty as for any data set.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "solver/calibrate.h"
#include "solver/motions.h"
#include "solver/status.h"
#include "solver/stream_simulation.h"
#include "solver/time_offset.h"
#include "solver/timed_pose.h"

namespace handeye {

struct StreamOptions {
  double max_offset_s = 1.0;             // coarse search range ±, seconds
  std::optional<double> fixed_offset_s;  // the user's δ: not estimated
  // The robot pose at camera time + δ is used only with a robot sample on each side within this
  // (a 20 Hz robot stream, or one dropped sample at 100 Hz, still passes).
  double max_robot_gap_s = 0.05;
  // Only where the robot turns slowly and steadily: a 1 ms timing error at 1 rad/s is 0.06° of
  // pose error, half a typical camera's noise; linear interpolation over 50 ms at 5 rad/s² errs
  // by at most 0.09° (|α| h² / 8).
  double max_angular_speed_rad_s = 1.0;
  double max_angular_accel_rad_s2 = 5.0;
  int max_samples = 300;  // cap on camera samples used, chosen for orientation (axis) diversity
};

struct TimeOffset {
  double seconds = 0.0;  // δ: robot time = camera time + δ
  double sd = 0.0;       // standard error (s); 0 when fixed
  bool estimated = false;
  double coarse_seconds = 0.0;  // the cross-correlation's δ (estimated only)
  double correlation = 0.0;     // the speed curves' correlation at the coarse δ
  int samples = 0;              // camera samples in the fine fit
  int outliers = 0;             // left out of the fine fit
};

struct StreamCounts {
  int robot_samples = 0;   // m, as given
  int camera_samples = 0;  // n, as given
  int used = 0;            // k: the pairs calibrated
  int trustworthy = 0;     // camera samples whose robot pose at camera time + δ can be trusted
  int consistent = 0;  // of those, the ones that agree with the joint fit (the selection's pool)
};

struct StreamCalibration {
  Calibration calibration;  // Calibrate() on `pairs`
  TimeOffset time_offset;
  StreamCounts counts;
  // The interpolated pairs used, in camera time order; PosePair::index = index of the camera
  // sample in time order.
  std::vector<PosePair> pairs;
  std::vector<double> used_camera_times_s;  // same order as pairs, the camera's clock
  double duration_ms = 0.0;                 // the whole stream solve (Calibrate's own is inside)
};

// Fewer samples than this in either stream are refused.
inline constexpr int kMinStreamSamples = 3;
// The fine δ fit uses at most this many trusted camera samples, evenly spread in time (δ's
// information comes from the motion all along; X and Y are nuisance there).
inline constexpr std::size_t kMaxOffsetFitSamples = 1000;

// robot: T_base_flange samples; camera: T_cam_target samples. Same meaning as CalibrationOptions
// in calibrate.h. kInvalidInput (path /streams/robot or /streams/camera, with the sample's
// position) for too few samples or non-finite values; kDegenerate when the streams do not
// overlap in time, their speeds cannot be aligned, or fewer than 3 camera samples are usable.
Result<StreamCalibration> CalibrateStream(std::span<const TimedPose> robot,
                                          std::span<const TimedPose> camera,
                                          const StreamOptions& stream,
                                          const CalibrationOptions& options);

}  // namespace handeye
