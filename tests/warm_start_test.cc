// Warm-started refinement (solver/refine.h WarmStart, issue 18 items 3 and 5): a solve started
// from the previous solve's X, Y and noise model reaches the cold solve's optimum in fewer
// iterations, and a warm start from a camera that has moved since falls back to the closed form.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "api/calibration_json.h"
#include "solver/calibrate.h"
#include "solver/refine.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// A session that has just received its last stop: the previous solve saw all but that one.
struct Feed {
  SimulatedRun run;
  std::vector<PosePair> previous;  // every stop but the last
};

Feed SimulatedFeed(Configuration configuration, int stops, unsigned seed) {
  Rng rng(seed);
  Feed feed{SimulateRun(RealisticCellScenario(configuration, stops), rng), {}};
  feed.previous.assign(feed.run.pairs.begin(), feed.run.pairs.end() - 1);
  return feed;
}

Result<Calibration> Solve(std::span<const PosePair> pairs, Configuration configuration,
                          const std::optional<WarmStart>& warm = std::nullopt) {
  CalibrationOptions options;
  options.configuration = configuration;
  options.refinement.warm_start = warm;
  return Calibrate(pairs, options);
}

WarmStart WarmStartOf(const Calibration& solved) {
  return {solved.estimate.X, solved.Y, solved.refinement->noise.free_model};
}

// X's difference in the error coordinates of refine.h, divided by the cold solve's σ per axis.
Vector6d DifferenceInSigmas(const Refinement& warm, const Refinement& cold) {
  Vector6d d;
  d.head<3>() = RotationVectorFromRotation(warm.X.linear() * cold.X.linear().transpose());
  d.tail<3>() = warm.X.translation() - cold.X.translation();
  Vector6d sigma;
  sigma << cold.uncertainty->rotation_std_rad(), cold.uncertainty->translation_std_m();
  return d.cwiseQuotient(sigma).cwiseAbs();
}

class WarmStartConfig : public ::testing::TestWithParam<Configuration> {};

// Warm and cold solves stop at the same optimum up to the tolerances that end them: the final
// least squares at a relative cost change of 1e-12, the variance components once no σ moves by
// more than noise_tolerance (1 %) between two linearisations. A 1 % change of the weights moves X
// by at most about 1 % of its σ, hence 0.01 σ per axis (measured: below 4e-5 σ). Serving the
// previous solve's X instead would miss by the last stop's influence, 0.06-0.19 σ at 40 stops.
TEST_P(WarmStartConfig, ReachesTheColdOptimumInFewerIterations) {
  const Configuration configuration = GetParam();
  for (unsigned seed : {31u, 32u, 33u}) {
    const Feed feed = SimulatedFeed(configuration, 40, seed);
    const Result<Calibration> previous = Solve(feed.previous, configuration);
    ASSERT_TRUE(previous.ok() && previous->refinement) << previous.error().ToString();
    const Result<Calibration> cold = Solve(feed.run.pairs, configuration);
    const Result<Calibration> warm = Solve(feed.run.pairs, configuration, WarmStartOf(*previous));
    ASSERT_TRUE(cold.ok() && cold->refinement && warm.ok() && warm->refinement);
    const Refinement& c = *cold->refinement;
    const Refinement& w = *warm->refinement;
    EXPECT_FALSE(c.warm_started);
    EXPECT_TRUE(w.warm_started);
    const Vector6d off = DifferenceInSigmas(w, c);
    EXPECT_LT(off.maxCoeff(), 0.01) << "seed " << seed << ": " << off.transpose();
    // The previous solve's X is not the answer: the last stop moved it by more than the tolerance.
    Refinement previous_fit = *previous->refinement;
    EXPECT_GT(DifferenceInSigmas(previous_fit, c).maxCoeff(), 0.01) << "seed " << seed;
    std::printf("  seed %u: the previous X is %.3f sigma off\n", seed,
                DifferenceInSigmas(previous_fit, c).maxCoeff());
    EXPECT_EQ(w.outlier_count, c.outlier_count);
    std::printf("  seed %u: iterations cold %d + %d noise steps, warm %d + %d; |dX| %.1e sigma\n",
                seed, c.iterations, c.noise.iterations, w.iterations, w.noise.iterations,
                off.maxCoeff());
    // Every Ceres solve of the refinement's stages takes at least two iterations (the start and a
    // step that confirms it), so the closed form, already near the optimum, leaves the warm start
    // little to save there; the σ steps are where a good start pays.
    EXPECT_LE(w.iterations, c.iterations) << "seed " << seed;
    EXPECT_LT(w.iterations + w.noise.iterations, c.iterations + c.noise.iterations)
        << "seed " << seed;
  }
}

