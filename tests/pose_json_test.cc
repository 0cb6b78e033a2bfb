// Pose JSON (api/pose_json.h): one pose written in every accepted form parses back to itself, and
// each malformed input is rejected with the JSON pointer of the offending field and a clear reason.
#include "api/pose_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "rounded_json.h"
#include "solver/pose_forms.h"
#include "test_support.h"

namespace handeye {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A fixed "random" pose, far from identity and from any gimbal lock.
Pose TestPose() {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.8, 0.52).normalized();
  return MakePose(Eigen::AngleAxisd(2.2, axis).toRotationMatrix(), {0.412, -0.137, 0.925});
}

json Vec(const Eigen::Vector3d& v, double scale = 1.0) {
  return {v.x() * scale, v.y() * scale, v.z() * scale};
}

json MatrixJson(const Pose& T, double length_scale = 1.0) {
  json m = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) {
      row.push_back(T.matrix()(r, c) * (c == 3 && r < 3 ? length_scale : 1.0));
    }
    m.push_back(row);
  }
  return m;
}

json Euler(const char* sequence, const Pose& T, double angle_scale = 1.0) {
  const Eigen::Vector3d a = EulerFromRotation(*ParseEulerSequence(sequence), T.linear());
  return {{"sequence", sequence}, {"angles", Vec(a, angle_scale)}};
}

