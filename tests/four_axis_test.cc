// Four-axis (SCARA) data (issue 14): rotations about the base z only. X is solved except its
// translation along the axis; a constraint completes it. Ground truth from solver/scara_simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "api/calibration_json.h"
#include "solver/calibrate.h"
#include "solver/scara_simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

class FourAxis : public ::testing::TestWithParam<Configuration> {};

ScaraScenario ExactScenario(Configuration configuration) {
  ScaraScenario scenario;
  scenario.configuration = configuration;
  scenario.stops = 10;
  return scenario;
}

// k in X's parent frame (z ≥ 0) and the same direction in Y's, for the simulated cell whose
// flange z points down: eye-in-hand flange +z (base -z), eye-to-hand base +z (flange -z).
Eigen::Vector3d TrueAxisX(Configuration) { return Eigen::Vector3d(0, 0, 1); }
Eigen::Vector3d TrueAxisY(Configuration) { return Eigen::Vector3d(0, 0, -1); }

Result<Calibration> Solve(const SimulatedRun& run, Configuration configuration, bool refine,
                          AxisConstraint constraint = {}) {
  CalibrationOptions options;
  options.configuration = configuration;
  options.refine = refine;
  options.axis_constraint = constraint;
  return Calibrate(run.pairs, options);
}

TEST_P(FourAxis, NoiseFreeWithoutConstraintEveryObservableComponentIsExact) {
  Rng rng(11);
  const SimulatedRun run = SimulateScaraRun(ExactScenario(GetParam()), rng);
  for (bool refine : {false, true}) {
    const Result<Calibration> c = Solve(run, GetParam(), refine);
    ASSERT_TRUE(c.ok()) << c.error().ToString();
    EXPECT_TRUE(c->diagnostics.one_axis);
    EXPECT_FALSE(c->observability.complete);
    const Eigen::Vector3d k = c->observability.geometry.axis_x;
    EXPECT_NEAR((k - TrueAxisX(GetParam())).norm(), 0.0, 1e-9);
    EXPECT_NEAR((c->observability.geometry.axis_y - TrueAxisY(GetParam())).norm(), 0.0, 1e-9);
    const Pose& X = c->estimate.X;
    EXPECT_LT(testing::RotationError(X, run.X), 1e-8) << "refine " << refine;
    const Eigen::Vector3d error = X.translation() - run.X.translation();
    EXPECT_LT((error - error.dot(k) * k).norm(), 1e-8) << "refine " << refine;
    EXPECT_NEAR(k.dot(X.translation()), 0.0, 1e-9);  // the unobservable component is set to 0
    // Y is consistent with X: its offset along k_Y moved by the same amount.
    const Eigen::Vector3d y_error = c->Y.translation() - run.Y.translation();
    EXPECT_NEAR(y_error.dot(c->observability.geometry.axis_y), error.dot(k), 1e-8);
  }
}

TEST_P(FourAxis, NoiseFreeWithEitherConstraintTheWholeXIsExact) {
  Rng rng(12);
  const SimulatedRun run = SimulateScaraRun(ExactScenario(GetParam()), rng);
  const AxisConstraint on_x{AxisConstraint::Kind::kXAlongAxis,
                            TrueAxisX(GetParam()).dot(run.X.translation())};
  const AxisConstraint on_y{AxisConstraint::Kind::kYAlongAxis,
                            TrueAxisY(GetParam()).dot(run.Y.translation())};
  for (const AxisConstraint& constraint : {on_x, on_y}) {
    for (bool refine : {false, true}) {
      const Result<Calibration> c = Solve(run, GetParam(), refine, constraint);
      ASSERT_TRUE(c.ok()) << c.error().ToString();
      EXPECT_TRUE(c->observability.complete);
      EXPECT_TRUE(testing::PosesNear(c->estimate.X, run.X, 1e-8, 1e-8)) << "refine " << refine;
      EXPECT_TRUE(testing::PosesNear(c->Y, run.Y, 1e-8, 1e-8)) << "refine " << refine;
    }
  }
}

TEST_P(FourAxis, DocumentSaysWhatIsNotDetermined) {
  Rng rng(13);
  const SimulatedRun run = SimulateScaraRun(RealisticScaraScenario(GetParam()), rng);
  const Result<Calibration> c = Solve(run, GetParam(), true);
  ASSERT_TRUE(c.ok()) << c.error().ToString();
  const nlohmann::json doc = CalibrationToJson(*c, LengthUnit::kMillimetre);
  const nlohmann::json& o = doc["observability"];
  EXPECT_EQ(o["complete"], false);
  ASSERT_EQ(o["unobservable"], nlohmann::json::array({"X.translation_along_axis"}));
  ASSERT_TRUE(o["axis"].is_array());
  EXPECT_GE(o["axis"][2].get<double>(), 0.0);
  EXPECT_NEAR(o["axis"][2].get<double>(), 1.0, 1e-3);
  EXPECT_FALSE(o["reason"].get<std::string>().empty());
  // The uncertainty: the free direction (z here) and the totals are null, the rest numbers.
  const nlohmann::json& u = doc["uncertainty"];
  ASSERT_TRUE(u.is_object()) << doc.dump();
  EXPECT_TRUE(u["translation"]["z"].is_null());
  EXPECT_TRUE(u["translation"]["total"].is_null());
  EXPECT_TRUE(u["translation"]["along_axis"].is_null());
  EXPECT_TRUE(u["translation"]["x"].is_number());
  EXPECT_GT(u["translation"]["x"].get<double>(), 0.0);
  EXPECT_LT(u["translation"]["x"].get<double>(), 10.0);  // mm
  EXPECT_TRUE(u["rotation_deg"]["total"].is_number());
  bool warned = false;
  for (const std::string& w : c->diagnostics.warnings) {
    warned = warned || w.find("x_translation_along_axis") != std::string::npos;
  }
  EXPECT_TRUE(warned);

  const AxisConstraint on_x{AxisConstraint::Kind::kXAlongAxis, 0.05};
  const Result<Calibration> constrained = Solve(run, GetParam(), true, on_x);
  ASSERT_TRUE(constrained.ok());
  const nlohmann::json full = CalibrationToJson(*constrained, LengthUnit::kMillimetre);
  EXPECT_EQ(full["observability"]["complete"], true);
  EXPECT_NEAR(full["observability"]["constraint"]["x_translation_along_axis"].get<double>(), 50.0,
              1e-9);
  EXPECT_TRUE(full["uncertainty"]["translation"]["total"].is_number());
}

