// Every method recovers X exactly from noise-free data, in both configurations, with either
// pairing, including relative rotations beyond 170°.
#include <gtest/gtest.h>

#include <tuple>

#include "solver/calibrate.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

struct MethodCase {
  Method method;
  TranslationNorm norm;
};

const MethodCase kMethods[] = {{Method::kIdq, TranslationNorm::kLinf},
                               {Method::kIdq, TranslationNorm::kL2},
                               {Method::kCdq, TranslationNorm::kL2},
                               {Method::kTsaiLenz, TranslationNorm::kL2},
                               {Method::kParkMartin, TranslationNorm::kL2}};

std::string CaseName(const MethodCase& c) {
  return std::string(MethodName(c.method)) + (c.method == Method::kIdq ? NormName(c.norm) : "");
}

double MaxRelativeRotationDeg(const std::vector<Motion>& motions) {
  double widest = 0.0;
  for (const Motion& m : motions) widest = std::max(widest, RadToDeg(RotationAngle(m.A.linear())));
  return widest;
}

std::string NoiseFreeCaseName(
    const ::testing::TestParamInfo<std::tuple<Configuration, Pairing, double>>& info) {
  const auto& [configuration, pairing, tilt_deg] = info.param;
  return std::string(testing::ConfigurationLabel(configuration)) +
         (pairing == Pairing::kAll ? "AllPairs" : "Consecutive") + "Tilt" +
         std::to_string(static_cast<int>(tilt_deg));
}

class NoiseFree : public ::testing::TestWithParam<std::tuple<Configuration, Pairing, double>> {};

TEST_P(NoiseFree, EveryMethodRecoversXAndY) {
  const auto [configuration, pairing, max_tilt_deg] = GetParam();
  for (int trial = 0; trial < 5; ++trial) {
    Rng rng(100 + static_cast<unsigned>(trial));
    RunScenario scenario;
    scenario.configuration = configuration;
    scenario.stops = 10;
    scenario.max_tilt_deg = max_tilt_deg;
    const SimulatedRun run = SimulateRun(scenario, rng);
    if (max_tilt_deg > 90.0 && pairing == Pairing::kAll) {
      // The wide scenario must really contain rotations above 170° for this test to mean anything.
      const auto motions = FormMotions(run.pairs, configuration, Pairing::kAll);
      ASSERT_GT(MaxRelativeRotationDeg(motions), 170.0);
    }
    for (const MethodCase& c : kMethods) {
      CalibrationOptions options;
      options.refine = false;  // the closed form itself (refinement is tested in refine_test)
      options.configuration = configuration;
      options.pairing = pairing;
      options.method = c.method;
      options.translation_norm = c.norm;
      const Result<Calibration> result = Calibrate(run.pairs, options);
      ASSERT_TRUE(result.ok()) << CaseName(c) << ": " << result.error().ToString();
      EXPECT_TRUE(testing::PosesNear(result->estimate.X, run.X, 1e-8, 1e-8))
          << CaseName(c) << " trial " << trial;
      EXPECT_TRUE(testing::PosesNear(result->Y, run.Y, 1e-8, 1e-8)) << CaseName(c);
      EXPECT_LT(result->residuals.summary.pose_rotation_deg.max, 1e-6) << CaseName(c);
      for (const PoseResidual& r : result->residuals.per_pose) EXPECT_FALSE(r.outlier);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllConfigurations, NoiseFree,
                         ::testing::Combine(::testing::Values(Configuration::kEyeInHand,
                                                              Configuration::kEyeToHand),
                                            ::testing::Values(Pairing::kAll, Pairing::kConsecutive),
                                            ::testing::Values(40.0, 150.0)),
                         NoiseFreeCaseName);

TEST(NoiseFree, RelativeRotationsOf175DegreesAboutVaryingAxes) {
  // Consecutive stops turned by ~175° about alternating axes: the case where OpenCV 4.6's Tsai,
  // Horaud and Daniilidis break.
  Rng rng(7);
  const Pose X = RandomPose(rng, kPi, 0.1), Y = RandomPose(rng, kPi, 1.0);
  std::vector<PosePair> pairs;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 6; ++k) {
    const Eigen::Vector3d axis = (Eigen::Vector3d::Unit(k % 3) + 0.2 * RandomUnitVector(rng));
    R = R *
        Eigen::AngleAxisd(DegToRad(k == 0 ? 0.0 : 175.0 + k), axis.normalized()).toRotationMatrix();
    const Pose G = MakePose(R, Eigen::Vector3d(0.4 + 0.05 * k, 0.1 * k, 0.5));
    pairs.push_back({G, Pose(X.inverse() * G.inverse() * Y), k});
  }
  for (const MethodCase& c : kMethods) {
    CalibrationOptions options;
    options.refine = false;  // the closed form itself (refinement is tested in refine_test)
    options.pairing = Pairing::kConsecutive;
    options.method = c.method;
    options.translation_norm = c.norm;
    const Result<Calibration> result = Calibrate(pairs, options);
    ASSERT_TRUE(result.ok()) << CaseName(c) << ": " << result.error().ToString();
    EXPECT_TRUE(testing::PosesNear(result->estimate.X, X, 1e-8, 1e-8)) << CaseName(c);
  }
}

TEST(NoiseFree, PaperProtocolFromTwoToTenMotionsOverManySeeds) {
  // Regression: with exact data the Daniilidis null space holds the spurious direction (0, q); when
  // the true solution is v7 alone the quadratic's leading coefficient vanishes and a careless root
  // choice returns a zero real part. And with two motions the L∞ optimum τ = 0 is a degenerate
  // vertex where every LP row is active.
  for (int n = 2; n <= 10; ++n) {
    const unsigned seeds = n == 2 ? 2000 : 200;  // two motions: the hardest case, seen most
    for (unsigned seed = 0; seed < seeds; ++seed) {
      Rng rng(seed);
      const PaperMotions data = SimulatePaperMotions(n, 0.0, rng);
      for (const MethodCase& c : kMethods) {
        const Result<HandEyeEstimate> estimate = SolveHandEye(data.motions, c.method, c.norm);
        ASSERT_TRUE(estimate.ok()) << CaseName(c) << ": " << estimate.error().ToString();
        ASSERT_TRUE(testing::PosesNear(estimate->X, data.X, 1e-8, 1e-8))
            << CaseName(c) << " n " << n << " seed " << seed;
      }
    }
  }
}

}  // namespace
}  // namespace handeye
