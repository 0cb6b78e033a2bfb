// PLACEHOLDER of the stream-solver branch's API (issue 16): replaced by that branch on merge.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "solver/calibrate.h"
#include "solver/simulation.h"

namespace handeye {
struct TimedPose {
  double t_s = 0.0;
  Pose pose = Pose::Identity();
};
struct StreamOptions {
  double max_offset_s = 1.0;
  std::optional<double> fixed_offset_s;
  double max_robot_gap_s = 0.1;
  double max_angular_speed_rad_s = 3.0;
  double max_angular_accel_rad_s2 = 30.0;
  int max_samples = 300;
};
struct TimeOffset {
  double seconds = 0.0;
  double sd = 0.0;
  bool estimated = false;
};
struct StreamCounts {
  int robot_samples = 0;
  int camera_samples = 0;
  int used = 0;
};
struct AngularSpeedSample {
  double t_s;
  double rad_per_s;
};
struct StreamCalibration {
  Calibration calibration;
  TimeOffset time_offset;
  StreamCounts counts;
  std::vector<PosePair> pairs;
  std::vector<double> used_camera_times_s;
};
Result<StreamCalibration> CalibrateStream(std::span<const TimedPose> robot,
                                          std::span<const TimedPose> camera,
                                          const StreamOptions& stream,
                                          const CalibrationOptions& options);
std::vector<AngularSpeedSample> AngularSpeedCurve(std::span<const TimedPose> stream);
}  // namespace handeye
