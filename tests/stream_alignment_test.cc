// Calibration from pose streams (issue 16, solver/stream.h): interpolation, the clock offset δ
// (robot time = camera time + δ), the sample selection, the errors, simulated streams and the ETH
// ASL raw streams.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "matrix_json.h"
#include "solver/pose_interpolation.h"
#include "solver/stream.h"
#include "solver/stream_selection.h"
#include "stream_csv.h"
#include "test_support.h"

namespace handeye {
namespace {

using testing::RotationError;
using testing::TranslationError;

// A constant-velocity motion: R(t) = R0 Exp(ω t) (ω in the flange frame), p(t) = p0 + v t.
Pose ConstantVelocityPose(double t_s) {
  const Eigen::Matrix3d R0 = RotationFromRotationVector(Eigen::Vector3d(0.3, -1.1, 0.7));
  const Eigen::Vector3d omega(0.4, -0.2, 0.5), p0(0.5, -0.1, 0.8), v(0.05, 0.12, -0.03);
  return MakePose(R0 * RotationFromRotationVector(omega * t_s), p0 + v * t_s);
}

TEST(PoseInterpolation, ExactOnConstantVelocity) {
  Rng rng(3);
  std::uniform_real_distribution<double> step(0.002, 0.03);
  std::vector<double> t{0.0};
  while (t.back() < 2.0) t.push_back(t.back() + step(rng));
  std::vector<Pose> poses;
  poses.reserve(t.size());
  for (const double s : t) poses.push_back(ConstantVelocityPose(s));
  const PoseTrajectory trajectory(t, poses);
  std::uniform_real_distribution<double> when(0.0, t.back());
  for (int k = 0; k < 200; ++k) {
    const double s = when(rng);
    EXPECT_TRUE(testing::PosesNear(trajectory.At(s), ConstantVelocityPose(s), 1e-12, 1e-12)) << s;
  }
  // At the samples themselves, and clamped outside.
  EXPECT_TRUE(testing::PosesNear(trajectory.At(t[5]), poses[5], 1e-15, 1e-15));
  EXPECT_TRUE(testing::PosesNear(trajectory.At(-1.0), poses.front(), 0.0, 0.0));
  EXPECT_FALSE(trajectory.Segment(-1e-9).has_value());
  EXPECT_FALSE(trajectory.Segment(t.back() + 1e-9).has_value());
  // |ω| = 0.67 rad/s with no acceleration.
  const AngularRates rates = AngularRatesAt(trajectory, 1.0);
  EXPECT_NEAR(rates.speed_rad_s, Eigen::Vector3d(0.4, -0.2, 0.5).norm(), 1e-9);
  EXPECT_NEAR(rates.accel_rad_s2, 0.0, 1e-8);
}

TEST(PoseInterpolation, TrustNeedsSamplesOnBothSidesAndSlowSteadyMotion) {
  std::vector<double> t;
  std::vector<Pose> poses;
  for (int k = 0; k <= 100; ++k) {
    if (k > 40 && k < 50) continue;  // a 0.1 s gap between 0.4 and 0.5 s
    t.push_back(0.01 * k);
    poses.push_back(ConstantVelocityPose(0.01 * k));
  }
  const PoseTrajectory trajectory(t, poses);
  const InterpolationLimits limits{0.05, 1.0, 5.0};
  EXPECT_EQ(CheckInterpolation(trajectory, 0.2, limits), InterpolationTrust::kTrusted);
  EXPECT_EQ(CheckInterpolation(trajectory, 0.44, limits),
            InterpolationTrust::kGap);  // 0.06 s to 0.5
  EXPECT_EQ(CheckInterpolation(trajectory, 0.45, limits),
            InterpolationTrust::kTrusted);  // 0.05 each side
  EXPECT_EQ(CheckInterpolation(trajectory, 1.01, limits), InterpolationTrust::kOutsideStream);
  EXPECT_EQ(CheckInterpolation(trajectory, 0.2, {0.05, 0.5, 5.0}),
            InterpolationTrust::kFastRotation);
}

TEST(StreamInput, SortsAndKeepsTheFirstOfDuplicateTimes) {
  const std::vector<TimedPose> stream = {{3.0, ConstantVelocityPose(3)},
                                         {1.0, ConstantVelocityPose(1)},
                                         {2.0, ConstantVelocityPose(2)},
                                         {1.0, ConstantVelocityPose(7)}};
  const SortedStream sorted = SortStream(stream, 1.0);
  ASSERT_EQ(sorted.size(), 3U);
  EXPECT_EQ(sorted.t_s, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(sorted.input_index, (std::vector<int>{1, 2, 0}));
  EXPECT_TRUE(testing::PosesNear(sorted.poses[0], ConstantVelocityPose(1), 0.0, 0.0));
}

TEST(AngularSpeed, CurveOfAConstantVelocityStreamOnItsOwnClock) {
  std::vector<TimedPose> stream;
  stream.reserve(100);
  for (int k = 0; k < 100; ++k) {
    stream.push_back({1.7e9 + 0.004 * k, ConstantVelocityPose(0.004 * k)});
  }
  const std::vector<AngularSpeedSample> curve = AngularSpeedCurve(stream);
  ASSERT_GT(curve.size(), 20U);
  for (const AngularSpeedSample& sample : curve) {
    // Epoch seconds near 1.7e9 are spaced 2.4e-7 s apart: 2e-5 of a 12 ms step.
    EXPECT_NEAR(sample.rad_per_s, Eigen::Vector3d(0.4, -0.2, 0.5).norm(), 5e-5);
    EXPECT_GT(sample.t_s, 1.7e9);
    EXPECT_LT(sample.t_s, 1.7e9 + 0.4);
  }
}

StreamScenario Scenario(Configuration configuration, double offset_s, double robot_hz,
                        double camera_hz, double duration_s = 30.0) {
  StreamScenario scenario;
  scenario.configuration = configuration;
  scenario.time_offset_s = offset_s;
  scenario.robot_rate_hz = robot_hz;
  scenario.camera_rate_hz = camera_hz;
  scenario.duration_s = duration_s;
  return scenario;  // jitter 1 ms, camera 0.1° / 0.5 mm: the defaults
}

CalibrationOptions OptionsFor(Configuration configuration) {
  CalibrationOptions options;
  options.configuration = configuration;
  return options;
}

TEST(StreamCalibration, FixedOffsetIsUsedAsGiven) {
  Rng rng(11);
  const SimulatedStream sim =
      SimulateStream(Scenario(Configuration::kEyeInHand, 0.03, 200, 20, 20), rng);
  StreamOptions stream;
  stream.fixed_offset_s = 0.03;
  const Result<StreamCalibration> result =
      CalibrateStream(sim.robot, sim.camera, stream, OptionsFor(Configuration::kEyeInHand));
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_FALSE(result->time_offset.estimated);
  EXPECT_EQ(result->time_offset.seconds, 0.03);
  EXPECT_EQ(result->time_offset.sd, 0.0);
  EXPECT_EQ(result->counts.robot_samples, static_cast<int>(sim.robot.size()));
  EXPECT_EQ(result->counts.camera_samples, static_cast<int>(sim.camera.size()));
  EXPECT_EQ(result->counts.used, static_cast<int>(result->pairs.size()));
  EXPECT_EQ(result->used_camera_times_s.size(), result->pairs.size());
  EXPECT_TRUE(testing::PosesNear(result->calibration.estimate.X, sim.X, DegToRad(0.1), 1e-3));
}

TEST(StreamCalibration, NonOverlappingStreamsAreDegenerate) {
  Rng rng(12);
  SimulatedStream sim = SimulateStream(Scenario(Configuration::kEyeInHand, 0.0, 100, 20, 10), rng);
  for (TimedPose& sample : sim.camera) sample.t_s += 60.0;  // a minute later on the camera clock
  const Result<StreamCalibration> result =
      CalibrateStream(sim.robot, sim.camera, {}, OptionsFor(Configuration::kEyeInHand));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(result.error().message.find("do not overlap"), std::string::npos)
      << result.error().message;
  // With a fixed offset that does not bring them together, the same.
  StreamOptions fixed;
  fixed.fixed_offset_s = 0.5;
  const Result<StreamCalibration> with_fixed =
      CalibrateStream(sim.robot, sim.camera, fixed, OptionsFor(Configuration::kEyeInHand));
  ASSERT_FALSE(with_fixed.ok());
  EXPECT_EQ(with_fixed.error().code, ErrorCode::kDegenerate);
}

// A camera stream played backwards records no motion of the robot's: the coarse search may still
// find a peak inside ±max_offset_s, and the fine fit then ran seconds past it (-2.6 s for ±1 s in
// the eye-in-hand case here) and was served. An offset outside the range the user allows is
// refused.
TEST(StreamCalibration, AnOffsetOutsideTheSearchRangeIsNeverServed) {
  int refused_outside = 0;
  for (const Configuration configuration : {Configuration::kEyeInHand, Configuration::kEyeToHand}) {
    SCOPED_TRACE(testing::ConfigurationLabel(configuration));
    Rng rng(1);
    SimulatedStream sim = SimulateStream(Scenario(configuration, 0.0, 200, 20, 30), rng);
    std::vector<Pose> poses;
    for (const TimedPose& sample : sim.camera) poses.push_back(sample.pose);
    for (std::size_t k = 0; k < poses.size(); ++k) sim.camera[k].pose = poses[poses.size() - 1 - k];
    const StreamOptions stream;  // ±1 s
    const Result<StreamCalibration> result =
        CalibrateStream(sim.robot, sim.camera, stream, OptionsFor(configuration));
    if (result.ok()) {
      EXPECT_LE(std::abs(result->time_offset.seconds), stream.max_offset_s);
      continue;
    }
    EXPECT_NE(result.error().code, ErrorCode::kNumerical) << result.error().ToString();
    if (result.error().message.find("outside the search range") != std::string::npos) {
      EXPECT_EQ(result.error().code, ErrorCode::kDegenerate);
      EXPECT_NE(result.error().message.find("max_offset_s"), std::string::npos);
      ++refused_outside;
    }
  }
  EXPECT_GT(refused_outside, 0) << "no case reached the fine fit's range check";
}

TEST(StreamCalibration, TooFewSamplesNameTheStream) {
  Rng rng(13);
  const SimulatedStream sim =
      SimulateStream(Scenario(Configuration::kEyeInHand, 0.0, 100, 20, 5), rng);
  const std::vector<TimedPose> two(sim.robot.begin(), sim.robot.begin() + 2);
  const Result<StreamCalibration> result =
      CalibrateStream(two, sim.camera, {}, OptionsFor(Configuration::kEyeInHand));
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(result.error().path, "/streams/robot");
  const Result<StreamCalibration> camera_short = CalibrateStream(
      sim.robot, std::span(sim.camera).first(2), {}, OptionsFor(Configuration::kEyeInHand));
  ASSERT_FALSE(camera_short.ok());
  EXPECT_EQ(camera_short.error().path, "/streams/camera");
  // A camera stream of three samples while the robot stands still: nothing to align.
  std::vector<TimedPose> still(sim.robot.size(), sim.robot.front());
  for (std::size_t k = 0; k < still.size(); ++k) still[k].t_s = sim.robot[k].t_s;
  const Result<StreamCalibration> unmoving =
      CalibrateStream(still, sim.camera, {}, OptionsFor(Configuration::kEyeInHand));
  ASSERT_FALSE(unmoving.ok());
  EXPECT_EQ(unmoving.error().code, ErrorCode::kDegenerate) << unmoving.error().ToString();
}

TEST(StreamCalibration, UnsortedInputGivesTheSortedResult) {
  Rng rng(14);
  const SimulatedStream sim =
      SimulateStream(Scenario(Configuration::kEyeToHand, -0.04, 150, 25, 20), rng);
  std::vector<TimedPose> robot = sim.robot, camera = sim.camera;
  std::sort(robot.begin(), robot.end(),
            [](const TimedPose& a, const TimedPose& b) { return a.t_s < b.t_s; });
  Rng shuffle(15);
  std::vector<TimedPose> robot_shuffled = robot, camera_shuffled = camera;
  std::shuffle(robot_shuffled.begin(), robot_shuffled.end(), shuffle);
  std::shuffle(camera_shuffled.begin(), camera_shuffled.end(), shuffle);
  const CalibrationOptions options = OptionsFor(Configuration::kEyeToHand);
  const Result<StreamCalibration> sorted = CalibrateStream(robot, camera, {}, options);
  const Result<StreamCalibration> shuffled =
      CalibrateStream(robot_shuffled, camera_shuffled, {}, options);
  ASSERT_TRUE(sorted.ok()) << sorted.error().ToString();
  ASSERT_TRUE(shuffled.ok()) << shuffled.error().ToString();
  EXPECT_EQ(sorted->time_offset.seconds, shuffled->time_offset.seconds);
  EXPECT_EQ(sorted->used_camera_times_s, shuffled->used_camera_times_s);
  EXPECT_TRUE(testing::PosesNear(sorted->calibration.estimate.X, shuffled->calibration.estimate.X,
                                 1e-12, 1e-12));
  EXPECT_NEAR(sorted->time_offset.seconds, -0.04, 2e-3);
}

TEST(StreamCalibration, SelectionIsDeterministicAndSpreadOverTheStream) {
  Rng rng(16);
  const SimulatedStream sim =
      SimulateStream(Scenario(Configuration::kEyeInHand, 0.02, 200, 30, 40), rng);
  const CalibrationOptions options = OptionsFor(Configuration::kEyeInHand);
  const Result<StreamCalibration> first = CalibrateStream(sim.robot, sim.camera, {}, options);
  const Result<StreamCalibration> second = CalibrateStream(sim.robot, sim.camera, {}, options);
  ASSERT_TRUE(first.ok()) << first.error().ToString();
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(first->used_camera_times_s, second->used_camera_times_s);
  EXPECT_EQ(first->time_offset.seconds, second->time_offset.seconds);
  ASSERT_EQ(first->counts.used, 300);  // 1,200 camera samples, capped
  EXPECT_GT(first->counts.trustworthy, 300);
  // Not the first 300 (ten seconds): spread over the 40 s.
  const std::vector<double>& used = first->used_camera_times_s;
  EXPECT_GT(used.back() - used.front(), 35.0);
  EXPECT_TRUE(std::is_sorted(used.begin(), used.end()));
  for (std::size_t k = 1; k < first->pairs.size(); ++k) {
    EXPECT_LT(first->pairs[k - 1].index, first->pairs[k].index);
  }
}

// (a) Simulated continuous motion. Tolerances: δ within 2 ms of the truth. The fine fit's own
// standard error is 0.05–0.2 ms here (hundreds of samples while the flange turns at ~0.5 rad/s,
// 0.1° camera noise: 1.7 mrad / 0.5 rad/s ≈ 3.5 ms per sample and axis, averaged over ~1,000
// samples x 3 axes); the robot's 1 ms timestamp jitter adds up to ~0.5 ms (measured: 0.49 ms
// eye-to-hand at 250 Hz, 0.03 ms at most without jitter), so 2 ms is a safe bound. X: the RMS
// error over the cases within 1.3x that of the same solves given the true δ, and each case within
// 1.5x (plus 0.002° / 0.02 mm, so that two nearly equal tiny errors do not fail on their ratio).
// One realisation's ratio is noisy: eye-to-hand the camera is a metre from the base, so the
// 0.25 mrad a 0.5 ms offset error puts on the interpolated robot rotations moves X by ~0.1 mm,
// 1.37x in that case, while the others are 0.9–1.08x.
struct SimulatedCase {
  double offset_s;
  double robot_hz;
  double camera_hz;
  unsigned seed;
};

class SimulatedStreamTest : public ::testing::TestWithParam<Configuration> {};

TEST_P(SimulatedStreamTest, OffsetWithin2msAndXAsGoodAsWithTheTrueOffset) {
  const Configuration configuration = GetParam();
  std::vector<SimulatedCase> cases = {{-0.080, 100, 15, 1}, {-0.035, 250, 30, 2},
                                      {0.0, 200, 20, 3},    {0.050, 125, 25, 4},
                                      {0.080, 250, 15, 5},  {0.080, 100, 30, 6}};
  if (testing::kSanitized) cases.resize(2);
  const CalibrationOptions options = OptionsFor(configuration);
  testing::Rms rms_rotation, rms_rotation_given, rms_translation, rms_translation_given;
  for (const SimulatedCase& c : cases) {
    Rng rng(c.seed + (configuration == Configuration::kEyeToHand ? 100 : 0));
    const SimulatedStream sim = SimulateStream(
        Scenario(configuration, c.offset_s, c.robot_hz, c.camera_hz, testing::kSanitized ? 15 : 30),
        rng);
    const auto started = std::chrono::steady_clock::now();
    const Result<StreamCalibration> estimated = CalibrateStream(sim.robot, sim.camera, {}, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    StreamOptions truth;
    truth.fixed_offset_s = sim.time_offset_s;
    const Result<StreamCalibration> given = CalibrateStream(sim.robot, sim.camera, truth, options);
    ASSERT_TRUE(estimated.ok()) << estimated.error().ToString();
    ASSERT_TRUE(given.ok()) << given.error().ToString();
    const double offset_error_s = estimated->time_offset.seconds - sim.time_offset_s;
    const Pose& X = estimated->calibration.estimate.X;
    const Pose& X_given = given->calibration.estimate.X;
    const double rotation = RotationError(X, sim.X), rotation_given = RotationError(X_given, sim.X);
    const double translation = TranslationError(X, sim.X);
    const double translation_given = TranslationError(X_given, sim.X);
    std::cout << testing::ConfigurationLabel(configuration) << " δ " << c.offset_s * 1e3
              << " ms, robot " << c.robot_hz << " Hz, camera " << c.camera_hz << " Hz: δ error "
              << offset_error_s * 1e3 << " ms (sd " << estimated->time_offset.sd * 1e3
              << " ms, coarse error "
              << (estimated->time_offset.coarse_seconds - sim.time_offset_s) * 1e3
              << " ms), X error " << RadToDeg(rotation) << "° / " << translation * 1e3
              << " mm, with the true δ " << RadToDeg(rotation_given) << "° / "
              << translation_given * 1e3 << " mm (ratios " << rotation / rotation_given << ", "
              << translation / translation_given << "), used " << estimated->counts.used << " of "
              << estimated->counts.camera_samples << ", " << seconds << " s\n";
    EXPECT_LT(std::abs(offset_error_s), 2e-3) << c.offset_s;
    EXPECT_LE(rotation, 1.5 * rotation_given + DegToRad(0.002)) << c.offset_s;
    EXPECT_LE(translation, 1.5 * translation_given + 0.02e-3) << c.offset_s;
    rms_rotation.Add(rotation * rotation);
    rms_rotation_given.Add(rotation_given * rotation_given);
    rms_translation.Add(translation * translation);
    rms_translation_given.Add(translation_given * translation_given);
  }
  EXPECT_LE(rms_rotation.Value(), 1.3 * rms_rotation_given.Value());
  EXPECT_LE(rms_translation.Value(), 1.3 * rms_translation_given.Value());
}

INSTANTIATE_TEST_SUITE_P(Configurations, SimulatedStreamTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

// (b) The ETH ASL raw streams (tests/data/ethz_raw, BSD-3-Clause): the robot's T_base_hinge at
// 50 Hz, the camera's T_target_ir at 30 Hz (inverted here to T_ir_target). The reference δ is
// -17 ms (the offset that minimises the AX = XB angle mismatch; the example data set's pairs were
// interpolated at it) and the reference X Park–Martin's on those 169 pairs.
TEST(EthRawStreams, OffsetNearMinus17msAndXNearTheReference) {
  const std::filesystem::path data(HANDEYE_TEST_DATA_DIR);
  const std::vector<TimedPose> robot = testing::ReadPoseStreamCsv(
      data / "ethz_raw" / "robot_arm_complete_bag_color_and_ir_base_link_sr300_hinge.csv");
  std::vector<TimedPose> camera = testing::ReadPoseStreamCsv(
      data / "ethz_raw" / "robot_arm_complete_bag_color_and_ir_target_ir.csv");
  ASSERT_EQ(robot.size(), 2817U);
  ASSERT_EQ(camera.size(), 1703U);
  for (TimedPose& sample : camera)
    sample.pose = sample.pose.inverse();  // T_target_cam -> T_cam_target
  std::ifstream reference_file(data / "ethz_sr300_reference.json");
  const Pose reference_X = testing::PoseFromMatrixJson(
      nlohmann::json::parse(reference_file).at("reference_X").at("matrix"));

  const auto started = std::chrono::steady_clock::now();
  const Result<StreamCalibration> result =
      CalibrateStream(robot, camera, {}, OptionsFor(Configuration::kEyeInHand));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  const Pose& X = result->calibration.estimate.X;
  std::cout << "ETH: δ " << result->time_offset.seconds * 1e3 << " ms (sd "
            << result->time_offset.sd * 1e3 << " ms, coarse "
            << result->time_offset.coarse_seconds * 1e3 << " ms, correlation "
            << result->time_offset.correlation << ", " << result->time_offset.samples
            << " samples, " << result->time_offset.outliers << " outliers), X "
            << RadToDeg(RotationError(X, reference_X)) << "° / "
            << TranslationError(X, reference_X) * 1e3 << " mm from the reference, used "
            << result->counts.used << " of " << result->counts.trustworthy << " trustworthy of "
            << result->counts.camera_samples << ", " << seconds << " s\n";
  EXPECT_NEAR(result->time_offset.seconds, -0.017, 0.010);
  EXPECT_TRUE(result->time_offset.estimated);
  EXPECT_GT(result->time_offset.sd, 0.0);
  // Issue 16's bound: 0.6° / 10 mm. It lands at 0.47° / 7.0 mm. With the variance-component
  // estimation of independent per-stop noise it was 0.63° (and 0.55–0.68° for every subset of the
  // streams tried): interpolated pairs do not have such noise, so the refinement takes the joint
  // fit's scatter instead (solver/stream.cc StreamRefinement).
  EXPECT_TRUE(testing::PosesNear(X, reference_X, DegToRad(0.6), 10e-3));
  EXPECT_EQ(result->counts.robot_samples, 2817);
  EXPECT_EQ(result->counts.camera_samples, 1703);
  EXPECT_LE(result->counts.used, 300);
  // The daemon calls this on every auto-solve: well under two seconds in Release.
  if (!testing::kSanitized) {
    EXPECT_LT(seconds, 2.0);
  }
}

}  // namespace
}  // namespace handeye