// The camera was remounted after the previous solve (30° and 10 cm away): its X must not hold the
// solve. The closed form fits the current pairs better, so the refinement starts there and its
// answer is the cold one exactly.
TEST_P(WarmStartConfig, AMovedCameraFallsBackToTheClosedForm) {
  const Configuration configuration = GetParam();
  const Feed feed = SimulatedFeed(configuration, 40, 41);
  const Result<Calibration> cold = Solve(feed.run.pairs, configuration);
  ASSERT_TRUE(cold.ok() && cold->refinement);
  const Pose moved =
      cold->estimate.X *
      MakePose(Eigen::AngleAxisd(DegToRad(30.0), Eigen::Vector3d(1, 1, 0).normalized())
                   .toRotationMatrix(),
               Eigen::Vector3d(0.1, 0.0, -0.05));
  const Pose moved_Y = MeanConstantTransform(feed.run.pairs, moved, configuration);
  const Result<Calibration> warm = Solve(feed.run.pairs, configuration,
                                         WarmStart{moved, moved_Y, cold->refinement->noise.model});
  ASSERT_TRUE(warm.ok() && warm->refinement);
  EXPECT_FALSE(warm->refinement->warm_started);
  EXPECT_TRUE(warm->estimate.X.isApprox(cold->estimate.X, 0.0));
  EXPECT_EQ(warm->refinement->outlier_count, 0);
}

INSTANTIATE_TEST_SUITE_P(Both, WarmStartConfig,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

// The user's fixed σ are never replaced by the warm start's estimate.
TEST(WarmStart, FixedNoiseComponentsKeepTheUsersValue) {
  const Feed feed = SimulatedFeed(Configuration::kEyeInHand, 40, 51);
  const Result<Calibration> previous = Solve(feed.previous, Configuration::kEyeInHand);
  ASSERT_TRUE(previous.ok() && previous->refinement);
  CalibrationOptions options;
  options.refinement.noise_fixed[static_cast<std::size_t>(NoiseComponent::kRobotRotation)] = true;
  WarmStart warm = WarmStartOf(*previous);
  warm.noise->robot_rotation_deg = 1.0;  // far from the user's 0.02°
  options.refinement.warm_start = warm;
  const Result<Calibration> solved = Calibrate(feed.run.pairs, options);
  ASSERT_TRUE(solved.ok() && solved->refinement);
  EXPECT_TRUE(solved->refinement->warm_started);
  EXPECT_EQ(solved->refinement->noise.model.robot_rotation_deg,
            options.refinement.noise.robot_rotation_deg);
}

// The document says whether the refinement began at a warm start.
TEST(WarmStart, DocumentDiagnosticsSayWhetherTheSolveWasWarmStarted) {
  const Feed feed = SimulatedFeed(Configuration::kEyeToHand, 20, 61);
  const Result<Calibration> previous = Solve(feed.previous, Configuration::kEyeToHand);
  ASSERT_TRUE(previous.ok() && previous->refinement);
  const Result<Calibration> cold = Solve(feed.run.pairs, Configuration::kEyeToHand);
  const Result<Calibration> warm =
      Solve(feed.run.pairs, Configuration::kEyeToHand, WarmStartOf(*previous));
  ASSERT_TRUE(cold.ok() && warm.ok());
  EXPECT_EQ(CalibrationToJson(*cold, LengthUnit::kMetre)["diagnostics"]["warm_start"], false);
  EXPECT_EQ(CalibrationToJson(*warm, LengthUnit::kMetre)["diagnostics"]["warm_start"], true);
}

}  // namespace
}  // namespace handeye
