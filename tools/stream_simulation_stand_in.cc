// STAND-IN: a copy of the stream-solver branch's solver/stream_simulation.cc (see
// stream_simulation_stand_in.h); empty once that file exists. Delete after the merge.
#include "tools/stream_simulation_stand_in.h"

#if !__has_include("solver/stream_simulation.h")
#include <array>
#include <cmath>
#include <random>

namespace handeye {

namespace {

constexpr int kHarmonics = 3;
// Base frequencies (Hz) of the three sinusoids per axis, each drawn within ±25 % of these:
// incommensurate, so the trajectory does not repeat within a run.
constexpr std::array<double, kHarmonics> kBaseFrequencyHz = {0.05, 0.11, 0.19};

// A smooth vector function of time: per axis a sum of sinusoids with random amplitudes,
// frequencies and phases.
struct Wave {
  std::array<Eigen::Vector3d, kHarmonics> amplitude, frequency_hz, phase;

  Eigen::Vector3d At(double t_s) const {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int h = 0; h < kHarmonics; ++h) {
      for (int axis = 0; axis < 3; ++axis) {
        v(axis) +=
            amplitude[h](axis) * std::sin(2.0 * kPi * frequency_hz[h](axis) * t_s + phase[h](axis));
      }
    }
    return v;
  }
};

Wave RandomWave(double max_amplitude, Rng& rng) {
  std::uniform_real_distribution<double> amplitude(0.4 * max_amplitude, max_amplitude);
  std::uniform_real_distribution<double> factor(0.8, 1.25);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * kPi);
  Wave wave;
  for (int h = 0; h < kHarmonics; ++h) {
    for (int axis = 0; axis < 3; ++axis) {
      wave.amplitude[h](axis) = amplitude(rng);
      wave.frequency_hz[h](axis) = kBaseFrequencyHz[static_cast<std::size_t>(h)] * factor(rng);
      wave.phase[h](axis) = phase(rng);
    }
  }
  return wave;
}

}  // namespace

SimulatedStream SimulateStream(const StreamScenario& scenario, Rng& rng) {
  SimulatedStream stream;
  stream.time_offset_s = scenario.time_offset_s;
  const bool in_hand = scenario.configuration == Configuration::kEyeInHand;
  // As SimulateRun: the camera a few centimetres off the flange (eye-in-hand) or a metre from the
  // base (eye-to-hand), the target a metre from the base or a few centimetres off the flange.
  stream.X = RandomPose(rng, kPi, in_hand ? 0.1 : 1.0);
  stream.Y = RandomPose(rng, kPi, in_hand ? 1.0 : 0.1);
  const Pose flange_mean = MakePose(RandomRotation(rng, 0.0, kPi), Eigen::Vector3d(0.5, 0.0, 0.5));
  const Wave rotation = RandomWave(scenario.rotation_amplitude_rad, rng);
  const Wave translation = RandomWave(scenario.translation_amplitude_m, rng);
  // T_base_flange at true (robot clock) time t from the start.
  const auto flange_at = [&](double t_s) {
    return MakePose(flange_mean.linear() * RotationFromRotationVector(rotation.At(t_s)),
                    flange_mean.translation() + translation.At(t_s));
  };

  std::normal_distribution<double> jitter(0.0, scenario.timestamp_jitter_s);
  const auto robot_samples =
      static_cast<int>(std::floor(scenario.duration_s * scenario.robot_rate_hz));
  stream.robot.reserve(static_cast<std::size_t>(robot_samples) + 1);
  for (int k = 0; k <= robot_samples; ++k) {
    const double t_s = k / scenario.robot_rate_hz;
    const double stamp_error_s = scenario.timestamp_jitter_s > 0.0 ? jitter(rng) : 0.0;
    stream.robot.push_back({scenario.start_time_s + t_s + stamp_error_s,
                            Perturb(flange_at(t_s), scenario.robot_rotation_sigma_deg,
                                    scenario.robot_translation_sigma_m, rng)});
  }

  // The camera's first frame somewhere within its first period.
  std::uniform_real_distribution<double> first_frame(0.0, 1.0 / scenario.camera_rate_hz);
  const double camera_start_s = first_frame(rng);
  const auto camera_samples = static_cast<int>(
      std::floor((scenario.duration_s - camera_start_s) * scenario.camera_rate_hz));
  stream.camera.reserve(static_cast<std::size_t>(camera_samples) + 1);
  for (int j = 0; j <= camera_samples; ++j) {
    const double t_s = camera_start_s + j / scenario.camera_rate_hz;  // robot clock
    const Pose G = flange_at(t_s);
    // eye-in-hand: G X C = Y  =>  C = inv(X) inv(G) Y;  eye-to-hand: inv(G) X C = Y  =>
    // C = inv(X) G Y
    const Pose C = in_hand ? Pose(stream.X.inverse() * G.inverse() * stream.Y)
                           : Pose(stream.X.inverse() * G * stream.Y);
    // Camera clock = robot clock - δ.
    stream.camera.push_back(
        {scenario.start_time_s + t_s - scenario.time_offset_s,
         Perturb(C, scenario.camera_rotation_sigma_deg, scenario.camera_translation_sigma_m, rng)});
  }
  return stream;
}

}  // namespace handeye
#endif
