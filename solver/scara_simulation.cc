#include "solver/scara_simulation.h"

namespace handeye {

SimulatedRun SimulateScaraRun(const ScaraScenario& scenario, Rng& rng) {
  SimulatedRun run;
  const bool in_hand = scenario.configuration == Configuration::kEyeInHand;
  // A camera a few centimetres off the flange (eye-in-hand) or a metre from the base (eye-to-hand);
  // the target a metre from the base (eye-in-hand) or a few centimetres off the flange.
  run.X = RandomPose(rng, kPi, in_hand ? 0.1 : 1.0);
  run.Y = RandomPose(rng, kPi, in_hand ? 1.0 : 0.1);
  const Eigen::Matrix3d mount = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d centre(0.4, 0.0, 0.3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < scenario.stops; ++k) {
    const double theta = DegToRad(scenario.max_turn_deg) * unit(rng);
    const Eigen::Vector3d offset = DrawVector(unit, rng);
    const Pose G = MakePose(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) * mount,
                            centre + scenario.translation_range_m.cwiseProduct(offset));
    const Pose C =
        in_hand ? Pose(run.X.inverse() * G.inverse() * run.Y) : Pose(run.X.inverse() * G * run.Y);
    PosePair pair;
    pair.T_base_flange =
        Perturb(G, scenario.robot_rotation_noise_deg, scenario.robot_translation_noise_m, rng);
    pair.T_cam_target =
        Perturb(C, scenario.camera_rotation_noise_deg, scenario.camera_translation_noise_m, rng);
    pair.index = k;
    run.pairs.push_back(pair);
  }
  return run;
}

ScaraScenario RealisticScaraScenario(Configuration configuration, int stops) {
  ScaraScenario scenario;
  scenario.configuration = configuration;
  scenario.stops = stops;
  scenario.camera_rotation_noise_deg = 0.1;
  scenario.camera_translation_noise_m = 0.5e-3;
  scenario.robot_rotation_noise_deg = 0.02;
  scenario.robot_translation_noise_m = 0.2e-3;
  return scenario;
}

}  // namespace handeye
