#include "solver/noise_model.h"

#include <cmath>

#include "solver/geometry.h"

namespace handeye {

double NoiseSigma(const NoiseModel& noise, NoiseComponent component) {
  switch (component) {
    case NoiseComponent::kCameraRotation:
      return DegToRad(noise.camera_rotation_deg);
    case NoiseComponent::kCameraTranslation:
      return noise.camera_translation_m;
    case NoiseComponent::kCameraDepth:
      return noise.camera_translation_depth_m;
    case NoiseComponent::kRobotRotation:
      return DegToRad(noise.robot_rotation_deg);
    case NoiseComponent::kRobotTranslation:
      return noise.robot_translation_m;
  }
  return 0.0;
}

void SetNoiseSigma(NoiseModel& noise, NoiseComponent component, double sigma) {
  switch (component) {
    case NoiseComponent::kCameraRotation:
      noise.camera_rotation_deg = RadToDeg(sigma);
      return;
    case NoiseComponent::kCameraTranslation:
      noise.camera_translation_m = sigma;
      return;
    case NoiseComponent::kCameraDepth:
      noise.camera_translation_depth_m = sigma;
      return;
    case NoiseComponent::kRobotRotation:
      noise.robot_rotation_deg = RadToDeg(sigma);
      return;
    case NoiseComponent::kRobotTranslation:
      noise.robot_translation_m = sigma;
      return;
  }
}

bool IsRotation(NoiseComponent component) {
  return component == NoiseComponent::kCameraRotation ||
         component == NoiseComponent::kRobotRotation;
}

std::string_view NoiseComponentName(NoiseComponent component) {
  switch (component) {
    case NoiseComponent::kCameraRotation:
      return "camera.rotation_deg";
    case NoiseComponent::kCameraTranslation:
      return "camera.translation";
    case NoiseComponent::kCameraDepth:
      return "camera.translation_depth";
    case NoiseComponent::kRobotRotation:
      return "robot.rotation_deg";
    case NoiseComponent::kRobotTranslation:
      return "robot.translation";
  }
  return "";
}

bool NoiseModelValid(const NoiseModel& noise) {
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    const double s = NoiseSigma(noise, static_cast<NoiseComponent>(k));
    if (!(std::isfinite(s) && s > 0)) return false;
  }
  return true;
}

}  // namespace handeye
