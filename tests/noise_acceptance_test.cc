// The held-out acceptance check of issue 13 on the cells of NoiseModelScenarios (solver/
// simulation.h): served X against the Cramér–Rao bound of the true noise and against the best
// closed form, and the calibration of the reported σ. Labelled slow (6 x 100 trials).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "solver/calibrate.h"
#include "solver/refine.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

// The best of our closed forms; OpenCV's Tsai, Park and Daniilidis equal ours to 1e-15
// (opencv_crosscheck_test), bench/accuracy compares with all five of OpenCV's where installed.
Pose BestClosedForm(const std::vector<PosePair>& pairs, Configuration configuration,
                    const Pose& truth, bool rotation) {
  double best = 1e9;
  Pose out = Pose::Identity();
  for (Method method : {Method::kIdq, Method::kCdq, Method::kTsaiLenz, Method::kParkMartin}) {
    CalibrationOptions options;
    options.configuration = configuration;
    options.method = method;
    options.translation_norm = TranslationNorm::kL2;
    options.refine = false;
    const Result<Calibration> c = Calibrate(pairs, options);
    if (!c) continue;
    const double e = rotation ? testing::RotationError(c->estimate.X, truth)
                              : testing::TranslationError(c->estimate.X, truth);
    if (e < best) {
      best = e;
      out = c->estimate.X;
    }
  }
  return out;
}

// Held-out seeds (bench/accuracy uses 130000 + trial). 100 trials: the RMS ratios still carry about
// ±4 % sampling noise (the oracle with the true σ's fixed is printed beside them for that reason).
class NoiseScenario : public ::testing::TestWithParam<int> {};

TEST_P(NoiseScenario, ServedXIsAtTheBoundAndItsSigmaIsHonest) {
  const NamedScenario scenario = NoiseModelScenarios()[static_cast<std::size_t>(GetParam())];
  const NoiseModel truth = ScenarioNoise(scenario.run);
  const Configuration configuration = scenario.run.configuration;
  testing::Rms served_rot, served_trans, crb_rot, crb_trans, z_rot, z_trans, oracle_rot,
      oracle_trans;
  // Per trial the best closed form in each (an optimistic stand-in for "the best method").
  testing::Rms closed_rot, closed_trans;
  constexpr int kTrials = 100;
  for (int trial = 0; trial < kTrials; ++trial) {
    Rng rng(250000 + static_cast<unsigned>(trial));
    const SimulatedRun run = SimulateRun(scenario.run, rng);
    const PoseUncertainty crb = CramerRaoBound(run.pairs, configuration, run.X, run.Y, truth);
    crb_rot.Add(std::pow(crb.rotation_total_rad(), 2));
    crb_trans.Add(std::pow(crb.translation_total_m(), 2));
    CalibrationOptions options;
    options.configuration = configuration;
    const Result<Calibration> c = Calibrate(run.pairs, options);
    ASSERT_TRUE(c.ok()) << c.error().ToString();
    ASSERT_TRUE(c->refinement && c->refinement->uncertainty);
    EXPECT_TRUE(c->refinement->noise.estimated);
    const PoseUncertainty& u = *c->refinement->uncertainty;
    const double er = testing::RotationError(c->estimate.X, run.X);
    const double et = testing::TranslationError(c->estimate.X, run.X);
    served_rot.Add(er * er);
    served_trans.Add(et * et);
    z_rot.Add(er * er / std::pow(u.rotation_total_rad(), 2));
    z_trans.Add(et * et / std::pow(u.translation_total_m(), 2));
    options.refinement.noise = truth;  // the oracle, for the report only
    options.refinement.noise_fixed.fill(true);
    const Result<Calibration> oracle = Calibrate(run.pairs, options);
    ASSERT_TRUE(oracle.ok());
    oracle_rot.Add(std::pow(testing::RotationError(oracle->estimate.X, run.X), 2));
    oracle_trans.Add(std::pow(testing::TranslationError(oracle->estimate.X, run.X), 2));
    closed_rot.Add(std::pow(
        testing::RotationError(BestClosedForm(run.pairs, configuration, run.X, true), run.X), 2));
    closed_trans.Add(std::pow(
        testing::TranslationError(BestClosedForm(run.pairs, configuration, run.X, false), run.X),
        2));
  }
  const double rot_ratio = served_rot.Value() / crb_rot.Value();
  const double trans_ratio = served_trans.Value() / crb_trans.Value();
  std::printf(
      "  %s: served / bound %.3f / %.3f (true σ's fixed: %.3f / %.3f), / best closed form %.3f / "
      "%.3f, RMS error/σ %.3f / %.3f\n",
      scenario.name.c_str(), rot_ratio, trans_ratio, oracle_rot.Value() / crb_rot.Value(),
      oracle_trans.Value() / crb_trans.Value(), served_rot.Value() / closed_rot.Value(),
      served_trans.Value() / closed_trans.Value(), z_rot.Value(), z_trans.Value());
  EXPECT_LE(rot_ratio, 1.15);
  EXPECT_LE(trans_ratio, 1.15);
  EXPECT_LE(served_rot.Value(), 1.10 * closed_rot.Value());
  EXPECT_LE(served_trans.Value(), 1.10 * closed_trans.Value());
  EXPECT_GE(z_rot.Value(), 0.8);
  EXPECT_LE(z_rot.Value(), 1.25);
  EXPECT_GE(z_trans.Value(), 0.8);
  EXPECT_LE(z_trans.Value(), 1.25);
}

struct ScenarioLabel {
  std::string operator()(const ::testing::TestParamInfo<int>& param) const {
    static const char* const kLabels[] = {"Realistic",  "TranslationNoisy", "RotationNoisy",
                                          "NoisyRobot", "DepthNoise",       "EyeToHand"};
    return kLabels[param.param];
  }
};

INSTANTIATE_TEST_SUITE_P(Issue13, NoiseScenario, ::testing::Range(0, 6), ScenarioLabel());

}  // namespace
}  // namespace handeye
