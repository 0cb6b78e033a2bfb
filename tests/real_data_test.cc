// The real data sets of ../shared/data (physical robots): the L2 methods land near the published X.
// The sets are read from ../shared, which a user's clone does not have: the tests skip there.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "solver/calibrate.h"
#include "test_support.h"

namespace handeye {
namespace {

Pose PoseFromRows(const nlohmann::json& rows) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = rows.at(r).at(c).get<double>();
  Pose T = Pose::Identity();
  T.matrix() = M;
  return T;
}

struct RealSet {
  Configuration configuration;
  std::vector<PosePair> pairs;
  Pose reference_X;
};

// Loads ../shared/data/<folder>/pairs.json; false when it is absent.
bool LoadRealSet(const std::string& folder, RealSet* set) {
  const std::string path = testing::SharedDataFile(folder + "/pairs.json");
  if (path.empty()) return false;
  std::ifstream file(path);
  const nlohmann::json doc = nlohmann::json::parse(file);
  set->configuration = doc.at("configuration") == "eye_to_hand" ? Configuration::kEyeToHand
                                                                : Configuration::kEyeInHand;
  for (std::size_t k = 0; k < doc.at("robot_poses").size(); ++k) {
    set->pairs.push_back({PoseFromRows(doc["robot_poses"][k]), PoseFromRows(doc["camera_poses"][k]),
                          static_cast<int>(k)});
  }
  set->reference_X = PoseFromRows(doc.at("reference_X").at("matrix"));
  return true;
}

struct PublishedCase {
  const char* folder;
  double rotation_tol_deg;  // the acceptance bounds of the issue
  double translation_tol_m;
};

class PublishedX : public ::testing::TestWithParam<PublishedCase> {};

TEST_P(PublishedX, L2MethodsLandNearThePublishedX) {
  RealSet set;
  if (!LoadRealSet(GetParam().folder, &set)) GTEST_SKIP() << "../shared/data is absent";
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
    std::printf("  %-28s %-5s %7.3f deg %7.2f mm from the published X\n", GetParam().folder,
                MethodName(m.method), dr, dt * 1e3);
  }
}

INSTANTIATE_TEST_SUITE_P(Sets, PublishedX,
                         ::testing::Values(PublishedCase{"visp_franka_eye_in_hand", 0.1, 1e-3},
                                           PublishedCase{"visp_franka_eye_to_hand", 0.3, 2.5e-3}),
                         [](const ::testing::TestParamInfo<PublishedCase>& param_info) {
                           return std::string(param_info.param.folder);
                         });

TEST(RealData, IdqLinfIsTheChebyshevOptimumOnRealData) {
  // The paper's own method on the eye-to-hand set with relative rotations up to 175°: it must still
  // give a sensible X (algorithms.md section 7 reports 2–32 mm from the published X for L∞).
  RealSet set;
  if (!LoadRealSet("visp_franka_eye_to_hand", &set)) GTEST_SKIP() << "../shared/data is absent";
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
  RealSet set;
  if (!LoadRealSet("jih189_ur5e_eye_in_hand", &set)) GTEST_SKIP() << "../shared/data is absent";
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
