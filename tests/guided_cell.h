// A simulated cell whose camera sees the target (issue 15's view settings), for the guidance
// tests: the robot is sent to a pose, the pair it reports is the true robot pose and the camera
// pose X and Y imply, each with the noise of solver/refine.h's measurement model.
#pragma once

#include "solver/pose_information.h"
#include "solver/simulation.h"
#include "solver/view.h"

namespace handeye::testing {

struct GuidedCell {
  Configuration configuration = Configuration::kEyeInHand;
  Pose X = Pose::Identity();  // truth
  Pose Y = Pose::Identity();
  ViewSettings view;                  // defaults: 20° off-axis, 40° tilt
  DistanceRange distance{0.32, 0.5};  // 0.8–1.25× a 0.4 m working distance
  NoiseModel noise;                   // 0.1° / 0.5 mm camera, 0.02° / 0.2 mm robot
  Rng rng;

  // The pair reported at robot pose G (true poses perturbed; index as given).
  PosePair Measure(const Pose& G, int index) {
    PosePair pair;
    pair.T_base_flange = Perturb(G, noise.robot_rotation_deg, noise.robot_translation_m, rng);
    pair.T_cam_target = Perturb(PredictCamera(configuration, X, Y, G), noise.camera_rotation_deg,
                                noise.camera_translation_m, rng);
    pair.index = index;
    return pair;
  }
  // A robot pose with the target in view, uniformly over the view settings.
  Pose RandomViewRobot() {
    const Pose C = SampleView(view, distance, 0.0, 1, rng);
    return RobotForCamera(configuration, X, Y, C);
  }
};

inline GuidedCell MakeGuidedCell(Configuration configuration, std::uint64_t seed) {
  GuidedCell cell;
  cell.configuration = configuration;
  cell.rng.seed(seed);
  const bool in_hand = configuration == Configuration::kEyeInHand;
  cell.X = RandomPose(cell.rng, kPi, in_hand ? 0.1 : 1.0);
  // Y such that a flange pose near (0.5, 0, 0.5) sees the target head-on at 0.4 m.
  const Pose G0 = MakePose(RandomRotation(cell.rng, 0.0, kPi), Eigen::Vector3d(0.5, 0.0, 0.5));
  const Pose C0 = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.4));
  // eye-in-hand G X C = Y; eye-to-hand inv(G) X C = Y.
  cell.Y = in_hand ? Pose(G0 * cell.X * C0) : Pose(G0.inverse() * cell.X * C0);
  return cell;
}

}  // namespace handeye::testing
