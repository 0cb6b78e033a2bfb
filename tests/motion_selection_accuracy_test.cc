// The informative motion selection (issue 18) loses no accuracy against all pairs of stops on the
// realistic cell, in both configurations: a Monte Carlo test (labelled slow; the selection's
// unit tests are motion_selection_test).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>

#include "solver/calibrate.h"
#include "solver/motion_selection.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

SimulatedRun CellRun(Configuration configuration, int stops, unsigned seed) {
  Rng rng(seed);
  return SimulateRun(RealisticCellScenario(configuration, stops), rng);
}

// Errors against the truth at 200 stops over several runs: the selected motions (about 2,400)
// against all 19,900 pairs, for the closed form (IDQ with the L2 translation, Park–Martin) and the
// served refined solve.
struct ErrorRms {
  testing::Rms rotation_rad, translation_m;
  void Add(const Pose& X, const Pose& truth) {
    rotation_rad.Add(std::pow(testing::RotationError(X, truth), 2));
    translation_m.Add(std::pow(testing::TranslationError(X, truth), 2));
  }
};

struct AccuracyCase {
  Method method;
  bool refine;
};

std::string AccuracyCaseName(
    const ::testing::TestParamInfo<std::tuple<Configuration, AccuracyCase>>& info) {
  const Configuration configuration = std::get<0>(info.param);
  const AccuracyCase c = std::get<1>(info.param);
  return std::string(testing::ConfigurationLabel(configuration)) + MethodName(c.method) +
         (c.refine ? "Refined" : "ClosedForm");
}

class SelectionAccuracy : public ::testing::TestWithParam<std::tuple<Configuration, AccuracyCase>> {
};

TEST_P(SelectionAccuracy, NoWorseThanAllPairs) {
  const auto [configuration, method_case] = GetParam();
  constexpr int kRuns = 6;
  constexpr int kStops = 200;
  ErrorRms selected, all_pairs;
  for (int run_index = 0; run_index < kRuns; ++run_index) {
    const SimulatedRun run = CellRun(configuration, kStops, 40 + static_cast<unsigned>(run_index));
    CalibrationOptions options;
    options.configuration = configuration;
    options.method = method_case.method;
    options.translation_norm = TranslationNorm::kL2;
    options.refine = method_case.refine;
    const Result<Calibration> with_selection = Calibrate(run.pairs, options);
    options.all_pairs_max_stops = kStops;
    const Result<Calibration> with_all_pairs = Calibrate(run.pairs, options);
    ASSERT_TRUE(with_selection.ok() && with_all_pairs.ok());
    ASSERT_EQ(with_all_pairs->motion_count, kStops * (kStops - 1) / 2);
    ASSERT_LE(with_selection->motion_count, kPartnersPerStop * kStops);
    selected.Add(with_selection->estimate.X, run.X);
    all_pairs.Add(with_all_pairs->estimate.X, run.X);
  }
  const double rotation_ratio = selected.rotation_rad.Value() / all_pairs.rotation_rad.Value();
  const double translation_ratio = selected.translation_m.Value() / all_pairs.translation_m.Value();
  std::printf(
      "figure: %s %s%s, %d stops: selected/all-pairs RMS error rotation %.3f, "
      "translation %.3f (all pairs %.4f° / %.3f mm)\n",
      testing::ConfigurationLabel(configuration), MethodName(method_case.method),
      method_case.refine ? " refined" : "", kStops, rotation_ratio, translation_ratio,
      RadToDeg(all_pairs.rotation_rad.Value()), all_pairs.translation_m.Value() * 1e3);
  // Tolerances. The served (refined) X works on the absolute poses and converges to the same
  // optimum from either start: measured 1.000, held to 2 %. The closed forms on the selected
  // motions measured 0.93-1.14 here and 0.94-1.11 over 16 runs of the same cell; with 6 runs a
  // ratio of RMS errors scatters by about ±10 %, so 1.25 (a closed form's error falls like 1/√N:
  // 1.25x is all pairs of 130 rather than 200 stops) fails a real loss, not the scatter.
  const double tolerance = method_case.refine ? 1.02 : 1.25;
  EXPECT_LE(rotation_ratio, tolerance);
  EXPECT_LE(translation_ratio, tolerance);
}

INSTANTIATE_TEST_SUITE_P(
    BothConfigurations, SelectionAccuracy,
    ::testing::Combine(::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                       ::testing::Values(AccuracyCase{Method::kIdq, false},
                                         AccuracyCase{Method::kParkMartin, false},
                                         AccuracyCase{Method::kIdq, true})),
    AccuracyCaseName);

}  // namespace
}  // namespace handeye
