// The noise model estimated from the data (issue 13): the estimated σ's, user-fixed components,
// the defaults below 6 stops, the variance-factor test of a fixed model, χ² quantiles and 95 %
// radii, and the ETH set's two halves (tests/noise_acceptance_test.cc: the held-out check).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "api/dataset_json.h"
#include "solver/calibrate.h"
#include "solver/noise_estimation.h"
#include "solver/refine.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

// ---------------------------------------------------------------- the estimated model

// Both configurations: the σ's the data determine come back.
class NoiseRecovery : public ::testing::TestWithParam<Configuration> {};

// 100 stops: the depth rows carry some 50 degrees of freedom, so σ_depth is known to about 10 %
// (1/√(2r)); 25 % is 2.5 of those.
TEST_P(NoiseRecovery, HundredStopsRecoverTheDepthNoise) {
  RunScenario scenario = NoiseModelScenarios(100)[4].run;  // camera depth noise
  scenario.configuration = GetParam();
  Rng rng(31);
  const SimulatedRun run = SimulateRun(scenario, rng);
  CalibrationOptions options;
  options.configuration = GetParam();
  const Result<Calibration> c = Calibrate(run.pairs, options);
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  const NoiseFit& fit = c->refinement->noise;
  ASSERT_TRUE(fit.estimated);
  EXPECT_TRUE(fit.robot_translation_held);
  EXPECT_FALSE(fit.depth_tied);  // 3 mm against 0.3 mm: not the prior's ratio
  EXPECT_NEAR(fit.model.camera_rotation_deg, 0.05, 0.25 * 0.05);
  // Lateral and depth carry the robot's 0.2 mm (held): compare the sums the data determine.
  const double held = fit.model.robot_translation_m;
  EXPECT_NEAR(std::hypot(fit.model.camera_translation_m, held), std::hypot(0.3e-3, 0.2e-3),
              0.25 * 0.36e-3);
  EXPECT_NEAR(std::hypot(fit.model.camera_translation_depth_m, held), std::hypot(3e-3, 0.2e-3),
              0.25 * 3e-3);
  EXPECT_NEAR(fit.variance_factor, 1.0, 0.2);
}

INSTANTIATE_TEST_SUITE_P(Both, NoiseRecovery,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

TEST(NoiseModel, FixedComponentsKeepTheirValue) {
  const RunScenario scenario = NoiseModelScenarios()[1].run;  // translation-noisy camera
  Rng rng(5);
  const SimulatedRun run = SimulateRun(scenario, rng);
  CalibrationOptions options;
  options.refinement.noise.camera_rotation_deg = 0.07;
  options.refinement.noise_fixed[static_cast<std::size_t>(NoiseComponent::kCameraRotation)] = true;
  const Result<Calibration> c = Calibrate(run.pairs, options);
  ASSERT_TRUE(c.ok());
  const NoiseFit& fit = c->refinement->noise;
  EXPECT_TRUE(fit.estimated);
  EXPECT_EQ(fit.model.camera_rotation_deg, 0.07);
  EXPECT_FALSE(fit.estimated_components[static_cast<std::size_t>(NoiseComponent::kCameraRotation)]);
  EXPECT_GT(fit.model.camera_translation_m, 1.5e-3);  // estimated: the cell's 3 mm, not 0.5 mm
}

TEST(NoiseModel, FewerThanSixStopsUseTheDefaults) {
  Rng rng(6);
  const SimulatedRun run = SimulateRun(NoiseModelScenarios(5)[1].run, rng);
  const Result<Calibration> c = Calibrate(run.pairs, CalibrationOptions{});
  ASSERT_TRUE(c.ok());
  const NoiseFit& fit = c->refinement->noise;
  EXPECT_FALSE(fit.estimated);
  EXPECT_EQ(fit.model.camera_translation_m, NoiseModel{}.camera_translation_m);
  EXPECT_TRUE(fit.scaled);  // the defaults always take the residuals' scale
}

// A fully fixed model: kept when the residuals agree with it, scaled by the variance factor (and
// said so) when they do not; either way the reported σ stays honest over trials.
TEST(NoiseModel, AWrongFixedModelIsScaledByTheVarianceFactor) {
  const RunScenario scenario = NoiseModelScenarios()[0].run;  // camera 0.1° / 0.5 mm
  int right_scaled = 0, wrong_scaled = 0;
  testing::Rms z_trans;
  constexpr int kTrials = 20;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng(4000 + static_cast<unsigned>(trial));
    const SimulatedRun run = SimulateRun(scenario, rng);
    CalibrationOptions options;
    options.refinement.noise = ScenarioNoise(scenario);
    options.refinement.noise_fixed.fill(true);
    const Result<Calibration> right = Calibrate(run.pairs, options);
    for (int k = 0; k < kNoiseComponentCount; ++k) {  // every σ 3x too optimistic
      const auto component = static_cast<NoiseComponent>(k);
      SetNoiseSigma(options.refinement.noise, component,
                    NoiseSigma(options.refinement.noise, component) / 3.0);
    }
    const Result<Calibration> wrong = Calibrate(run.pairs, options);
    ASSERT_TRUE(right.ok() && wrong.ok());
    EXPECT_FALSE(right->refinement->noise.estimated);
    right_scaled += right->refinement->noise.scaled ? 1 : 0;
    wrong_scaled += wrong->refinement->noise.scaled ? 1 : 0;
    EXPECT_GT(wrong->refinement->noise.variance_factor, 5.0);
    const double et = testing::TranslationError(wrong->estimate.X, run.X);
    z_trans.Add(et * et / std::pow(wrong->refinement->uncertainty->translation_total_m(), 2));
  }
  EXPECT_LE(right_scaled, 2);  // a 99 % test
  EXPECT_EQ(wrong_scaled, kTrials);
  std::printf("  wrong fixed model: RMS translation error/σ after scaling %.3f\n", z_trans.Value());
  EXPECT_LE(z_trans.Value(), 1.25);
  EXPECT_GE(z_trans.Value(), 0.8);
}

