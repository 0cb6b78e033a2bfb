// Simulated calibration data with known ground truth, for tests, benchmarks and `handeye simulate`.
// Lengths in metres, angles as the names say. Deterministic for a given generator state.
#pragma once

#include <optional>
#include <random>
#include <string>
#include <vector>

#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/noise_model.h"

namespace handeye {

using Rng = std::mt19937_64;

// Uniformly random unit axis.
// Three draws of `distribution` as a vector, drawn z, then y, then x. Sequenced on purpose: draws
// passed as a constructor's arguments happen in whatever order the compiler evaluates them (GCC
// right to left, Clang left to right), which made the simulated data, and every figure measured
// on them, depend on the compiler. This order is GCC's, so those figures stay as they were.
template <typename Distribution>
Eigen::Vector3d DrawVector(Distribution& distribution, Rng& rng) {
  const double z = distribution(rng);
  const double y = distribution(rng);
  const double x = distribution(rng);
  return {x, y, z};
}

Eigen::Vector3d RandomUnitVector(Rng& rng);
// Rotation about a uniformly random axis by an angle uniform in [min_angle_rad, max_angle_rad].
Eigen::Matrix3d RandomRotation(Rng& rng, double min_angle_rad, double max_angle_rad);
// Random pose: rotation as above with angle up to max_angle_rad, translation uniform in
// [-translation_range_m, translation_range_m] per axis.
Pose RandomPose(Rng& rng, double max_angle_rad, double translation_range_m);
// T multiplied by a small Gaussian perturbation: rotation vector with σ per axis (deg), translation
// with σ per axis (m). Applied on the right (noise in T's own frame).
Pose Perturb(const Pose& T, double rotation_sigma_deg, double translation_sigma_m, Rng& rng);

// A calibration run of absolute pose pairs around a known X and Y.
struct RunScenario {
  Configuration configuration = Configuration::kEyeInHand;
  int stops = 15;
  double max_tilt_deg = 40.0;         // flange orientations spread up to this angle around a mean
  double translation_range_m = 0.15;  // flange positions spread per axis
  double camera_rotation_noise_deg = 0.0;   // σ per axis on C_i
  double camera_translation_noise_m = 0.0;  // lateral (camera x, y); also depth unless set below
  // σ along the camera's +z (solver/noise_model.h); unset: the lateral σ (isotropic noise).
  std::optional<double> camera_depth_noise_m;
  double robot_rotation_noise_deg = 0.0;  // σ per axis on G_i
  double robot_translation_noise_m = 0.0;
};

// The σ's a scenario draws with, as the refinement's noise model.
NoiseModel ScenarioNoise(const RunScenario& scenario);

struct SimulatedRun {
  Pose X;  // ground truth (T_flange_cam eye-in-hand, T_base_cam eye-to-hand)
  Pose Y;  // ground truth (T_base_target eye-in-hand, T_flange_target eye-to-hand)
  std::vector<PosePair> pairs;
};

SimulatedRun SimulateRun(const RunScenario& scenario, Rng& rng);

// The realistic cell of docs/conventions.md "Simulation scenarios": camera noise 0.1° / 0.5 mm,
// robot noise 0.02° / 0.2 mm per axis.
RunScenario RealisticCellScenario(Configuration configuration, int stops = 15);

// The cells of issue 13, 15 stops, robot 0.02° / 0.2 mm per axis unless said: the realistic cell
// (camera 0.1° / 0.5 mm), translation-noisy camera (0.05° / 3 mm), rotation-noisy camera
// (0.5° / 0.5 mm), noisy robot (0.1° / 1 mm, camera 0.05° / 0.3 mm), camera depth noise (0.05°,
// 0.3 mm lateral, 3 mm along +z) and the realistic cell eye-to-hand.
struct NamedScenario {
  std::string name;
  RunScenario run;
};
std::vector<NamedScenario> NoiseModelScenarios(int stops = 15);

// The paper's protocol (docs/conventions.md "Simulation scenarios"): N motions B_i with random
// axes, rotation angle up to 30°, translation up to 50 mm per axis; A_i = X B_i inv(X); Gaussian
// noise on B only: rotation σ = 0.01·d deg, translation σ = 0.02·d mm per axis.
struct PaperMotions {
  Pose X;
  std::vector<Motion> motions;
};
PaperMotions SimulatePaperMotions(int motion_count, double noise_level_d, Rng& rng);

}  // namespace handeye
