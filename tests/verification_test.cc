// Verifications (issue 15): the χ² p-value against its closed form, the prediction in both
// configurations, and the acceptance figures on a simulated cell: an unbumped camera gives drifted
// verdicts on at most 2 % of verifications, a camera bumped by 0.5° and 3 mm reaches the drift
// state "drifted" (two drifted verdicts in a row) within 3 verifications in at least 95 % of
// trials.
#include "solver/verification.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "guided_cell.h"
#include "solver/refine.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

TEST(Chi2SurvivalDof6, MatchesKnownQuantiles) {
  // Quantiles of χ² with 6 degrees of freedom (tables): P(χ² > 16.8119) = 0.01, > 12.5916 = 0.05.
  EXPECT_NEAR(Chi2SurvivalDof6(16.8119), 0.01, 1e-5);
  EXPECT_NEAR(Chi2SurvivalDof6(12.5916), 0.05, 1e-5);
  EXPECT_NEAR(Chi2SurvivalDof6(5.348120627), 0.5, 1e-9);  // the median
  EXPECT_DOUBLE_EQ(Chi2SurvivalDof6(0.0), 1.0);
}

class VerificationTest : public ::testing::TestWithParam<Configuration> {};

TEST_P(VerificationTest, PredictionInvertsRobotForCamera) {
  GuidedCell cell = MakeGuidedCell(GetParam(), 7);
  const Pose G = cell.RandomViewRobot();
  const Pose C = PredictCamera(cell.configuration, cell.X, cell.Y, G);
  EXPECT_TRUE(PosesNear(RobotForCamera(cell.configuration, cell.X, cell.Y, C), G, 1e-12, 1e-12));
  // The closure of the configuration's equation.
  const Pose lhs = cell.configuration == Configuration::kEyeInHand ? Pose(G * cell.X * C)
                                                                   : Pose(G.inverse() * cell.X * C);
  EXPECT_TRUE(PosesNear(lhs, cell.Y, 1e-12, 1e-12));
}

// A calibration of `stops` random stops, and its model for verifications.
struct Calibrated {
  Pose X, Y;
  Matrix12d covariance;
  double scale2 = 1.0;
};

Calibrated CalibrateCell(GuidedCell& cell, int stops) {
  std::vector<PosePair> pairs;
  for (int k = 0; k < stops; ++k) pairs.push_back(cell.Measure(cell.RandomViewRobot(), k));
  const Result<Refinement> refined = Refine(pairs, cell.configuration, cell.X, cell.Y);
  EXPECT_TRUE(refined.ok());
  Calibrated out{refined->X, refined->Y, Matrix12d::Identity(), 1.0};
  const Information info = StopsInformation(pairs, cell.configuration, out.X, out.Y, cell.noise);
  out.scale2 = info.noise_scale2;
  const std::optional<Matrix12d> covariance = CovarianceOf(info.matrix, out.scale2);
  EXPECT_TRUE(covariance.has_value());
  if (covariance) out.covariance = *covariance;
  return out;
}

bool Drifted(const Calibrated& c, GuidedCell& cell) {
  const PosePair pair = cell.Measure(cell.RandomViewRobot(), 0);
  return VerifyPair(cell.configuration, c.X, c.Y, c.covariance, cell.noise, c.scale2,
                    pair.T_base_flange, pair.T_cam_target, 0.01)
      .drifted;
}

TEST_P(VerificationTest, UnbumpedCameraRarelyDrifts) {
  int drifted = 0, total = 0;
  for (int trial = 0; trial < 20; ++trial) {
    GuidedCell cell = MakeGuidedCell(GetParam(), 100 + trial);
    const Calibrated c = CalibrateCell(cell, 20);
    for (int k = 0; k < 50; ++k, ++total) drifted += Drifted(c, cell) ? 1 : 0;
  }
  const double rate = static_cast<double>(drifted) / total;
  std::printf("unbumped camera: %d drifted verdicts of %d verifications\n", drifted, total);
  // The test level is 1 %; the solve's own uncertainty is propagated, so the rate stays near it.
  EXPECT_LE(rate, 0.02) << drifted << " of " << total;
  EXPECT_GT(rate, 0.0) << "a χ² test at 1 % over 1000 good pairs should flag some";
}

TEST_P(VerificationTest, BumpedCameraDriftsWithinThreeVerifications) {
  int caught = 0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    GuidedCell cell = MakeGuidedCell(GetParam(), 500 + trial);
    const Calibrated c = CalibrateCell(cell, 20);
    // The camera moves on its mount: 0.5° about a random axis and 3 mm in a random direction.
    const Pose bump =
        MakePose(RotationFromRotationVector(RandomUnitVector(cell.rng) * DegToRad(0.5)),
                 RandomUnitVector(cell.rng) * 3e-3);
    cell.X = cell.X * bump;
    // Drift state: one drifted verdict suspects, a second in a row confirms; consistent resets.
    bool suspected = false, drifted = false;
    for (int k = 0; k < 3 && !drifted; ++k) {
      const bool verdict = Drifted(c, cell);
      drifted = verdict && suspected;
      suspected = verdict;
    }
    caught += drifted ? 1 : 0;
  }
  std::printf("bumped camera: drifted within 3 verifications in %d of %d trials\n", caught, trials);
  EXPECT_GE(caught, 0.95 * trials) << caught << " of " << trials;
}

INSTANTIATE_TEST_SUITE_P(Configurations, VerificationTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         ConfigurationName());

}  // namespace
}  // namespace handeye::testing
