// The noise model of the pose pairs (issue 13): standard deviations per axis of the robot pose's
// and the camera pose's errors, and which of them a user fixed. Lengths in metres, angles as named.
//
// Measurement model (solver/simulation.h draws from it, solver/refine.h fits it):
// - robot: G_obs = G · [Exp(ω), δt], ω ~ N(0, σ_rr² I) (rad), δt ~ N(0, σ_rt² I) (m), in the
//   flange frame;
// - camera: R_obs = R_C · Exp(ω), ω ~ N(0, σ_cr² I) (rad), and t_obs = t_C + n with n in the camera
//   frame, n ~ N(0, diag(σ_cl², σ_cl², σ_cd²)): lateral (camera x, y) and depth (the optical axis,
//   camera +z; PnP and stereo depth are far noisier than lateral).
// With σ_cd = σ_cl this is the isotropic model C_obs = C · [Exp(ω), δt].
#pragma once

#include <array>
#include <string_view>

namespace handeye {

struct NoiseModel {
  double robot_rotation_deg = 0.02;
  double robot_translation_m = 0.2e-3;
  double camera_rotation_deg = 0.1;
  double camera_translation_m = 0.5e-3;        // lateral: camera x and y
  double camera_translation_depth_m = 0.5e-3;  // along the camera's +z
};

// The five variance components, in the order of NoiseModel's fields as arrays below.
enum class NoiseComponent {
  kCameraRotation,
  kCameraTranslation,  // lateral
  kCameraDepth,
  kRobotRotation,
  kRobotTranslation,
};
constexpr int kNoiseComponentCount = 5;
using NoiseFlags = std::array<bool, kNoiseComponentCount>;  // indexed by NoiseComponent

// σ of one component in radians or metres.
double NoiseSigma(const NoiseModel& noise, NoiseComponent component);
void SetNoiseSigma(NoiseModel& noise, NoiseComponent component, double sigma_rad_or_m);
bool IsRotation(NoiseComponent component);
// "camera.rotation_deg", "camera.translation", "camera.translation_depth", "robot.rotation_deg",
// "robot.translation": the names of the session's and the document's `noise` fields.
std::string_view NoiseComponentName(NoiseComponent component);

// Every σ positive and finite.
bool NoiseModelValid(const NoiseModel& noise);

}  // namespace handeye
