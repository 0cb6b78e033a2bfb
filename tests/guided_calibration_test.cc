// The guided calibration acceptance check, smaller (issue 15): a simulated cell (both
// configurations; camera 0.1° / 0.5 mm, robot 0.02° / 0.2 mm) driven only by the first suggestion
// from 3 random starting stops (a) never leaves the view settings, (b) reaches the target
// (0.05° / 0.5 mm, the refinement's reported 1σ totals) in at most 0.7× the median number of stops
// random plans within the same view settings need, and (c) has its true X error within 2× the
// target in at least 90 % of runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "guided_cell.h"
#include "solver/calibrate.h"
#include "solver/suggest.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

const UncertaintyTotals kTarget{DegToRad(0.05), 0.5e-3};
constexpr int kMaxStops = 120;

struct RunOutcome {
  int stops = 0;  // when the target was reached (kMaxStops + 1: never)
  double rotation_error_rad = 0.0, translation_error_m = 0.0;
  bool left_view = false;
};

// Refines on `pairs` from the previous estimate (closed form the first time); true when the
// reported 1σ totals are within the target.
bool Reached(const GuidedCell& cell, const std::vector<PosePair>& pairs, Pose* X, Pose* Y,
             bool* started) {
  if (!*started) {
    CalibrationOptions options;
    options.configuration = cell.configuration;
    options.translation_norm = TranslationNorm::kL2;
    const Result<Calibration> c = Calibrate(pairs, options);
    if (!c) return false;
    *X = c->estimate.X;
    *Y = c->Y;
    *started = true;
  }
  const Result<Refinement> r = Refine(pairs, cell.configuration, *X, *Y);
  if (!r || !r->uncertainty) return false;
  *X = r->X;
  *Y = r->Y;
  const UncertaintyTotals reported{r->uncertainty->rotation_total_rad(),
                                   r->uncertainty->translation_total_m()};
  return GuidanceObjective(reported, kTarget) <= 1.0;
}

RunOutcome Drive(Configuration configuration, std::uint64_t seed, bool guided) {
  GuidedCell cell = MakeGuidedCell(configuration, seed);
  std::vector<PosePair> pairs;
  for (int k = 0; k < 3; ++k) pairs.push_back(cell.Measure(cell.RandomViewRobot(), k));
  RunOutcome out;
  Pose X, Y;
  bool started = false;
  std::mt19937_64 rng(seed * 7 + 1);
  while (!Reached(cell, pairs, &X, &Y, &started) && static_cast<int>(pairs.size()) <= kMaxStops) {
    Pose next = cell.RandomViewRobot();
    if (guided && started) {
      SuggestProblem problem;
      problem.configuration = configuration;
      problem.X = X;
      problem.Y = Y;
      const Information info = StopsInformation(pairs, configuration, X, Y, problem.noise);
      problem.information = info.matrix;
      problem.noise_scale2 = info.noise_scale2;
      problem.target = kTarget;
      std::vector<Pose> cameras;
      for (const PosePair& p : pairs) cameras.push_back(p.T_cam_target);
      const std::vector<Pose> candidates =
          ViewCandidates(problem, cameras, cell.view, std::nullopt, 600, rng);
      const std::vector<Suggestion> best = RankCandidates(problem, candidates, 1);
      if (!best.empty()) {
        next = best.front().robot;
        // (a): where the robot really is, the camera must see the target.
        const Pose C = PredictCamera(configuration, cell.X, cell.Y, next);
        const DistanceRange distance = ResolveDistance(cell.view, cameras);
        out.left_view = out.left_view || !InView(C, cell.view, distance, 0.0);
      }
    }
    pairs.push_back(cell.Measure(next, static_cast<int>(pairs.size())));
  }
  out.stops = static_cast<int>(pairs.size());
  out.rotation_error_rad = RotationError(X, cell.X);
  out.translation_error_m = TranslationError(X, cell.X);
  return out;
}

double Median(std::vector<int> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

class GuidedCalibrationTest : public ::testing::TestWithParam<Configuration> {};

TEST_P(GuidedCalibrationTest, FirstSuggestionReachesTheTargetSoonerThanRandomPlans) {
  constexpr int kRuns = 6;
  std::vector<int> guided_stops, random_stops;
  int within = 0;
  for (int run = 0; run < kRuns; ++run) {
    const RunOutcome guided = Drive(GetParam(), 1000 + run, true);
    const RunOutcome random = Drive(GetParam(), 1000 + run, false);
    EXPECT_FALSE(guided.left_view) << "run " << run;
    EXPECT_LE(guided.stops, kMaxStops) << "run " << run << " never reached the target";
    guided_stops.push_back(guided.stops);
    random_stops.push_back(random.stops);
    within += guided.rotation_error_rad <= 2 * kTarget.rotation_rad &&
                      guided.translation_error_m <= 2 * kTarget.translation_m
                  ? 1
                  : 0;
  }
  const double guided_median = Median(guided_stops), random_median = Median(random_stops);
  std::printf(
      "%s: median stops to the target guided %.1f, random %.1f (ratio %.2f); X within 2x "
      "target in %d of %d runs\n",
      ConfigurationLabel(GetParam()), guided_median, random_median, guided_median / random_median,
      within, kRuns);
  EXPECT_LE(guided_median, 0.7 * random_median);
  EXPECT_GE(within, 0.9 * kRuns);
}

INSTANTIATE_TEST_SUITE_P(Configurations, GuidedCalibrationTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         ConfigurationName());

}  // namespace
}  // namespace handeye::testing
