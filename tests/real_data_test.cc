// Real data (physical robots): the methods land near the published or independent X. The ETH set
// is in the repository and always runs; the GPL sets are optional (real_data.h) and skip, saying
// so, where they are absent.
#include "real_data.h"

#include <gtest/gtest.h>

#include "solver/calibrate.h"
#include "test_support.h"

namespace handeye {
namespace {

struct PublishedCase {
  const char* folder;
  double rotation_tol_deg;  // the acceptance bounds of the issue
  double translation_tol_m;
};

constexpr char kEthSet[] = "ethz_sr300_eye_in_hand";  // bundled: never skips

// The bundled set, or an optional one (nothing when absent).
std::optional<testing::RealSet> LoadSet(const std::string& folder) {
  return folder == kEthSet ? testing::LoadEthSet() : testing::LoadOptionalSet(folder);
}

class PublishedX : public ::testing::TestWithParam<PublishedCase> {};

TEST_P(PublishedX, L2MethodsLandNearThePublishedX) {
  const std::optional<testing::RealSet> loaded = LoadSet(GetParam().folder);
  if (!loaded) GTEST_SKIP() << testing::OptionalSetSkip(GetParam().folder);
  const testing::RealSet& set = *loaded;
  struct L2Method {
    Method method;
    TranslationNorm norm;
  };
  for (const L2Method& m :
       {L2Method{Method::kIdq, TranslationNorm::kL2}, L2Method{Method::kCdq, TranslationNorm::kL2},
        L2Method{Method::kTsaiLenz, TranslationNorm::kL2},
        L2Method{Method::kParkMartin, TranslationNorm::kL2}}) {
    CalibrationOptions options;
    options.refine = false;  // the closed form itself (refinement is tested in refine_test)
    options.configuration = set.configuration;
    options.method = m.method;
    options.translation_norm = m.norm;
    const Result<Calibration> result = Calibrate(set.pairs, options);
    ASSERT_TRUE(result.ok()) << result.error().ToString();
    const double dr = RadToDeg(testing::RotationError(result->estimate.X, set.reference_X));
    const double dt = testing::TranslationError(result->estimate.X, set.reference_X);
    EXPECT_LE(dr, GetParam().rotation_tol_deg) << MethodName(m.method);
    EXPECT_LE(dt, GetParam().translation_tol_m) << MethodName(m.method);
    std::printf("  %-28s %-5s %7.3f deg %7.2f mm from the reference X\n", GetParam().folder,
                MethodName(m.method), dr, dt * 1e3);
  }
}

INSTANTIATE_TEST_SUITE_P(Sets, PublishedX,
                         // ETH: no published X; the independent X of tests/data, from which
                         // OpenCV 4.6's methods land up to 0.17° / 2.7 mm.
                         ::testing::Values(PublishedCase{kEthSet, 0.25, 4e-3},
                                           PublishedCase{"visp_franka_eye_in_hand", 0.1, 1e-3},
                                           PublishedCase{"visp_franka_eye_to_hand", 0.3, 2.5e-3}),
                         [](const ::testing::TestParamInfo<PublishedCase>& param_info) {
                           return std::string(param_info.param.folder);
                         });

// The default solve (IDQ, then the robust refinement) on the bundled set: near the independent X
// and a small share of stops flagged. The refinement is another estimator (absolute poses,
// weighted, robust) on streams that were not synchronised (residuals ~0.75° per motion), so it
// may sit further from the closed-form X than the closed forms sit from each other (0.17° /
// 2.7 mm). Since the noise model is estimated from the data (issue 13) the refinement weighs the
// camera's rotation against its translation as these streams warrant, and lands 0.55° / 5.7 mm
// from the closed form: 0.75° / 8 mm is allowed, still far below a wrong solve (degrees, cm).
TEST(RealData, RefinedSolveOnTheBundledSetIsNearTheIndependentX) {
  const testing::RealSet set = testing::LoadEthSet();
  ASSERT_EQ(set.pairs.size(), 169u);
  const Result<Calibration> result = Calibrate(set.pairs, CalibrationOptions{});
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  ASSERT_TRUE(result->refinement.has_value());
  const double dr = RadToDeg(testing::RotationError(result->estimate.X, set.reference_X));
  const double dt = testing::TranslationError(result->estimate.X, set.reference_X);
  std::printf("  refined: %.3f deg %.2f mm from the independent X; motion rotation rms %.3f deg\n",
              dr, dt * 1e3, result->residuals.summary.motion_rotation_deg.rms);
  EXPECT_LE(dr, 0.75);
  EXPECT_LE(dt, 8e-3);
  int outliers = 0;
  for (const PoseResidual& r : result->residuals.per_pose) outliers += r.outlier;
  EXPECT_LT(outliers, 169 / 10);
}

TEST(RealData, IdqLinfIsTheChebyshevOptimumOnRealData) {
  // The paper's own method on the eye-to-hand set with relative rotations up to 175°: it must still
  // give a sensible X (an independent reproduction found 2–32 mm from the published X for L∞).
  const std::optional<testing::RealSet> loaded =
      testing::LoadOptionalSet("visp_franka_eye_to_hand");
  if (!loaded) GTEST_SKIP() << testing::OptionalSetSkip("visp_franka_eye_to_hand");
  const testing::RealSet& set = *loaded;
  CalibrationOptions options;
  options.refine = false;  // the closed form itself (refinement is tested in refine_test)
  options.configuration = set.configuration;
  const Result<Calibration> result = Calibrate(set.pairs, options);
  ASSERT_TRUE(result.ok()) << result.error().ToString();
  EXPECT_LE(RadToDeg(testing::RotationError(result->estimate.X, set.reference_X)), 0.3);
  EXPECT_LE(testing::TranslationError(result->estimate.X, set.reference_X), 0.035);
  EXPECT_GT(result->estimate.tau, 0.0);
}

TEST(RealData, Ur5eBadStopsStandOutInThePerPoseResiduals) {
  const std::optional<testing::RealSet> loaded =
      testing::LoadOptionalSet("jih189_ur5e_eye_in_hand");
  if (!loaded) GTEST_SKIP() << testing::OptionalSetSkip("jih189_ur5e_eye_in_hand");
  const testing::RealSet& set = *loaded;
  CalibrationOptions options;
  options.refine = false;  // the closed form itself (refinement is tested in refine_test)
  options.method = Method::kParkMartin;
  const Result<Calibration> result = Calibrate(set.pairs, options);
  ASSERT_TRUE(result.ok());
  // Pairs 5 and 7 (1-based) are the bad stops. Pair 7 (rotation off by ~8°) stands out at once:
  // the largest per-pose residual in rotation and translation, and the only one flagged. Pair 5
  // (~4 cm off) hides in the closed-form residuals; finding it is the robust refinement's job.
  const auto& per_pose = result->residuals.per_pose;
  for (const PoseResidual& r : per_pose) {
    EXPECT_EQ(r.outlier, r.index == 6) << "pair " << r.index + 1;
    if (r.index == 6) continue;
    EXPECT_LT(r.rotation_deg, per_pose[6].rotation_deg);
    EXPECT_LT(r.translation_m, per_pose[6].translation_m);
  }
}

}  // namespace
}  // namespace handeye