double MaxAbsDiff(const Pose& a, const Pose& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

struct GoodCase {
  std::string name;
  json pose;
  Units defaults;
};

std::vector<GoodCase> GoodCases() {
  const Pose T = TestPose();
  const Eigen::Vector3d t = T.translation();
  const QuatWxyz q = QuatFromRotation(T.linear());
  const Eigen::Vector3d rv = RotationVectorFromRotation(T.linear());
  const double deg = 180.0 / kPi;
  const Units mm_deg{LengthUnit::kMillimetre, AngleUnit::kDegree};
  std::vector<GoodCase> cases = {
      {"matrix", {{"matrix", MatrixJson(T)}}, {}},
      {"matrix_mm", {{"matrix", MatrixJson(T, 1e3)}, {"length_unit", "mm"}}, {}},
      {"matrix_session_mm", {{"matrix", MatrixJson(T, 1e3)}}, mm_deg},
      {"quaternion_object",
       {{"translation", Vec(t)},
        {"quaternion", {{"w", q(0)}, {"x", q(1)}, {"y", q(2)}, {"z", q(3)}}}},
       {}},
      {"quaternion_wxyz",
       {{"translation", Vec(t)}, {"quaternion_wxyz", {q(0), q(1), q(2), q(3)}}},
       {}},
      {"quaternion_xyzw",
       {{"translation", Vec(t)}, {"quaternion_xyzw", {q(1), q(2), q(3), q(0)}}},
       {}},
      {"quaternion_negated",
       {{"translation", Vec(t)}, {"quaternion_wxyz", {-q(0), -q(1), -q(2), -q(3)}}},
       {}},
      {"rotation_vector_rad", {{"translation", Vec(t)}, {"rotation_vector", Vec(rv)}}, {}},
      {"rotation_vector_deg",
       {{"translation", Vec(t)}, {"rotation_vector", Vec(rv, deg)}, {"angle_unit", "deg"}},
       {}},
      {"session_mm_deg", {{"translation", Vec(t, 1e3)}, {"rotation_vector", Vec(rv, deg)}}, mm_deg},
      {"pose_overrides_session",
       {{"translation", Vec(t)},
        {"rotation_vector", Vec(rv)},
        {"length_unit", "m"},
        {"angle_unit", "rad"}},
       mm_deg},
      {"translation_mm",
       {{"translation", Vec(t, 1e3)},
        {"quaternion_wxyz", {q(0), q(1), q(2), q(3)}},
        {"length_unit", "mm"}},
       {}},
      {"euler_deg",
       {{"translation", Vec(t)}, {"euler", Euler("ZYX", T, deg)}, {"angle_unit", "deg"}},
       {}},
  };
  for (const char* seq : {"ZYX", "XYZ", "xyz", "zyx", "YZX", "ZXZ", "zxz", "XYX", "yzy"}) {
    cases.push_back(
        {std::string("euler_") + seq, {{"translation", Vec(t)}, {"euler", Euler(seq, T)}}, {}});
  }
  for (VendorFormat f : kAllVendorFormats) {
    // Vendor formats fix their own units: session units must not matter.
    cases.push_back({"vendor_" + VendorFormatName(f),
                     {{"format", VendorFormatName(f)}, {"values", VendorValuesFromPose(f, T)}},
                     mm_deg});
  }
  return cases;
}

// gtest prints the parameter in test listings (and CTest test names): show the case name only.
void PrintTo(const GoodCase& c, std::ostream* os) { *os << c.name; }

class EveryFormTest : public ::testing::TestWithParam<GoodCase> {};

TEST_P(EveryFormTest, ParsesToTheSamePose) {
  const GoodCase& c = GetParam();
  auto parsed = ParsePose(c.pose, c.defaults, "/p");
  ASSERT_TRUE(parsed.ok()) << c.name << ": " << parsed.error().ToString();
  EXPECT_LT(MaxAbsDiff(*parsed, TestPose()), 1e-9) << c.name;
}

INSTANTIATE_TEST_SUITE_P(PoseForms, EveryFormTest, ::testing::ValuesIn(GoodCases()),
                         [](const auto& param_info) { return param_info.param.name; });

struct BadCase {
  std::string name;
  json pose;
  std::string path;     // relative to "/pairs/3/robot"
  std::string message;  // substring of the error message
  PoseParseOptions options = {};
};

std::vector<BadCase> BadCases() {
  const json t = {0.1, 0.2, 0.3};
  const json I = {{1, 0, 0, 0.1}, {0, 1, 0, 0.2}, {0, 0, 1, 0.3}, {0, 0, 0, 1}};
  json inf_entry = I;
  inf_entry[1][2] = kInf;
  json string_entry = I;
  string_entry[0][0] = "1";
  json scaled = I;
  scaled[0][0] = 1.001;
  json reflection = I;
  reflection[2][2] = -1;
  json bad_last_row = I;
  bad_last_row[3][2] = 1;
  json short_row = I;
  short_row[2] = {0, 0, 1};
  const json q_unit = {{"w", 1}, {"x", 0}, {"y", 0}, {"z", 0}};
  json q_string = q_unit;
  q_string["w"] = "1";
  json q_missing = q_unit;
  q_missing.erase("z");
  json q_extra = q_unit;
  q_extra["q"] = 0;
  return {
      {"nan_translation",
       {{"translation", {0, kNaN, 0}}, {"rotation_vector", {0, 0, 0}}},
       "/translation/1",
       "must be a finite number, got NaN"},
      {"inf_matrix",
       {{"matrix", inf_entry}},
       "/matrix/1/2",
       "must be a finite number, got infinity"},
      // What a parser that maps 1e400 to inf would hand over (nlohmann 3.11 rejects the text).
      {"huge_rotation_vector",
       {{"translation", t}, {"rotation_vector", {0, -kInf, 0}}},
       "/rotation_vector/1",
       "finite number"},
      {"string_in_matrix",
       {{"matrix", string_entry}},
       "/matrix/0/0",
       "must be a finite number, got string"},
      {"string_in_quaternion",
       {{"translation", t}, {"quaternion", q_string}},
       "/quaternion/w",
       "must be a finite number, got string"},
      {"bool_in_translation",
       {{"translation", {0, true, 0}}, {"rotation_vector", {0, 0, 0}}},
       "/translation/1",
       "got boolean"},
      {"null_translation",
       {{"translation", nullptr}, {"rotation_vector", {0, 0, 0}}},
       "/translation",
       "must be an array of 3 numbers, got null"},
      {"not_orthonormal", {{"matrix", scaled}}, "/matrix", "max |RᵀR - I| = "},
      {"reflection", {{"matrix", reflection}}, "/matrix", "a reflection, not a rotation"},
      {"bad_last_row", {{"matrix", bad_last_row}}, "/matrix/3/2", "last row must be [0, 0, 0, 1]"},
      {"three_rows", {{"matrix", {I[0], I[1], I[2]}}}, "/matrix", "expected 4 rows, got 3"},
      {"short_row", {{"matrix", short_row}}, "/matrix/2", "expected 4 numbers, got 3"},
      {"long_translation",
       {{"translation", {1, 2, 3, 4}}, {"rotation_vector", {0, 0, 0}}},
       "/translation",
       "expected 3 numbers, got 4"},
      {"short_wxyz",
       {{"translation", t}, {"quaternion_wxyz", {1, 0, 0}}},
       "/quaternion_wxyz",
       "expected 4 numbers, got 3"},
      {"short_euler",
       {{"translation", t}, {"euler", {{"sequence", "ZYX"}, {"angles", {1, 2}}}}},
       "/euler/angles",
       "expected 3 numbers, got 2"},
      {"non_unit_quaternion",
       {{"translation", t}, {"quaternion_xyzw", {0, 0, 0, 1.01}}},
       "/quaternion_xyzw",
       "not unit length"},
      {"zero_quaternion_normalized",
       {{"translation", t}, {"quaternion_wxyz", {0, 0, 0, 0}}},
       "/quaternion_wxyz",
       "zero length",
       {.normalize_quaternion = true}},
      {"two_rotations",
       {{"translation", t}, {"quaternion", q_unit}, {"rotation_vector", {0, 0, 0}}},
       "/rotation_vector",
       "more than one rotation field"},
      {"no_rotation", {{"translation", t}}, "", "missing rotation"},
      {"missing_translation", {{"quaternion", q_unit}}, "/translation", "is required"},
      {"matrix_and_translation",
       {{"matrix", I}, {"translation", t}},
       "/translation",
       "must not be given with 'matrix'"},
      {"quaternion_missing_z",
       {{"translation", t}, {"quaternion", q_missing}},
       "/quaternion/z",
       "is required"},
      {"quaternion_extra_key",
       {{"translation", t}, {"quaternion", q_extra}},
       "/quaternion/q",
       "unknown field 'q'"},
      {"unknown_field", {{"matrix", I}, {"foo", 1}}, "/foo", "unknown field 'foo'"},
      {"unknown_field_escaped", {{"matrix", I}, {"a/b", 1}}, "/a~1b", "unknown field 'a/b'"},
      {"unknown_format",
       {{"format", "staubli"}, {"values", {1, 2, 3, 4, 5, 6}}},
       "/format",
       "unknown format 'staubli'"},
      {"vendor_wrong_count",
       {{"format", "abb"}, {"values", {1, 2, 3, 4, 5, 6}}},
       "/values",
       "expected 7 numbers, got 6"},
      {"abb_non_unit",
       {{"format", "abb"}, {"values", {1, 2, 3, 2, 0, 0, 0}}},
       "/values",
       "not unit length"},
      {"vendor_with_unit",
       {{"format", "ur"}, {"values", {0, 0, 0, 0, 0, 0}}, {"length_unit", "mm"}},
       "/length_unit",
       "cannot be combined with 'format'"},
      {"values_without_format", {{"values", {0, 0, 0, 0, 0, 0}}}, "/format", "is required"},
      {"unknown_sequence",
       {{"translation", t}, {"euler", {{"sequence", "ZZY"}, {"angles", {0, 0, 0}}}}},
       "/euler/sequence",
       "unknown Euler sequence 'ZZY'"},
      {"unknown_length_unit",
       {{"matrix", I}, {"length_unit", "cm"}},
       "/length_unit",
       "unknown length unit 'cm'"},
      {"unknown_angle_unit",
       {{"translation", t}, {"rotation_vector", {0, 0, 0}}, {"angle_unit", "grad"}},
       "/angle_unit",
       "unknown angle unit 'grad'"},
      {"not_an_object", json::array({1, 2, 3}), "", "must be a pose object, got array"},
  };
}

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadPoseTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadPoseTest, NamesTheFieldAndTheReason) {
  const BadCase& c = GetParam();
  const std::string base = "/pairs/3/robot";
  auto parsed = ParsePose(c.pose, Units{}, base, c.options);
  ASSERT_FALSE(parsed.ok());
  const Error& e = parsed.error();
  EXPECT_EQ(e.code, ErrorCode::kInvalidInput);
  EXPECT_EQ(e.path, base + c.path) << e.message;
  EXPECT_NE(e.message.find(c.message), std::string::npos)
      << "'" << e.message << "' lacks '" << c.message << "'";
}

