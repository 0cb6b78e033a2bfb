// The informative motion selection beyond kAllPairsMaxStops stops (issue 18): O(N) motions,
// deterministic, every stop in some motion (its accuracy against all pairs, a Monte Carlo test, is
// motion_selection_accuracy_test).
#include "solver/motion_selection.h"

#include <gtest/gtest.h>

#include <set>

#include "solver/calibrate.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

SimulatedRun CellRun(Configuration configuration, int stops, unsigned seed) {
  Rng rng(seed);
  return SimulateRun(RealisticCellScenario(configuration, stops), rng);
}

class Selection : public ::testing::TestWithParam<Configuration> {};

TEST_P(Selection, AtMostKPartnersPerStopAndEveryStopInAMotion) {
  for (int stops : {61, 200, 1000}) {
    const SimulatedRun run = CellRun(GetParam(), stops, 3);
    const std::vector<StopPair> selected = SelectInformativePairs(run.pairs, GetParam(), 5.0);
    EXPECT_LE(selected.size(), static_cast<std::size_t>(kPartnersPerStop * stops)) << stops;
    EXPECT_GE(selected.size(), static_cast<std::size_t>(kPartnersPerStop * stops / 2)) << stops;
    std::set<int> covered;
    for (std::size_t k = 0; k < selected.size(); ++k) {
      ASSERT_LT(selected[k].i, selected[k].j);
      ASSERT_LT(selected[k].j, stops);
      if (k > 0) {
        ASSERT_LT(selected[k - 1], selected[k]) << "sorted and distinct";
      }
      covered.insert(selected[k].i);
      covered.insert(selected[k].j);
    }
    EXPECT_EQ(covered.size(), static_cast<std::size_t>(stops)) << stops;
  }
}

TEST_P(Selection, IsDeterministic) {
  const SimulatedRun run = CellRun(GetParam(), 500, 4);
  const std::vector<PosePair> copy = run.pairs;
  EXPECT_EQ(SelectInformativePairs(run.pairs, GetParam(), 5.0),
            SelectInformativePairs(copy, GetParam(), 5.0));
  CalibrationOptions options;
  options.configuration = GetParam();
  options.refine = false;
  const Result<Calibration> first = Calibrate(run.pairs, options);
  const Result<Calibration> second = Calibrate(copy, options);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first->motion_count, second->motion_count);
  EXPECT_TRUE(first->estimate.X.isApprox(second->estimate.X, 0.0));
}

// Every selected motion rotates at least the usability threshold on both sides.
TEST_P(Selection, ChoosesOnlyUsableMotions) {
  const SimulatedRun run = CellRun(GetParam(), 300, 5);
  const std::vector<StopPair> selected = SelectInformativePairs(run.pairs, GetParam(), 5.0);
  const std::vector<Motion> motions = FormMotions(run.pairs, GetParam(), selected);
  EXPECT_EQ(UsableMotions(motions, {}).size(), motions.size());
}

// Calibrate forms all pairs up to kAllPairsMaxStops stops, then at most kPartnersPerStop per stop
// (the CLI and the daemon both call it), and says so in no warning: it is the default, not a
// fallback.
TEST_P(Selection, CalibrateUsesAllPairsUpToTheThresholdThenLinearlyMany) {
  for (int stops :
       {static_cast<int>(kAllPairsMaxStops), static_cast<int>(kAllPairsMaxStops) + 1, 400}) {
    const SimulatedRun run = CellRun(GetParam(), stops, 6);
    CalibrationOptions options;
    options.configuration = GetParam();
    options.refine = false;
    const Result<Calibration> calibration = Calibrate(run.pairs, options);
    ASSERT_TRUE(calibration.ok()) << calibration.error().ToString();
    const auto n = static_cast<std::size_t>(stops);
    if (n <= kAllPairsMaxStops) {
      EXPECT_EQ(calibration->motion_count, static_cast<int>(n * (n - 1) / 2));
    } else {
      EXPECT_LE(calibration->motion_count, kPartnersPerStop * stops);
    }
    EXPECT_EQ(calibration->residuals.per_motion.size(),
              static_cast<std::size_t>(calibration->motions_used));
    EXPECT_EQ(calibration->options.pairing, Pairing::kAll);
  }
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, Selection,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

}  // namespace
}  // namespace handeye