TEST(NoiseModel, ChiSquareQuantilesAndRadii) {
  // Exact values (regularised incomplete gamma); Wilson–Hilferty is within 1 %.
  EXPECT_NEAR(ChiSquareQuantile(3, 0.95), 7.8147, 0.01 * 7.8147);
  EXPECT_NEAR(ChiSquareQuantile(10, 0.99), 23.2093, 0.01 * 23.2093);
  EXPECT_NEAR(ChiSquareQuantile(78, 0.005), 49.5816, 0.01 * 49.5816);
  EXPECT_NEAR(ChiSquareQuantile(1, 0.99), 6.6349, 0.01 * 6.6349);
  PoseUncertainty u;
  u.covariance.diagonal() << 1, 1, 1, 4, 4, 4;
  EXPECT_NEAR(u.rotation_radius95_rad(), std::sqrt(7.815), 0.01);
  EXPECT_NEAR(u.translation_radius95_m(), 2 * std::sqrt(7.815), 0.02);
  u.covariance.diagonal() << 1, 0, 0, 1, 1, 1;  // one axis only: 1.96 σ
  EXPECT_NEAR(u.rotation_radius95_rad(), 1.96, 0.03);
}

// ---------------------------------------------------------------- the ETH set, split in halves

TEST(NoiseModelRealData, EthHalvesAgreeWithinTheirReportedUncertainty) {
  std::ifstream file(std::string(HANDEYE_TEST_DATA_DIR) +
                     "/../../examples/ethz_sr300_eye_in_hand.json");
  ASSERT_TRUE(file.good());
  std::stringstream text;
  text << file.rdbuf();
  const Result<Dataset> dataset = ParseDatasetText(text.str());
  ASSERT_TRUE(dataset.ok()) << dataset.error().ToString();
  const std::size_t half = dataset->pairs.size() / 2;
  const std::vector<PosePair> first(dataset->pairs.begin(), dataset->pairs.begin() + half);
  const std::vector<PosePair> second(dataset->pairs.begin() + half, dataset->pairs.end());
  CalibrationOptions options;
  options.configuration = dataset->configuration;
  options.translation_norm = TranslationNorm::kL2;
  const Result<Calibration> a = Calibrate(first, options), b = Calibrate(second, options);
  ASSERT_TRUE(a.ok() && b.ok());
  const PoseUncertainty &ua = *a->refinement->uncertainty, &ub = *b->refinement->uncertainty;
  const double dr = testing::RotationError(a->estimate.X, b->estimate.X);
  const double dt = testing::TranslationError(a->estimate.X, b->estimate.X);
  const double sr = std::hypot(ua.rotation_total_rad(), ub.rotation_total_rad());
  const double st = std::hypot(ua.translation_total_m(), ub.translation_total_m());
  const NoiseModel& n = a->refinement->noise.model;
  std::printf(
      "  ETH halves differ by %.3f deg / %.2f mm = %.2f / %.2f combined σ; first half's model: "
      "camera %.3f deg, %.2f mm lateral, %.2f mm depth, robot %.3f deg, %.2f mm\n",
      RadToDeg(dr), 1e3 * dt, dr / sr, dt / st, n.camera_rotation_deg, 1e3 * n.camera_translation_m,
      1e3 * n.camera_translation_depth_m, n.robot_rotation_deg, 1e3 * n.robot_translation_m);
  EXPECT_LE(dr, 3.0 * sr);
  EXPECT_LE(dt, 3.0 * st);
}

}  // namespace
}  // namespace handeye
