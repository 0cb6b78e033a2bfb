// Degenerate data are a state with a reason a person can act on, never a crash or a wrong X.
#include <gtest/gtest.h>

#include "solver/calibrate.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

// Stops whose flange orientations are `rotation_of(k)`, positions spread (in a plane orthogonal to
// z; on a line along x when `on_a_line`), exact camera poses.
template <typename RotationOf>
std::vector<PosePair> ExactStops(int count, Configuration configuration, RotationOf rotation_of,
                                 bool on_a_line = false, Pose* X_out = nullptr) {
  Rng rng(5);
  const Pose X = RandomPose(rng, kPi, 0.1), Y = RandomPose(rng, kPi, 1.0);
  if (X_out) *X_out = X;
  std::vector<PosePair> pairs;
  for (int k = 0; k < count; ++k) {
    const double y = on_a_line ? 0.0 : -0.02 * k * k;
    const Pose G = MakePose(rotation_of(k), Eigen::Vector3d(0.3 + 0.05 * k, y, 0.4));
    const Pose C = configuration == Configuration::kEyeInHand ? Pose(X.inverse() * G.inverse() * Y)
                                                              : Pose(X.inverse() * G * Y);
    pairs.push_back({G, C, k});
  }
  return pairs;
}

constexpr Method kClosedForms[] = {Method::kIdq, Method::kCdq, Method::kTsaiLenz,
                                   Method::kParkMartin};

// The closed form itself (refinement is tested in refine_test).
Result<Calibration> ClosedForm(const std::vector<PosePair>& pairs, Configuration configuration,
                               Method method) {
  CalibrationOptions options;
  options.refine = false;
  options.configuration = configuration;
  options.method = method;
  return Calibrate(pairs, options);
}

void ExpectDegenerate(const std::vector<PosePair>& pairs, Configuration configuration,
                      const std::string& reason_part) {
  for (Method method : kClosedForms) {
    const Result<Calibration> result = ClosedForm(pairs, configuration, method);
    ASSERT_FALSE(result.ok()) << MethodName(method);
    EXPECT_EQ(result.error().code, ErrorCode::kDegenerate);
    EXPECT_NE(result.error().message.find(reason_part), std::string::npos)
        << result.error().message;
  }
}

class Degenerate : public ::testing::TestWithParam<Configuration> {};