INSTANTIATE_TEST_SUITE_P(PoseErrors, BadPoseTest, ::testing::ValuesIn(BadCases()),
                         [](const auto& param_info) { return param_info.param.name; });

TEST(ParsePoseTest, NormalizeOptionAcceptsNonUnitQuaternion) {
  const json pose = {{"translation", {0, 0, 0}},
                     {"quaternion", {{"w", 2}, {"x", 0}, {"y", 0}, {"z", 2}}}};
  EXPECT_FALSE(ParsePose(pose, {}, "").ok());
  auto parsed = ParsePose(pose, {}, "", {.normalize_quaternion = true});
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString();
  EXPECT_LT((parsed->linear() - AxisRotation(2, kPi / 2)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ParsePoseTest, ToleranceAllowsTinyRoundingButNotMore) {
  const json pose = {{"translation", {0, 0, 0}}, {"quaternion_wxyz", {1 + 5e-7, 0, 0, 0}}};
  EXPECT_TRUE(ParsePose(pose, {}, "").ok());
  EXPECT_FALSE(ParsePose(pose, {}, "", {.tolerance = 1e-8}).ok());
}

TEST(PoseRepairTest, RoundedMatrixIsProjectedOntoTheNearestRotationAndReported) {
  const Pose T = TestPose();
  for (int decimals : {3, 4, 6}) {
    const json pose = {{"matrix", testing::Rounded(MatrixJson(T), decimals)}};
    Eigen::Matrix3d given;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) given(r, c) = pose["matrix"][r][c].get<double>();
    const double deviation =
        (given.transpose() * given - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    ASSERT_GT(deviation, kNegligiblePoseDeviation) << decimals;
    PoseRepairs repairs;
    auto parsed = ParsePose(pose, {}, "", {}, &repairs);
    ASSERT_TRUE(parsed.ok()) << decimals << ": " << parsed.error().ToString();
    const Eigen::Matrix3d R = parsed->linear();
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((R - T.linear()).cwiseAbs().maxCoeff(), std::pow(10.0, -decimals)) << decimals;
    EXPECT_EQ(repairs.count, 1);
    EXPECT_DOUBLE_EQ(repairs.max_deviation, deviation);
  }
}

TEST(PoseRepairTest, FullPrecisionPosesAreNotCountedAsRepairs) {
  PoseRepairs repairs;
  const Pose T = TestPose();
  ASSERT_TRUE(ParsePose({{"matrix", MatrixJson(T)}}, {}, "", {}, &repairs).ok());
  const QuatWxyz q = QuatFromRotation(T.linear());
  ASSERT_TRUE(ParsePose({{"translation", {0, 0, 0}}, {"quaternion_wxyz", {q(0), q(1), q(2), q(3)}}},
                        {}, "", {}, &repairs)
                  .ok());
  EXPECT_EQ(repairs.count, 0);
  EXPECT_EQ(PoseRepairWarning(repairs), "");
}

// The README's single-pair example: norm 0.9995.
TEST(PoseRepairTest, ReadmeQuaternionIsNormalisedAndReported) {
  const json pose = {{"translation", {0.021, -0.004, 0.398}},
                     {"quaternion_wxyz", {0.97, 0.02, 0.24, 0.01}}};
  PoseRepairs repairs;
  auto parsed = ParsePose(pose, {}, "/camera", {}, &repairs);
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString();
  const double norm = QuatWxyz(0.97, 0.02, 0.24, 0.01).norm();
  EXPECT_LT((parsed->linear() - RotationFromQuat(QuatWxyz(0.97, 0.02, 0.24, 0.01) / norm))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_EQ(repairs.count, 1);
  EXPECT_NEAR(repairs.max_deviation, 1.0 - norm, 1e-15);
  EXPECT_NE(PoseRepairWarning(repairs).find("1 pose was repaired"), std::string::npos);
}

TEST(PoseRepairTest, BeyondTheToleranceIsRefusedAtThePathAndTheSettingMovesTheLimit) {
  const json quaternion = {{"translation", {0, 0, 0}}, {"quaternion_wxyz", {1.0015, 0, 0, 0}}};
  auto refused = ParsePose(quaternion, {}, "/pairs/2/camera");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().path, "/pairs/2/camera/quaternion_wxyz");
  EXPECT_NE(refused.error().message.find("within 0.001 of 1"), std::string::npos)
      << refused.error().message;
  EXPECT_TRUE(ParsePose(quaternion, {}, "", {.tolerance = 2e-3}).ok());

  json matrix = MatrixJson(TestPose());
  matrix[0][0] = matrix[0][0].get<double>() + 2e-3;  // max |RᵀR - I| ≈ 2 |R00| 2e-3
  auto matrix_refused = ParsePose({{"matrix", matrix}}, {}, "/pairs/2/robot");
  ASSERT_FALSE(matrix_refused.ok());
  EXPECT_EQ(matrix_refused.error().path, "/pairs/2/robot/matrix");
  EXPECT_TRUE(ParsePose({{"matrix", matrix}}, {}, "", {.tolerance = 1e-2}).ok());
}

TEST(PoseRepairTest, NearOrthonormalReflectionIsRefused) {
  json matrix = MatrixJson(TestPose());
  for (int r = 0; r < 3; ++r) matrix[r][2] = -matrix[r][2].get<double>() + 1e-5;
  auto parsed = ParsePose({{"matrix", matrix}}, {}, "/robot");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().path, "/robot/matrix");
  EXPECT_NE(parsed.error().message.find("a reflection"), std::string::npos)
      << parsed.error().message;
}

TEST(PoseToJsonTest, ShapeUnitsAndRoundTrip) {
  const Pose T = TestPose();
  for (LengthUnit unit : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
    const json j = PoseToJson(T, unit);
    EXPECT_EQ(j["length_unit"], LengthUnitName(unit));
    const double scale = 1.0 / MetresPer(unit);
    EXPECT_NEAR(j["translation"][0].get<double>(), T.translation().x() * scale, 1e-12);
    EXPECT_NEAR(j["matrix"][2][3].get<double>(), T.translation().z() * scale, 1e-12);
    EXPECT_GE(j["quaternion"]["w"].get<double>(), 0.0);
    // Each rotation form of the output, fed back alone, gives T again.
    for (const char* rotation : {"matrix", "quaternion", "rotation_vector"}) {
      json pose = {{rotation, j[rotation]}, {"length_unit", j["length_unit"]}};
      if (std::string(rotation) != "matrix") pose["translation"] = j["translation"];
      auto parsed = ParsePose(pose, {}, "");
      ASSERT_TRUE(parsed.ok()) << rotation << ": " << parsed.error().ToString();
      EXPECT_LT(MaxAbsDiff(*parsed, T), 1e-12) << rotation;
    }
  }
}

TEST(VendorFormsJsonTest, EveryVendorMatchesPoseForms) {
  const Pose T = TestPose();
  const json j = VendorFormsJson(T);
  ASSERT_EQ(j.size(), kAllVendorFormats.size());
  for (VendorFormat f : kAllVendorFormats) {
    const std::vector<double> values = j.at(VendorFormatName(f)).get<std::vector<double>>();
    EXPECT_EQ(values, VendorValuesFromPose(f, T));
    auto parsed = ParsePose({{"format", VendorFormatName(f)}, {"values", values}}, {}, "");
    ASSERT_TRUE(parsed.ok());
    EXPECT_LT(MaxAbsDiff(*parsed, T), 1e-12);
  }
}

}  // namespace
}  // namespace handeye
