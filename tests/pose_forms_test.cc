// Euler sequences and vendor pose formats (solver/pose_forms.h): round trips over all 12
// sequences in both flavours, known closed forms, gimbal lock, and one hand-computed value per
// vendor format.
#include "solver/pose_forms.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "test_support.h"

namespace handeye {
namespace {

Eigen::Matrix3d Rx(double a) { return AxisRotation(0, a); }
Eigen::Matrix3d Ry(double a) { return AxisRotation(1, a); }
Eigen::Matrix3d Rz(double a) { return AxisRotation(2, a); }

double MaxAbsDiff(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return (A - B).cwiseAbs().maxCoeff();
}

EulerSequence Seq(const char* name) {
  auto s = ParseEulerSequence(name);
  EXPECT_TRUE(s.ok()) << name;
  return *s;
}

Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

TEST(EulerSequenceTest, ParsesAllTwelveInBothFlavours) {
  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& s : AllEulerSequences(intrinsic)) {
      auto parsed = ParseEulerSequence(s.Name());
      ASSERT_TRUE(parsed.ok()) << s.Name();
      EXPECT_EQ(*parsed, s);
      EXPECT_EQ(parsed->intrinsic, intrinsic);
    }
  }
  EXPECT_EQ(Seq("ZYX").Name(), "ZYX");
  EXPECT_EQ(Seq("xyz").Name(), "xyz");
}

TEST(EulerSequenceTest, RejectsBadNames) {
  for (const char* bad : {"", "ZY", "ZYXZ", "ZZX", "XYY", "ZyX", "abc", "XYW", "123"}) {
    auto parsed = ParseEulerSequence(bad);
    ASSERT_FALSE(parsed.ok()) << bad;
    EXPECT_NE(parsed.error().message.find("unknown Euler sequence"), std::string::npos);
  }
}

TEST(EulerTest, IntrinsicZyxIsRzRyRx) {
  const double a = 0.3, b = -0.7, c = 1.9;
  EXPECT_LT(MaxAbsDiff(RotationFromEuler(Seq("ZYX"), {a, b, c}), Rz(a) * Ry(b) * Rx(c)), 1e-15);
}

TEST(EulerTest, ExtrinsicXyzIsRzRyRxWithReversedAngles) {
  const double a = 0.3, b = -0.7, c = 1.9;
  EXPECT_LT(MaxAbsDiff(RotationFromEuler(Seq("xyz"), {a, b, c}), Rz(c) * Ry(b) * Rx(a)), 1e-15);
  EXPECT_LT(MaxAbsDiff(RotationFromEuler(Seq("xyz"), {a, b, c}),
                       RotationFromEuler(Seq("ZYX"), {c, b, a})),
            1e-15);
}

TEST(EulerTest, ProperEulerZxz) {
  const double a = 2.1, b = 0.4, c = -2.8;
  EXPECT_LT(MaxAbsDiff(RotationFromEuler(Seq("ZXZ"), {a, b, c}), Rz(a) * Rx(b) * Rz(c)), 1e-15);
  EXPECT_LT(MaxAbsDiff(RotationFromEuler(Seq("zxz"), {a, b, c}), Rz(c) * Rx(b) * Rz(a)), 1e-15);
  const Eigen::Vector3d back = EulerFromRotation(Seq("ZXZ"), Rz(a) * Rx(b) * Rz(c));
  EXPECT_NEAR(back[0], a, 1e-12);
  EXPECT_NEAR(back[1], b, 1e-12);
  EXPECT_NEAR(back[2], c, 1e-12);
}

TEST(EulerTest, RecoversAnglesInsideTheCanonicalRange) {
  const Eigen::Vector3d angles(0.5, -1.2, 3.0);  // middle angle within (-pi/2, pi/2)
  for (const char* name : {"XYZ", "ZYX", "yzx", "xzy"}) {
    const Eigen::Vector3d back = EulerFromRotation(Seq(name), RotationFromEuler(Seq(name), angles));
    EXPECT_LT((back - angles).cwiseAbs().maxCoeff(), 1e-12) << name;
  }
}

// The property every caller relies on: RotationFromEuler(EulerFromRotation(R)) == R.
TEST(EulerTest, RoundTripForAllSequencesAndRandomRotations) {
  std::mt19937 rng(12345);
  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& s : AllEulerSequences(intrinsic)) {
      for (int trial = 0; trial < 500; ++trial) {
        const Eigen::Matrix3d R = RandomRotation(rng);
        const Eigen::Vector3d angles = EulerFromRotation(s, R);
        ASSERT_LT(MaxAbsDiff(RotationFromEuler(s, angles), R), 1e-12) << s.Name();
        const bool proper = s.axes[0] == s.axes[2];
        EXPECT_GE(angles[1], proper ? 0.0 : -kPi / 2) << s.Name();
        EXPECT_LE(angles[1], proper ? kPi : kPi / 2) << s.Name();
      }
    }
  }
}

// At and near gimbal lock the outer angles are not unique, but the rotation must still come back.
TEST(EulerTest, RoundTripAtAndNearGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (bool intrinsic : {true, false}) {
    for (const EulerSequence& s : AllEulerSequences(intrinsic)) {
      const bool proper = s.axes[0] == s.axes[2];
      const std::vector<double> locks =
          proper ? std::vector<double>{0.0, kPi} : std::vector<double>{kPi / 2, -kPi / 2};
      for (double lock : locks) {
        for (double offset : {0.0, 1e-15, -1e-13, 1e-10, -1e-7, 1e-4}) {
          const Eigen::Vector3d angles(u(rng), lock + offset, u(rng));
          const Eigen::Matrix3d R = RotationFromEuler(s, angles);
          const Eigen::Vector3d back = EulerFromRotation(s, R);
          ASSERT_TRUE(back.allFinite());
          EXPECT_LT(MaxAbsDiff(RotationFromEuler(s, back), R), 1e-12)
              << s.Name() << " middle " << lock << " + " << offset;
        }
      }
    }
  }
}