Eigen::Matrix3d AboutZ(int k) {
  return Eigen::AngleAxisd(DegToRad(20.0 * k), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// One rotation axis and translations along one line: neither six-axis nor four-axis data.
TEST_P(Degenerate, AllRotationsAboutOneAxis) {
  const auto pairs = ExactStops(8, GetParam(), AboutZ, true);
  ExpectDegenerate(pairs, GetParam(), "rotate the tool about a second axis");
  ExpectDegenerate(pairs, GetParam(), "move the robot in a second horizontal direction");
}

// One rotation axis and translations spanning the plane orthogonal to it: four-axis mode (issue
// 14), X exact except its translation along the axis (four_axis_test covers the rest).
TEST_P(Degenerate, AllRotationsAboutOneAxisWithPlanarTranslationsSolveInFourAxisMode) {
  Pose X;
  const auto pairs = ExactStops(8, GetParam(), AboutZ, false, &X);
  for (Method method : kClosedForms) {
    const Result<Calibration> result = ClosedForm(pairs, GetParam(), method);
    ASSERT_TRUE(result.ok()) << result.error().ToString();
    EXPECT_TRUE(result->diagnostics.one_axis);
    EXPECT_FALSE(result->observability.complete);
    EXPECT_LT(testing::RotationError(result->estimate.X, X), 1e-8);
    const Eigen::Vector3d error = result->estimate.X.translation() - X.translation();
    EXPECT_LT(error.head<2>().norm(), 1e-8);  // the axis is z in both frames here
  }
}

TEST_P(Degenerate, PureTranslations) {
  const auto pairs = ExactStops(6, GetParam(), [](int) { return Eigen::Matrix3d::Identity(); });
  ExpectDegenerate(pairs, GetParam(), "only translated");
}

TEST_P(Degenerate, TwoStops) {
  const auto pairs = ExactStops(2, GetParam(), [](int k) {
    return Eigen::AngleAxisd(DegToRad(30.0 * k), Eigen::Vector3d(1, 2, 3).normalized())
        .toRotationMatrix();
  });
  ExpectDegenerate(pairs, GetParam(), "at least 3 stops");
}

TEST_P(Degenerate, NoStopsAndOneStop) {
  ExpectDegenerate({}, GetParam(), "at least 3 stops");
  ExpectDegenerate(ExactStops(1, GetParam(), [](int) { return Eigen::Matrix3d::Identity(); }),
                   GetParam(), "at least 3 stops");
}

TEST_P(Degenerate, TwoAxesAreEnoughAndReportConditioning) {
  const auto pairs = ExactStops(3, GetParam(), [](int k) {
    const Eigen::Vector3d axis = k == 1 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    return k == 0 ? Eigen::Matrix3d::Identity()
                  : Eigen::AngleAxisd(DegToRad(30.0), axis).toRotationMatrix();
  });
  CalibrationOptions options;
  options.refine = false;  // the closed form itself (refinement is tested in refine_test)
  options.configuration = GetParam();
  const Result<Calibration> result = Calibrate(pairs, options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_GT(result->diagnostics.conditioning, 0.05);
  EXPECT_GT(result->diagnostics.translation_rank_sv, 0.1);
  EXPECT_GT(result->diagnostics.max_axis_angle_deg, 10.0);
}

TEST(Diagnostics, ConditioningBehavesLikeSineOfHalfTheAxisSeparation) {
  for (double separation_deg : {10.0, 30.0, 60.0, 90.0}) {
    const double half = DegToRad(separation_deg) / 2;
    std::vector<Motion> motions;
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d axis(std::cos(half), sign * std::sin(half), 0.0);
      const Pose T = MakePose(Eigen::AngleAxisd(DegToRad(40), axis).toRotationMatrix(),
                              Eigen::Vector3d::Zero());
      motions.push_back({0, 1, T, T});  // X = I
    }
    const Diagnostics d = Diagnose(motions, 2, 3, {});
    EXPECT_NEAR(d.max_axis_angle_deg, separation_deg, 1e-9);
    EXPECT_NEAR(d.conditioning, std::sin(half), 0.5 * std::sin(half)) << separation_deg;
  }
}

TEST(Diagnostics, SmallMotionsAreLeftOutWithAWarning) {
  Rng rng(3);
  RunScenario scenario;
  scenario.stops = 6;
  const SimulatedRun run = SimulateRun(scenario, rng);
  std::vector<PosePair> pairs = run.pairs;
  PosePair repeat = pairs.back();  // the same stop again: a zero motion
  repeat.index = 6;
  pairs.push_back(repeat);
  CalibrationOptions options;
  options.refine = false;  // the closed form itself (refinement is tested in refine_test)
  const Result<Calibration> result = Calibrate(pairs, options);
  ASSERT_TRUE(result.ok());
  EXPECT_LT(result->motions_used, result->motion_count);
  ASSERT_FALSE(result->diagnostics.warnings.empty());
  EXPECT_NE(result->diagnostics.warnings[0].find("left out"), std::string::npos);
  EXPECT_TRUE(testing::PosesNear(result->estimate.X, run.X, 1e-8, 1e-8));
}

// Robot and camera poses drawn independently: motions of no rigid X. A closed form either gives
// some X (its residuals then tell) or says the data are inconsistent; never a numerical failure,
// which the daemon answers as its own fault (500). Daniilidis' constraint has no real root on some
// such sets (4 of these 20): that was a numerical failure.
TEST_P(Degenerate, MotionsOfNoRigidTransformAreInconsistentNotANumericalFailure) {
  Rng rng(41);
  int inconsistent = 0;
  for (int set = 0; set < 20; ++set) {
    std::vector<PosePair> pairs;
    for (int k = 0; k < 4 + set % 5; ++k) {
      pairs.push_back({RandomPose(rng, kPi, 2.0), RandomPose(rng, kPi, 2.0), k});
    }
    for (Method method : kClosedForms) {
      const Result<Calibration> result = ClosedForm(pairs, GetParam(), method);
      if (result.ok()) continue;
      EXPECT_EQ(result.error().code, ErrorCode::kInconsistent)
          << MethodName(method) << ", set " << set << ": " << result.error().message;
      inconsistent += result.error().code == ErrorCode::kInconsistent ? 1 : 0;
    }
  }
  EXPECT_GT(inconsistent, 0) << "no set reached the inconsistent case: the test tests nothing";
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, Degenerate,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

}  // namespace
}  // namespace handeye
