// PLACEHOLDER until the stream-solver branch lands (issue 16): nearest camera-robot pairing at the
// fixed offset (0 when none), no estimation. Removed on merge.
#include <algorithm>
#include <cmath>

#include "solver/stream.h"

namespace handeye {

Result<StreamCalibration> CalibrateStream(std::span<const TimedPose> robot,
                                          std::span<const TimedPose> camera,
                                          const StreamOptions& stream,
                                          const CalibrationOptions& options) {
  StreamCalibration out;
  const double offset = stream.fixed_offset_s.value_or(0.0);
  for (std::size_t k = 0; k < camera.size() && robot.size() > 0; ++k) {
    const double t = camera[k].t_s + offset;
    const auto it = std::min_element(robot.begin(), robot.end(), [t](const auto& a, const auto& b) {
      return std::abs(a.t_s - t) < std::abs(b.t_s - t);
    });
    out.pairs.push_back({it->pose, camera[k].pose, static_cast<int>(k)});
    out.used_camera_times_s.push_back(camera[k].t_s);
  }
  Result<Calibration> calibration = Calibrate(out.pairs, options);
  if (!calibration) return calibration.error();
  out.calibration = *calibration;
  out.time_offset = {offset, 0.0, false};
  out.counts = {static_cast<int>(robot.size()), static_cast<int>(camera.size()),
                static_cast<int>(out.pairs.size())};
  return out;
}

std::vector<AngularSpeedSample> AngularSpeedCurve(std::span<const TimedPose> stream) {
  std::vector<AngularSpeedSample> curve;
  for (std::size_t i = 1; i < stream.size(); ++i) {
    const double dt = stream[i].t_s - stream[i - 1].t_s;
    if (dt <= 0) continue;
    const Eigen::AngleAxisd step(stream[i - 1].pose.linear().transpose() * stream[i].pose.linear());
    curve.push_back({0.5 * (stream[i].t_s + stream[i - 1].t_s), step.angle() / dt});
  }
  return curve;
}

}  // namespace handeye
