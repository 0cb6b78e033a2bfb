// Maximum-likelihood refinement (solver/refine.h, issue 5): accuracy against IDQ and against the
// Cramér–Rao bound, outlier flags, calibration of the reported uncertainty, the UR5e set, timing.
#include "solver/refine.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "api/calibration_json.h"
#include "real_data.h"
#include "solver/calibrate.h"
#include "solver/idq.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

// Error coordinates of refine.h: ω with R_est = Exp(ω) R_true, and t_est - t_true.
Vector6d ErrorCoordinates(const Pose& estimate, const Pose& truth) {
  Vector6d e;
  e.head<3>() = RotationVectorFromRotation(estimate.linear() * truth.linear().transpose());
  e.tail<3>() = estimate.translation() - truth.translation();
  return e;
}

RunScenario Realistic(Configuration configuration, int stops = 15) {
  return RealisticCellScenario(configuration, stops);
}

NoiseModel NoiseOf(const RunScenario& s) { return ScenarioNoise(s); }

// IDQ (closed form) on all pairs, with Ŷ.
struct ClosedForm {
  Pose X, Y;
};
ClosedForm Idq(const std::vector<PosePair>& pairs, Configuration configuration,
               TranslationNorm norm = TranslationNorm::kLinf) {
  const Result<HandEyeEstimate> e =
      SolveIdq(FormMotions(pairs, configuration, Pairing::kAll), norm);
  EXPECT_TRUE(e.ok());
  const Pose X = e.ok() ? e->X : Pose::Identity();
  return {X, MeanConstantTransform(pairs, X, configuration)};
}

// Corrupts the camera pose of `count` stops (evenly spread) by a 5° rotation and a 20 mm
// translation in random directions; returns their positions.
std::vector<int> Corrupt(std::vector<PosePair>& pairs, int count, Rng& rng) {
  std::vector<int> bad;
  const int n = static_cast<int>(pairs.size());
  for (int k = 0; k < count; ++k) {
    const int at = (k * n) / count + 1 < n ? (k * n) / count + 1 : n - 1;
    const Pose offset =
        MakePose(Eigen::AngleAxisd(DegToRad(5.0), RandomUnitVector(rng)).toRotationMatrix(),
                 0.020 * RandomUnitVector(rng));
    pairs[static_cast<std::size_t>(at)].T_cam_target =
        pairs[static_cast<std::size_t>(at)].T_cam_target * offset;
    bad.push_back(at);
  }
  return bad;
}

struct TrialStats {
  double sum_rot2 = 0, sum_trans2 = 0;  // squared errors (rad², m²)
  double sum_crb_rot2 = 0, sum_crb_trans2 = 0;
  int n = 0;
  void Add(const Vector6d& e) {
    sum_rot2 += e.head<3>().squaredNorm();
    sum_trans2 += e.tail<3>().squaredNorm();
    ++n;
  }
  double RmsRotDeg() const { return RadToDeg(std::sqrt(sum_rot2 / n)); }
  double RmsTransMm() const { return 1e3 * std::sqrt(sum_trans2 / n); }
  double CrbRotDeg() const { return RadToDeg(std::sqrt(sum_crb_rot2 / n)); }
  double CrbTransMm() const { return 1e3 * std::sqrt(sum_crb_trans2 / n); }
};

class RefineConfig : public ::testing::TestWithParam<Configuration> {};

TEST_P(RefineConfig, RefinedErrorIsBelowIdqOnNoisyData) {
  TrialStats idq, refined;
  for (int trial = 0; trial < 30; ++trial) {
    Rng rng(7000 + static_cast<unsigned>(trial));
    const RunScenario scenario = Realistic(GetParam());
    const SimulatedRun run = SimulateRun(scenario, rng);
    const ClosedForm start = Idq(run.pairs, GetParam());
    RefineOptions options;
    options.noise = NoiseOf(scenario);
    const Result<Refinement> r = Refine(run.pairs, GetParam(), start.X, start.Y, options);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    idq.Add(ErrorCoordinates(start.X, run.X));
    refined.Add(ErrorCoordinates(r->X, run.X));
    EXPECT_LT(testing::TranslationError(r->Y, run.Y), 0.01);
  }
  std::printf("  IDQ-Linf %.4f deg %.3f mm, refined %.4f deg %.3f mm (RMS, 30 trials)\n",
              idq.RmsRotDeg(), idq.RmsTransMm(), refined.RmsRotDeg(), refined.RmsTransMm());
  EXPECT_LT(refined.RmsRotDeg(), idq.RmsRotDeg());
  EXPECT_LT(refined.RmsTransMm(), idq.RmsTransMm());
}

