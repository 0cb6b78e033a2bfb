// Simulated four-axis (SCARA) cells with known ground truth (issue 14): every flange orientation
// is Rz(θ) · R_mount (rotation about the base z only; the flange z points down), positions spread
// in x, y and z. Same measurement model as solver/simulation.h. Lengths in metres.
#pragma once

#include "solver/simulation.h"

namespace handeye {

struct ScaraScenario {
  Configuration configuration = Configuration::kEyeInHand;
  int stops = 15;
  double max_turn_deg = 90.0;  // θ uniform in [-max, max] about the base z
  Eigen::Vector3d translation_range_m{0.15, 0.15, 0.05};  // flange positions spread per axis
  double camera_rotation_noise_deg = 0.0;                 // σ per axis on C_i
  double camera_translation_noise_m = 0.0;
  double robot_rotation_noise_deg = 0.0;  // σ per axis on G_i
  double robot_translation_noise_m = 0.0;
};

SimulatedRun SimulateScaraRun(const ScaraScenario& scenario, Rng& rng);

// The realistic cell of docs/conventions.md "Simulation scenarios" on a SCARA: camera
// 0.1° / 0.5 mm, robot 0.02° / 0.2 mm per axis.
ScaraScenario RealisticScaraScenario(Configuration configuration, int stops = 15);

}  // namespace handeye
