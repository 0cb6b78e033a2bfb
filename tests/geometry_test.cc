#include "solver/geometry.h"

#include <gtest/gtest.h>

#include "solver/dual_quaternion.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

TEST(Geometry, QuaternionMatrixRoundTripOverTheWholeAngleRange) {
  Rng rng(1);
  for (double angle_deg : {0.0, 1e-9, 1.0, 90.0, 179.0, 179.999999, 180.0}) {
    const Eigen::Vector3d axis = RandomUnitVector(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(DegToRad(angle_deg), axis).toRotationMatrix();
    const QuatWxyz q = QuatFromRotation(R);
    EXPECT_GE(q(0), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((RotationFromQuat(q) - R).norm(), 1e-14) << angle_deg;
    EXPECT_NEAR(RadToDeg(RotationAngle(R)), angle_deg, 1e-9) << angle_deg;
  }
}

TEST(Geometry, RotationVectorExpLogRoundTrip) {
  Rng rng(2);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Matrix3d R = RandomRotation(rng, 0.0, kPi);
    const Eigen::Vector3d omega = RotationVectorFromRotation(R);
    EXPECT_LE(omega.norm(), kPi + 1e-12);
    EXPECT_LT((RotationFromRotationVector(omega) - R).norm(), 1e-12);
  }
  const Eigen::Vector3d tiny(1e-14, -2e-14, 3e-14);
  EXPECT_LT((RotationVectorFromRotation(RotationFromRotationVector(tiny)) - tiny).norm(), 1e-20);
}

TEST(Geometry, HamiltonProductMatchesRotationComposition) {
  Rng rng(3);
  const Eigen::Matrix3d Ra = RandomRotation(rng, 0, kPi), Rb = RandomRotation(rng, 0, kPi);
  const QuatWxyz ab = QuatMultiply(QuatFromRotation(Ra), QuatFromRotation(Rb));
  EXPECT_LT((RotationFromQuat(ab) - Ra * Rb).norm(), 1e-14);
  const QuatWxyz a = QuatFromRotation(Ra), b = QuatFromRotation(Rb);
  EXPECT_LT((QuatLeftMatrix(a) * b - QuatRightMatrix(b) * a).norm(), 1e-15);
}

TEST(Geometry, DualQuaternionRoundTripAndOrthogonality) {
  Rng rng(4);
  for (int k = 0; k < 100; ++k) {
    const Pose T = RandomPose(rng, kPi, 2.0);
    const DualQuat dq = DualQuatFromPose(T);
    EXPECT_NEAR(dq.real.dot(dq.dual), 0.0, 1e-15);
    EXPECT_TRUE(testing::PosesNear(PoseFromDualQuat(dq), T, 1e-14, 1e-14));
    EXPECT_TRUE(testing::PosesNear(PoseFromDualQuat(-dq), T, 1e-14, 1e-14));
  }
}

TEST(Geometry, RotationCheckNamesTheFailure) {
  std::string why;
  EXPECT_TRUE(IsRotationMatrix(Eigen::Matrix3d::Identity(), 1e-6, &why));
  EXPECT_FALSE(IsRotationMatrix(2.0 * Eigen::Matrix3d::Identity(), 1e-6, &why));
  EXPECT_NE(why.find("orthonormal"), std::string::npos);
  EXPECT_FALSE(IsRotationMatrix(Eigen::Vector3d(1, 1, -1).asDiagonal(), 1e-6, &why));
  EXPECT_NE(why.find("determinant"), std::string::npos);
}

}  // namespace
}  // namespace handeye
