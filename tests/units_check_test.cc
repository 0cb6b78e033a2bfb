// The units check (solver/units_check.h): consistent data pass in both configurations, with and
// without noise; a side scaled by 10, 100 or 1000 (either way) is refused by Calibrate with a
// reason naming the likely mistake; pitches of planar motion (noise only) never trigger it.
#include "solver/units_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/calibrate.h"
#include "solver/pose_forms.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

// The run with the camera's translations multiplied by `camera_scale` (a unit mistake).
std::vector<PosePair> WithCameraScaled(const SimulatedRun& run, double camera_scale) {
  std::vector<PosePair> pairs = run.pairs;
  for (PosePair& p : pairs) p.T_cam_target.translation() *= camera_scale;
  return pairs;
}

class UnitsCheckTest : public ::testing::TestWithParam<Configuration> {};

TEST_P(UnitsCheckTest, ConsistentDataPass) {
  for (int seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    const SimulatedRun run = SimulateRun(RealisticCellScenario(GetParam()), rng);
    const UnitsCheck check = CheckUnits(FormMotions(run.pairs, GetParam(), Pairing::kAll));
    EXPECT_EQ(check.mistake, "") << "seed " << seed;
    EXPECT_GE(check.motions, kMinUnitsCheckMotions) << "seed " << seed;
    EXPECT_NEAR(check.median_ratio, 1.0, 0.2) << "seed " << seed;
  }
}

TEST_P(UnitsCheckTest, EveryScaleMistakeIsRefusedWithTheLikelyUnits) {
  struct Mistake {
    double camera_scale;
    const char* words;
  };
  const Mistake mistakes[] = {
      {1e3, "camera translations look like millimetres while the robot's are metres"},
      {1e-3, "robot translations look like millimetres while the camera's are metres"},
      {1e2, "camera translations look like centimetres while the robot's are metres"},
      {1e-2, "robot translations look like centimetres while the camera's are metres"},
      {1e1, "camera translations look like millimetres while the robot's are centimetres"},
      {1e-1, "robot translations look like millimetres while the camera's are centimetres"},
  };
  Rng rng(7);
  const SimulatedRun run = SimulateRun(RealisticCellScenario(GetParam()), rng);
  CalibrationOptions options;
  options.configuration = GetParam();
  ASSERT_TRUE(Calibrate(run.pairs, options).ok());
  for (const Mistake& m : mistakes) {
    const Result<Calibration> refused = Calibrate(WithCameraScaled(run, m.camera_scale), options);
    ASSERT_FALSE(refused.ok()) << m.camera_scale;
    EXPECT_EQ(refused.error().code, ErrorCode::kInconsistent);
    EXPECT_NE(refused.error().message.find(m.words), std::string::npos)
        << m.camera_scale << ": " << refused.error().message;
    EXPECT_NE(refused.error().message.find("declare units.length"), std::string::npos);
  }
}

// Rotations about one vertical axis with no vertical travel: every pitch is noise, here 100 times
// larger on the camera's side, so an unfiltered median ratio would be about 0.01 ("centimetres").
// The check must stay silent: it cannot tell.
TEST_P(UnitsCheckTest, NoisePitchesSayNothing) {
  Rng rng(3);
  const SimulatedRun run = SimulateRun(RealisticCellScenario(GetParam()), rng);
  std::vector<Motion> motions;
  for (int k = 0; k < 40; ++k) {
    const Eigen::Matrix3d R = AxisRotation(2, DegToRad(10.0 + 3.0 * k));
    const Pose A = MakePose(R, {0.1 * std::cos(k), 0.1 * std::sin(k), 1e-5 * std::sin(3.0 * k)});
    Pose B = run.X.inverse() * A * run.X;
    B.translation() += Eigen::Vector3d(0, 0, 1e-3 * std::cos(5.0 * k));  // camera noise ≫ robot's
    motions.push_back({0, k + 1, A, B});
  }
  const UnitsCheck check = CheckUnits(motions);
  EXPECT_EQ(check.mistake, "");
  EXPECT_EQ(check.motions, 0);
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, UnitsCheckTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

}  // namespace
}  // namespace handeye