TEST_P(RefineConfig, NoiseFreeDataGiveTheExactX) {
  Rng rng(11);
  RunScenario scenario;
  scenario.configuration = GetParam();
  const SimulatedRun run = SimulateRun(scenario, rng);
  // Start away from the truth: 1° and 5 mm off.
  const Pose X0 = run.X * MakePose(RotationFromRotationVector(Eigen::Vector3d(0.01, -0.01, 0.005)),
                                   Eigen::Vector3d(0.005, 0, -0.003));
  const Pose Y0 = MeanConstantTransform(run.pairs, X0, GetParam());
  for (RefineForm form : {RefineForm::kErrorsInVariables, RefineForm::kWeightedPoses}) {
    RefineOptions options;
    options.form = form;
    const Result<Refinement> r = Refine(run.pairs, GetParam(), X0, Y0, options);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    EXPECT_TRUE(testing::PosesNear(r->X, run.X, 1e-9, 1e-9));
    EXPECT_TRUE(testing::PosesNear(r->Y, run.Y, 1e-9, 1e-9));
    EXPECT_EQ(r->outlier_count, 0);
  }
}

// The realistic cell of issue 5, 100 seeded trials: RMS error of the refined X over the Cramér–Rao
// bound (the RMS of the per-trial bounds), both forms of the likelihood.
TEST_P(RefineConfig, RealisticCellReachesTheCramerRaoBound) {
  for (RefineForm form : {RefineForm::kErrorsInVariables, RefineForm::kWeightedPoses}) {
    TrialStats stats;
    for (int trial = 0; trial < 100; ++trial) {
      Rng rng(1000 + static_cast<unsigned>(trial));
      const RunScenario scenario = Realistic(GetParam());
      const SimulatedRun run = SimulateRun(scenario, rng);
      const ClosedForm start = Idq(run.pairs, GetParam());
      RefineOptions options;
      options.form = form;
      options.noise = NoiseOf(scenario);
      options.compute_covariance = false;
      const Result<Refinement> r = Refine(run.pairs, GetParam(), start.X, start.Y, options);
      ASSERT_TRUE(r.ok()) << r.error().ToString();
      stats.Add(ErrorCoordinates(r->X, run.X));
      const PoseUncertainty crb =
          CramerRaoBound(run.pairs, GetParam(), run.X, run.Y, options.noise);
      stats.sum_crb_rot2 += crb.rotation_total_rad() * crb.rotation_total_rad();
      stats.sum_crb_trans2 += crb.translation_total_m() * crb.translation_total_m();
    }
    const double rot_ratio = stats.RmsRotDeg() / stats.CrbRotDeg();
    const double trans_ratio = stats.RmsTransMm() / stats.CrbTransMm();
    std::printf("  %s: refined %.4f deg %.3f mm, CRB %.4f deg %.3f mm, ratio %.3f / %.3f\n",
                form == RefineForm::kErrorsInVariables ? "errors-in-variables" : "weighted poses",
                stats.RmsRotDeg(), stats.RmsTransMm(), stats.CrbRotDeg(), stats.CrbTransMm(),
                rot_ratio, trans_ratio);
    EXPECT_LE(rot_ratio, 1.05);
    EXPECT_LE(trans_ratio, 1.05);
  }
}

