// STAND-IN for solver/stream_simulation.h of the stream-solver branch (issue 16), a copy of its
// StreamScenario / SimulatedStream / SimulateStream so that `handeye simulate stream` builds before
// that branch lands. Once solver/stream_simulation.h exists this header only includes it and
// stream_simulation_stand_in.cc compiles to nothing: delete both files after the merge.
#pragma once

#if __has_include("solver/stream_simulation.h")
#include "solver/stream_simulation.h"
#else
#include <vector>

#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/simulation.h"
#include "solver/stream.h"

namespace handeye {

struct StreamScenario {
  Configuration configuration = Configuration::kEyeInHand;
  double duration_s = 30.0;
  double robot_rate_hz = 200.0;
  double camera_rate_hz = 20.0;
  double time_offset_s = 0.0;        // δ: robot time = camera time + δ
  double timestamp_jitter_s = 1e-3;  // σ of the robot's timestamps about its true sampling times
  double camera_rotation_sigma_deg = 0.1;  // per axis, in the camera frame
  double camera_translation_sigma_m = 0.5e-3;
  double robot_rotation_sigma_deg = 0.0;  // per axis, in the flange frame
  double robot_translation_sigma_m = 0.0;
  // Scale of the motion: each rotation-vector axis is a sum of three sinusoids (periods of about
  // 20, 9 and 5 s) of amplitude up to this; |ω| then peaks near 1 rad/s at 0.25 rad.
  double rotation_amplitude_rad = 0.25;
  double translation_amplitude_m = 0.08;  // the same per translation axis
  double start_time_s = 1.7e9;            // robot clock at the start: epoch-like seconds
};

struct SimulatedStream {
  std::vector<TimedPose> robot;   // T_base_flange, robot clock, sampling order (jitter may swap
                                  // neighbours)
  std::vector<TimedPose> camera;  // T_cam_target, camera clock, time order
  Pose X = Pose::Identity();      // T_flange_cam eye-in-hand, T_base_cam eye-to-hand
  Pose Y = Pose::Identity();      // T_base_target eye-in-hand, T_flange_target eye-to-hand
  double time_offset_s = 0.0;
};

SimulatedStream SimulateStream(const StreamScenario& scenario, Rng& rng);

}  // namespace handeye
#endif