TEST(EulerTest, GimbalLockPutsEverythingIntoOneOuterAngle) {
  const Eigen::Matrix3d R = Rz(0.4) * Ry(kPi / 2) * Rx(0.25);  // only a - c is defined here
  const Eigen::Vector3d intrinsic = EulerFromRotation(Seq("ZYX"), R);
  EXPECT_NEAR(intrinsic[2], 0.0, 1e-12);  // the first rotation applied (Rx) gets 0
  const Eigen::Vector3d extrinsic = EulerFromRotation(Seq("xyz"), R);
  EXPECT_NEAR(extrinsic[0], 0.0, 1e-12);
  EXPECT_LT(MaxAbsDiff(RotationFromEuler(Seq("ZYX"), intrinsic), R), 1e-12);
}

TEST(VendorFormatTest, NamesAndCounts) {
  for (VendorFormat f : kAllVendorFormats) {
    auto parsed = ParseVendorFormat(VendorFormatName(f));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, f);
  }
  EXPECT_EQ(VendorValueCount(VendorFormat::kAbb), 7u);
  EXPECT_EQ(VendorValueCount(VendorFormat::kKuka), 6u);
  EXPECT_FALSE(ParseVendorFormat("KUKA").ok());
  EXPECT_FALSE(ParseVendorFormat("staubli").ok());
}

TEST(VendorFormatTest, RoundTripEveryFormat) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (VendorFormat f : kAllVendorFormats) {
    for (int trial = 0; trial < 200; ++trial) {
      const Pose T = MakePose(RandomRotation(rng), {u(rng), u(rng), u(rng)});
      const std::vector<double> values = VendorValuesFromPose(f, T);
      ASSERT_EQ(values.size(), VendorValueCount(f));
      const Pose back = PoseFromVendorValues(f, values);
      EXPECT_TRUE(testing::PosesNear(back, T, 1e-12, 1e-12)) << VendorFormatName(f);
    }
  }
}

struct KnownVendorValue {
  VendorFormat format;
  std::vector<double> values;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;  // metres
};

TEST(VendorFormatTest, HandComputedValues) {
  const double s = std::sqrt(0.5);
  const std::vector<KnownVendorValue> cases = {
      // UR: metres and a rotation vector: 90° about z.
      {VendorFormat::kUr, {0.1, 0.2, 0.3, 0, 0, kPi / 2}, Rz(kPi / 2), {0.1, 0.2, 0.3}},
      // KUKA A is about z: [100, 200, 300] mm, A = 90°.
      {VendorFormat::kKuka, {100, 200, 300, 90, 0, 0}, Rz(kPi / 2), {0.1, 0.2, 0.3}},
      // KUKA C is about x, applied first: A = 90°, C = 90° gives Rz(90°) Rx(90°).
      {VendorFormat::kKuka, {0, 0, 0, 90, 0, 90}, Rz(kPi / 2) * Rx(kPi / 2), {0, 0, 0}},
      // ABB: scalar-first quaternion (cos 45°, 0, 0, sin 45°) = 90° about z.
      {VendorFormat::kAbb, {100, -200, 5, s, 0, 0, s}, Rz(kPi / 2), {0.1, -0.2, 0.005}},
      // FANUC W about x, P about y, R about z: W = 90° alone is Rx(90°).
      {VendorFormat::kFanuc, {1, 2, 3, 90, 0, 0}, Rx(kPi / 2), {0.001, 0.002, 0.003}},
      // FANUC P = 30°, R = 90°: Rz(90°) Ry(30°).
      {VendorFormat::kFanuc, {0, 0, 0, 0, 30, 90}, Rz(kPi / 2) * Ry(kPi / 6), {0, 0, 0}},
      // Yaskawa Rx, Ry, Rz: Rz(Rz) Ry(Ry) Rx(Rx).
      {VendorFormat::kYaskawa,
       {0, 0, -1000, 10, 20, 30},
       Rz(DegToRad(30)) * Ry(DegToRad(20)) * Rx(DegToRad(10)),
       {0, 0, -1}},
  };
  for (const KnownVendorValue& c : cases) {
    const Pose T = PoseFromVendorValues(c.format, c.values);
    EXPECT_LT(MaxAbsDiff(T.linear(), c.R), 1e-15) << VendorFormatName(c.format);
    EXPECT_LT((T.translation() - c.t).cwiseAbs().maxCoeff(), 1e-15) << VendorFormatName(c.format);
    const std::vector<double> back = VendorValuesFromPose(c.format, T);
    for (std::size_t i = 0; i < back.size(); ++i) {
      EXPECT_NEAR(back[i], c.values[i], 1e-9) << VendorFormatName(c.format) << " value " << i;
    }
  }
}

TEST(VendorFormatTest, AbbQuaternionComesOutScalarNonNegative) {
  const Pose T =
      PoseFromVendorValues(VendorFormat::kAbb, std::vector<double>{0, 0, 0, -0.5, 0.5, 0.5, 0.5});
  const std::vector<double> v = VendorValuesFromPose(VendorFormat::kAbb, T);
  EXPECT_GE(v[3], 0.0);
  EXPECT_NEAR(v[3], 0.5, 1e-12);
  EXPECT_NEAR(v[4], -0.5, 1e-12);
}

}  // namespace
}  // namespace handeye