// 20 % of the stops corrupted by 5° / 20 mm: flags, and the refined error against the clean bound.
TEST_P(RefineConfig, CorruptedStopsAreFlaggedAndIgnored) {
  int corrupted = 0, found = 0, good = 0, false_flags = 0;
  TrialStats stats;
  for (int trial = 0; trial < 100; ++trial) {
    Rng rng(3000 + static_cast<unsigned>(trial));
    const RunScenario scenario = Realistic(GetParam());
    SimulatedRun run = SimulateRun(scenario, rng);
    const std::vector<int> bad = Corrupt(run.pairs, 3, rng);
    const ClosedForm start = Idq(run.pairs, GetParam());
    RefineOptions options;
    options.noise = NoiseOf(scenario);
    options.compute_covariance = false;
    const Result<Refinement> r = Refine(run.pairs, GetParam(), start.X, start.Y, options);
    ASSERT_TRUE(r.ok()) << r.error().ToString();
    for (std::size_t k = 0; k < r->stops.size(); ++k) {
      const bool is_bad = std::find(bad.begin(), bad.end(), static_cast<int>(k)) != bad.end();
      if (is_bad) {
        ++corrupted;
        found += r->stops[k].outlier ? 1 : 0;
      } else {
        ++good;
        false_flags += r->stops[k].outlier ? 1 : 0;
      }
    }
    stats.Add(ErrorCoordinates(r->X, run.X));
    // The clean bound: all 15 stops good.
    const PoseUncertainty crb = CramerRaoBound(run.pairs, GetParam(), run.X, run.Y, options.noise);
    stats.sum_crb_rot2 += crb.rotation_total_rad() * crb.rotation_total_rad();
    stats.sum_crb_trans2 += crb.translation_total_m() * crb.translation_total_m();
  }
  const double found_rate = static_cast<double>(found) / corrupted;
  const double false_rate = static_cast<double>(false_flags) / good;
  const double rot_ratio = stats.RmsRotDeg() / stats.CrbRotDeg();
  const double trans_ratio = stats.RmsTransMm() / stats.CrbTransMm();
  std::printf(
      "  found %.1f %% of corrupted stops, %.2f %% false flags; error / clean CRB %.3f / %.3f\n",
      100 * found_rate, 100 * false_rate, rot_ratio, trans_ratio);
  EXPECT_GE(found_rate, 0.90);
  EXPECT_LE(false_rate, 0.05);
  EXPECT_LE(rot_ratio, 1.5);
  EXPECT_LE(trans_ratio, 1.5);
}

// Across trials, error / reported σ has an RMS near 1 per component and for the totals.
TEST_P(RefineConfig, UncertaintyIsCalibrated) {
  for (RefineForm form : {RefineForm::kErrorsInVariables, RefineForm::kWeightedPoses}) {
    double sum_z2 = 0, sum_rot2 = 0, sum_trans2 = 0;
    int components = 0, trials = 0;
    for (int trial = 0; trial < 100; ++trial) {
      Rng rng(5000 + static_cast<unsigned>(trial));
      const RunScenario scenario = Realistic(GetParam());
      const SimulatedRun run = SimulateRun(scenario, rng);
      const ClosedForm start = Idq(run.pairs, GetParam());
      RefineOptions options;
      options.form = form;  // noise left at its defaults, scale estimated from the residuals
      const Result<Refinement> r = Refine(run.pairs, GetParam(), start.X, start.Y, options);
      ASSERT_TRUE(r.ok()) << r.error().ToString();
      ASSERT_TRUE(r->uncertainty.has_value());
      const Vector6d e = ErrorCoordinates(r->X, run.X);
      const Eigen::Matrix<double, 6, 6>& cov = r->uncertainty->covariance;
      for (int k = 0; k < 6; ++k) {
        sum_z2 += e(k) * e(k) / cov(k, k);
        ++components;
      }
      sum_rot2 += e.head<3>().squaredNorm() / std::pow(r->uncertainty->rotation_total_rad(), 2);
      sum_trans2 += e.tail<3>().squaredNorm() / std::pow(r->uncertainty->translation_total_m(), 2);
      ++trials;
    }
    const double rms_z = std::sqrt(sum_z2 / components);
    const double rms_rot = std::sqrt(sum_rot2 / trials), rms_trans = std::sqrt(sum_trans2 / trials);
    std::printf("  %s: RMS of error/std per component %.3f, totals %.3f (rot) %.3f (trans)\n",
                form == RefineForm::kErrorsInVariables ? "errors-in-variables" : "weighted poses",
                rms_z, rms_rot, rms_trans);
    EXPECT_GE(rms_z, 0.8);
    EXPECT_LE(rms_z, 1.25);
    EXPECT_GE(rms_rot, 0.8);
    EXPECT_LE(rms_rot, 1.25);
    EXPECT_GE(rms_trans, 0.8);
    EXPECT_LE(rms_trans, 1.25);
  }
}