TEST_P(FourAxis, OneHorizontalDirectionIsNotEnough) {
  Rng rng(14);
  ScaraScenario scenario = ExactScenario(GetParam());
  scenario.translation_range_m = Eigen::Vector3d(0.15, 0.0, 0.05);  // x and z only
  const Result<Calibration> c = Solve(SimulateScaraRun(scenario, rng), GetParam(), true);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, ErrorCode::kDegenerate);
  EXPECT_NE(c.error().message.find("move the robot in a second horizontal direction"),
            std::string::npos)
      << c.error().message;

  scenario.translation_range_m = Eigen::Vector3d(0.0, 0.0, 0.05);  // up and down only
  const Result<Calibration> d = Solve(SimulateScaraRun(scenario, rng), GetParam(), true);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().message.find("two horizontal directions"), std::string::npos)
      << d.error().message;
}

TEST_P(FourAxis, ConstraintOnSixAxisDataIsIgnoredWithAWarning) {
  Rng rng(15);
  RunScenario scenario;
  scenario.configuration = GetParam();
  const SimulatedRun run = SimulateRun(scenario, rng);
  const Result<Calibration> c =
      Solve(run, GetParam(), false, {AxisConstraint::Kind::kXAlongAxis, 1.0});
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c->observability.complete);
  EXPECT_FALSE(c->observability.one_axis);
  EXPECT_TRUE(testing::PosesNear(c->estimate.X, run.X, 1e-8, 1e-8));
  EXPECT_NE(c->diagnostics.warnings.back().find("ignored"), std::string::npos);
  EXPECT_EQ(CalibrationToJson(*c, LengthUnit::kMetre)["observability"],
            nlohmann::json({{"complete", true}}));
}

// The acceptance of issue 14: the realistic cell on a SCARA (camera 0.1° / 0.5 mm, robot 0.02° /
// 0.2 mm, 15 stops), with a constraint at its true value: the served X's RMS error over 100 seeded
// trials is within 1.2 times the Cramér–Rao bound of the constrained problem (measured 0.94–1.09
// over 200 trials). With the constraint on Y, X's translation along the axis is estimated too.
TEST_P(FourAxis, NoisyWithAConstraintTheServedXReachesTheConstrainedBound) {
  const Eigen::Vector3d k_x = TrueAxisX(GetParam()), k_y = TrueAxisY(GetParam());
  for (const bool on_y : {false, true}) {
    double rotation_error2 = 0, translation_error2 = 0, rotation_bound2 = 0, translation_bound2 = 0;
    constexpr int kTrials = 100;
    for (int trial = 0; trial < kTrials; ++trial) {
      Rng rng(1000 + static_cast<unsigned>(trial));
      const SimulatedRun run = SimulateScaraRun(RealisticScaraScenario(GetParam()), rng);
      const AxisConstraint constraint =
          on_y ? AxisConstraint{AxisConstraint::Kind::kYAlongAxis, k_y.dot(run.Y.translation())}
               : AxisConstraint{AxisConstraint::Kind::kXAlongAxis, k_x.dot(run.X.translation())};
      const Result<Calibration> c = Solve(run, GetParam(), true, constraint);
      ASSERT_TRUE(c.ok()) << c.error().ToString();
      ASSERT_TRUE(c->refinement.has_value());
      ASSERT_TRUE(c->observability.complete);
      rotation_error2 += std::pow(testing::RotationError(c->estimate.X, run.X), 2);
      translation_error2 += std::pow(testing::TranslationError(c->estimate.X, run.X), 2);
      const PoseUncertainty bound =
          CramerRaoBound(run.pairs, GetParam(), run.X, run.Y, NoiseModel{},
                         FixedAxisTranslation{on_y, on_y ? k_y : k_x});
      rotation_bound2 += bound.covariance.block<3, 3>(0, 0).trace();
      translation_bound2 += bound.covariance.block<3, 3>(3, 3).trace();
    }
    const double rotation_ratio = std::sqrt(rotation_error2 / rotation_bound2);
    const double translation_ratio = std::sqrt(translation_error2 / translation_bound2);
    std::printf(
        "figure: four-axis %s, constraint on %s: RMS error / bound rotation %.3f, "
        "translation %.3f (bound %.3f°, %.2f mm)\n",
        testing::ConfigurationLabel(GetParam()), on_y ? "Y" : "X", rotation_ratio,
        translation_ratio, RadToDeg(std::sqrt(rotation_bound2 / kTrials)),
        1e3 * std::sqrt(translation_bound2 / kTrials));
    EXPECT_LT(rotation_ratio, 1.2);
    EXPECT_LT(translation_ratio, 1.2);
    EXPECT_GT(rotation_ratio, 0.7);  // a bound far above the errors would be a wrong bound
    EXPECT_GT(translation_ratio, 0.7);
  }
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, FourAxis,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

}  // namespace
}  // namespace handeye
