#include "solver/simulation.h"

namespace handeye {

Eigen::Vector3d RandomUnitVector(Rng& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = DrawVector(normal, rng);
  } while (v.norm() < 1e-6);
  return v.normalized();
}

Eigen::Matrix3d RandomRotation(Rng& rng, double min_angle_rad, double max_angle_rad) {
  const Eigen::Vector3d axis = RandomUnitVector(rng);
  const double angle = std::uniform_real_distribution<double>(min_angle_rad, max_angle_rad)(rng);
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

Pose RandomPose(Rng& rng, double max_angle_rad, double translation_range_m) {
  std::uniform_real_distribution<double> offset(-translation_range_m, translation_range_m);
  const Eigen::Vector3d t = DrawVector(offset, rng);
  return MakePose(RandomRotation(rng, 0.0, max_angle_rad), t);
}

Pose Perturb(const Pose& T, double rotation_sigma_deg, double translation_sigma_m, Rng& rng) {
  if (rotation_sigma_deg == 0.0 && translation_sigma_m == 0.0) return T;
  std::normal_distribution<double> rot(0.0, DegToRad(rotation_sigma_deg));
  std::normal_distribution<double> trans(0.0, translation_sigma_m);
  const Eigen::Vector3d omega = DrawVector(rot, rng);
  const Eigen::Vector3d dt = DrawVector(trans, rng);
  return T * MakePose(RotationFromRotationVector(omega), dt);
}

namespace {

// The camera's error of solver/noise_model.h; isotropic noise draws exactly as Perturb does.
Pose PerturbCamera(const Pose& C, const RunScenario& scenario, Rng& rng) {
  if (!scenario.camera_depth_noise_m) {
    return Perturb(C, scenario.camera_rotation_noise_deg, scenario.camera_translation_noise_m, rng);
  }
  std::normal_distribution<double> rot(0.0, DegToRad(scenario.camera_rotation_noise_deg));
  std::normal_distribution<double> lateral(0.0, scenario.camera_translation_noise_m);
  std::normal_distribution<double> depth(0.0, *scenario.camera_depth_noise_m);
  const Eigen::Vector3d omega = DrawVector(rot, rng);
  const double nx = lateral(rng), ny = lateral(rng), nz = depth(rng);
  return MakePose(C.linear() * RotationFromRotationVector(omega),
                  C.translation() + Eigen::Vector3d(nx, ny, nz));
}

}  // namespace

NoiseModel ScenarioNoise(const RunScenario& s) {
  return {s.robot_rotation_noise_deg, s.robot_translation_noise_m, s.camera_rotation_noise_deg,
          s.camera_translation_noise_m,
          s.camera_depth_noise_m.value_or(s.camera_translation_noise_m)};
}

SimulatedRun SimulateRun(const RunScenario& scenario, Rng& rng) {
  SimulatedRun run;
  const bool in_hand = scenario.configuration == Configuration::kEyeInHand;
  // A camera a few centimetres off the flange (eye-in-hand) or a metre from the base (eye-to-hand);
  // the target a metre ahead of the base (eye-in-hand) or a few centimetres off the flange.
  run.X = RandomPose(rng, kPi, in_hand ? 0.1 : 1.0);
  run.Y = RandomPose(rng, kPi, in_hand ? 1.0 : 0.1);
  const Pose flange_mean = MakePose(RandomRotation(rng, 0.0, kPi), Eigen::Vector3d(0.5, 0.0, 0.5));
  for (int k = 0; k < scenario.stops; ++k) {
    std::uniform_real_distribution<double> offset(-scenario.translation_range_m,
                                                  scenario.translation_range_m);
    // The offset before the tilt: the order these were always drawn in (see DrawVector).
    const Eigen::Vector3d position = flange_mean.translation() + DrawVector(offset, rng);
    const Eigen::Matrix3d tilt = RandomRotation(rng, 0.0, DegToRad(scenario.max_tilt_deg));
    const Pose G = MakePose(flange_mean.linear() * tilt, position);
    // eye-in-hand: G X C = Y  =>  C = inv(X) inv(G) Y;  eye-to-hand: inv(G) X C = Y  =>  C = inv(X)
    // G Y
    const Pose C =
        in_hand ? Pose(run.X.inverse() * G.inverse() * run.Y) : Pose(run.X.inverse() * G * run.Y);
    PosePair pair;
    pair.T_base_flange =
        Perturb(G, scenario.robot_rotation_noise_deg, scenario.robot_translation_noise_m, rng);
    pair.T_cam_target = PerturbCamera(C, scenario, rng);
    pair.index = k;
    run.pairs.push_back(pair);
  }
  return run;
}

RunScenario RealisticCellScenario(Configuration configuration, int stops) {
  RunScenario scenario;
  scenario.configuration = configuration;
  scenario.stops = stops;
  scenario.camera_rotation_noise_deg = 0.1;
  scenario.camera_translation_noise_m = 0.5e-3;
  scenario.robot_rotation_noise_deg = 0.02;
  scenario.robot_translation_noise_m = 0.2e-3;
  return scenario;
}

std::vector<NamedScenario> NoiseModelScenarios(int stops) {
  const auto cell = [stops](double camera_deg, double camera_m) {
    RunScenario s = RealisticCellScenario(Configuration::kEyeInHand, stops);
    s.camera_rotation_noise_deg = camera_deg;
    s.camera_translation_noise_m = camera_m;
    return s;
  };
  RunScenario robot = cell(0.05, 0.3e-3);
  robot.robot_rotation_noise_deg = 0.1;
  robot.robot_translation_noise_m = 1e-3;
  RunScenario depth = cell(0.05, 0.3e-3);
  depth.camera_depth_noise_m = 3e-3;
  return {{"realistic (camera 0.1 deg / 0.5 mm)", cell(0.1, 0.5e-3)},
          {"translation-noisy camera (0.05 deg / 3 mm)", cell(0.05, 3e-3)},
          {"rotation-noisy camera (0.5 deg / 0.5 mm)", cell(0.5, 0.5e-3)},
          {"noisy robot (0.1 deg / 1 mm; camera 0.05 deg / 0.3 mm)", robot},
          {"camera depth noise (0.05 deg, 0.3 mm lateral, 3 mm depth)", depth},
          {"eye-to-hand (camera 0.1 deg / 0.5 mm)",
           RealisticCellScenario(Configuration::kEyeToHand, stops)}};
}

PaperMotions SimulatePaperMotions(int motion_count, double noise_level_d, Rng& rng) {
  PaperMotions out;
  out.X = RandomPose(rng, kPi, 0.1);
  const double rotation_sigma_deg = 0.01 * noise_level_d;
  const double translation_sigma_m = 0.02e-3 * noise_level_d;
  for (int k = 0; k < motion_count; ++k) {
    const Pose B = RandomPose(rng, DegToRad(30.0), 0.05);
    Motion m;
    m.i = k;
    m.j = k + 1;
    m.A = out.X * B * out.X.inverse();
    m.B = Perturb(B, rotation_sigma_deg, translation_sigma_m, rng);
    out.motions.push_back(m);
  }
  return out;
}

}  // namespace handeye