INSTANTIATE_TEST_SUITE_P(Both, RefineConfig,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

// Estimating the noise model costs a bounded multiple of the fixed-model refinement, measured in
// the same run (issue 13: at most 3x in bench/accuracy; 5x here for a loaded CI machine).
TEST(Refine, NoiseEstimationCostIsBoundedByTheFixedModel) {
  Rng rng(42);
  const RunScenario scenario = Realistic(Configuration::kEyeInHand, 30);
  const SimulatedRun run = SimulateRun(scenario, rng);
  const ClosedForm start = Idq(run.pairs, scenario.configuration);
  RefineOptions fixed;
  fixed.estimate_noise = false;
  // CPU time of this thread, not wall time: on a loaded machine a 5 ms run is preempted far more
  // often than a 2 ms one, which biased the ratio of wall times. The best of 20 interleaved runs.
  const auto cpu_ms = [] {
    timespec now{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
  };
  double best_auto = 1e9, best_fixed = 1e9;
  for (int repeat = 0; repeat < 20; ++repeat) {
    const double t0 = cpu_ms();
    const Result<Refinement> a = Refine(run.pairs, scenario.configuration, start.X, start.Y);
    const double t1 = cpu_ms();
    const Result<Refinement> f = Refine(run.pairs, scenario.configuration, start.X, start.Y, fixed);
    const double t2 = cpu_ms();
    ASSERT_TRUE(a.ok() && f.ok());
    EXPECT_TRUE(a->noise.estimated);
    EXPECT_FALSE(f->noise.estimated);
    best_auto = std::min(best_auto, t1 - t0);
    best_fixed = std::min(best_fixed, t2 - t1);
  }
  std::printf("  30 stops: refinement %.2f ms with the noise estimated, %.2f ms fixed (%.2fx)\n",
              best_auto, best_fixed, best_auto / best_fixed);
  EXPECT_LT(best_auto, 5.0 * best_fixed);
}

// ---------------------------------------------------------------- the pipeline and the document

TEST(RefinePipeline, CalibrateServesTheRefinedXAndKeepsTheClosedForm) {
  Rng rng(77);
  const RunScenario scenario = Realistic(Configuration::kEyeInHand);
  SimulatedRun run = SimulateRun(scenario, rng);
  const std::vector<int> bad = Corrupt(run.pairs, 2, rng);
  CalibrationOptions options;  // refine defaults to true
  ASSERT_TRUE(options.refine);
  const Result<Calibration> refined = Calibrate(run.pairs, options);
  ASSERT_TRUE(refined.ok()) << refined.error().ToString();
  ASSERT_TRUE(refined->refinement.has_value());
  ASSERT_EQ(refined->estimates.count("idq"), 1u);
  ASSERT_EQ(refined->estimates.count("refined"), 1u);
  EXPECT_TRUE(refined->estimate.X.isApprox(refined->estimates.at("refined").X));
  EXPECT_FALSE(refined->estimate.X.isApprox(refined->estimates.at("idq").X));
  EXPECT_TRUE(std::isfinite(refined->estimate.tau));  // the closed form's L∞ value is kept
  for (const PoseResidual& r : refined->residuals.per_pose) {
    const bool is_bad = std::find(bad.begin(), bad.end(), r.index) != bad.end();
    EXPECT_EQ(r.outlier, is_bad) << "stop " << r.index;
  }

  options.refine = false;
  const Result<Calibration> closed = Calibrate(run.pairs, options);
  ASSERT_TRUE(closed.ok());
  EXPECT_FALSE(closed->refinement.has_value());
  EXPECT_EQ(closed->estimates.count("refined"), 0u);
  EXPECT_TRUE(closed->estimate.X.isApprox(refined->estimates.at("idq").X, 0.0));
  EXPECT_LT(testing::TranslationError(refined->estimate.X, run.X),
            testing::TranslationError(closed->estimate.X, run.X));
}

TEST(RefinePipeline, DocumentCarriesBothEstimatesAndTheUncertainty) {
  Rng rng(78);
  const SimulatedRun run = SimulateRun(Realistic(Configuration::kEyeToHand), rng);
  CalibrationOptions options;
  options.configuration = Configuration::kEyeToHand;
  const Result<Calibration> c = Calibrate(run.pairs, options);
  ASSERT_TRUE(c.ok());
  const nlohmann::json doc = CalibrationToJson(*c, LengthUnit::kMillimetre);
  EXPECT_EQ(doc["refined"], true);
  EXPECT_TRUE(doc["estimates"].contains("idq"));
  EXPECT_TRUE(doc["estimates"].contains("refined"));
  const nlohmann::json& u = doc["uncertainty"];
  ASSERT_TRUE(u.is_object());
  EXPECT_EQ(u["translation"]["unit"], "mm");
  const PoseUncertainty& pu = *c->refinement->uncertainty;
  EXPECT_NEAR(u["rotation_deg"]["total"].get<double>(), RadToDeg(pu.rotation_total_rad()), 1e-12);
  EXPECT_NEAR(u["translation"]["total"].get<double>(), 1e3 * pu.translation_total_m(), 1e-9);
  for (const char* axis : {"x", "y", "z"}) {
    EXPECT_GT(u["rotation_deg"][axis].get<double>(), 0.0);
    EXPECT_GT(u["translation"][axis].get<double>(), 0.0);
  }
  options.refine = false;
  const nlohmann::json closed =
      CalibrationToJson(*Calibrate(run.pairs, options), LengthUnit::kMetre);
  EXPECT_EQ(closed["refined"], false);
  EXPECT_TRUE(closed["uncertainty"].is_null());
}

// ---------------------------------------------------------------- the UR5e set (optional data)

TEST(RefineRealData, Ur5eBadStopsAreFlaggedAndXMovesTowardTheCleanSolve) {
  const std::optional<testing::RealSet> set = testing::LoadOptionalSet("jih189_ur5e_eye_in_hand");
  if (!set) GTEST_SKIP() << testing::OptionalSetSkip("jih189_ur5e_eye_in_hand");
  const std::vector<PosePair>& pairs = set->pairs;
  std::vector<PosePair> clean;
  for (const PosePair& pair : pairs) {
    if (pair.index != 4 && pair.index != 6) clean.push_back(pair);
  }
  CalibrationOptions options;
  const Result<Calibration> all = Calibrate(pairs, options);
  ASSERT_TRUE(all.ok()) << all.error().ToString();
  ASSERT_TRUE(all->refinement.has_value());
  for (const PoseResidual& r : all->residuals.per_pose) {
    EXPECT_EQ(r.outlier, r.index == 4 || r.index == 6)
        << "pair " << r.index + 1 << " chi2 "
        << all->refinement->stops[static_cast<std::size_t>(r.index)].chi2;
  }
  const Result<Calibration> without = Calibrate(clean, options);
  ASSERT_TRUE(without.ok());
  const Pose& target = without->estimate.X;
  const Pose& idq = all->estimates.at("idq").X;
  const double idq_dr = RadToDeg(testing::RotationError(idq, target));
  const double idq_dt = testing::TranslationError(idq, target);
  const double dr = RadToDeg(testing::RotationError(all->estimate.X, target));
  const double dt = testing::TranslationError(all->estimate.X, target);
  std::printf(
      "  UR5e: from the solve without stops 5 and 7: IDQ-Linf %.3f deg %.2f mm, refined "
      "%.3f deg %.2f mm; noise scale %.2f; uncertainty %.3f deg %.2f mm\n",
      idq_dr, idq_dt * 1e3, dr, dt * 1e3, all->refinement->noise_scale,
      RadToDeg(all->refinement->uncertainty->rotation_total_rad()),
      1e3 * all->refinement->uncertainty->translation_total_m());
  for (const StopFit& s : all->refinement->stops)
    std::printf("    pair %d chi2 %.1f\n", s.index + 1, s.chi2);
  EXPECT_LT(dr, idq_dr);
  EXPECT_LT(dt, idq_dt);
}

}  // namespace
}  // namespace handeye
