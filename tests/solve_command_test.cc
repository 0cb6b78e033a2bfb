// `handeye solve` end to end (in-process): every pose form and both configurations give the truth
// on noise-free data; exit statuses 0 / 2 / 3 with messages that say why.
#include "tools/solve_command.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "solver/pose_forms.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye {
namespace {

using nlohmann::json;

// One way of writing a pose in a dataset document.
using PoseWriter = json (*)(const Pose&, int stop);

json Matrix(const Pose& T, int) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
  return {{"matrix", rows}};
}
json Translation(const Pose& T, double scale = 1.0) {
  return {T.translation().x() * scale, T.translation().y() * scale, T.translation().z() * scale};
}
// Odd stops get the negated quaternion: a sign flip of the input must change nothing.
QuatWxyz SignFlipped(const Pose& T, int stop) {
  const QuatWxyz q = QuatFromRotation(T.linear());
  return stop % 2 ? QuatWxyz(-q) : q;
}
json QuaternionObject(const Pose& T, int stop) {
  const QuatWxyz q = SignFlipped(T, stop);
  return {{"translation", Translation(T)},
          {"quaternion", {{"w", q(0)}, {"x", q(1)}, {"y", q(2)}, {"z", q(3)}}}};
}
json QuaternionXyzwMillimetres(const Pose& T, int stop) {
  const QuatWxyz q = SignFlipped(T, stop);
  return {{"translation", Translation(T, 1e3)},
          {"quaternion_xyzw", {q(1), q(2), q(3), q(0)}},
          {"length_unit", "mm"}};
}
json RotationVectorDegrees(const Pose& T, int) {
  const Eigen::Vector3d v = RadToDeg(1.0) * RotationVectorFromRotation(T.linear());
  return {{"translation", Translation(T)},
          {"rotation_vector", {v.x(), v.y(), v.z()}},
          {"angle_unit", "deg"}};
}
json EulerExtrinsicXyz(const Pose& T, int) {
  const EulerSequence seq = *ParseEulerSequence("xyz");
  const Eigen::Vector3d a = EulerFromRotation(seq, T.linear());
  return {{"translation", Translation(T)},
          {"euler", {{"sequence", "xyz"}, {"angles", {a.x(), a.y(), a.z()}}}}};
}
template <VendorFormat F>
json Vendor(const Pose& T, int) {
  return {{"format", VendorFormatName(F)}, {"values", VendorValuesFromPose(F, T)}};
}

struct FormCase {
  const char* name;
  PoseWriter write;
};
const FormCase kForms[] = {{"matrix", Matrix},
                           {"quaternion", QuaternionObject},
                           {"quaternion_xyzw_mm", QuaternionXyzwMillimetres},
                           {"rotation_vector_deg", RotationVectorDegrees},
                           {"euler_xyz", EulerExtrinsicXyz},
                           {"ur", Vendor<VendorFormat::kUr>},
                           {"kuka", Vendor<VendorFormat::kKuka>},
                           {"abb", Vendor<VendorFormat::kAbb>},
                           {"fanuc", Vendor<VendorFormat::kFanuc>},
                           {"yaskawa", Vendor<VendorFormat::kYaskawa>}};

json DatasetDocument(const SimulatedRun& run, Configuration configuration, PoseWriter write) {
  json pairs = json::array();
  for (const PosePair& p : run.pairs) {
    pairs.push_back({{"id", "stop-" + std::to_string(p.index)},
                     {"robot", write(p.T_base_flange, p.index)},
                     {"camera", write(p.T_cam_target, p.index)}});
  }
  return {
      {"configuration", configuration == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand"},
      {"pairs", pairs}};
}

struct CommandRun {
  int status;
  json document;  // null unless status 0
  std::string err;
};

CommandRun RunSolve(const std::string& input, SolveCommandOptions options = {}) {
  std::istringstream in(input);
  std::ostringstream out, err;
  const int status = RunSolveCommand(options, in, out, err);
  return {status, status == 0 ? json::parse(out.str()) : json(), err.str()};
}

Pose PoseFromDocument(const json& j) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = j.at("matrix").at(r).at(c).get<double>();
  return T;
}

class EveryForm : public ::testing::TestWithParam<Configuration> {};

TEST_P(EveryForm, RecoversXFromEveryPoseForm) {
  Rng rng(21);
  RunScenario scenario;
  scenario.configuration = GetParam();
  scenario.stops = 8;
  scenario.max_tilt_deg = 150.0;  // relative rotations beyond 170°
  const SimulatedRun run = SimulateRun(scenario, rng);
  for (const FormCase& form : kForms) {
    for (Method method : {Method::kIdq, Method::kCdq, Method::kTsaiLenz, Method::kParkMartin}) {
      SolveCommandOptions options;
      options.method = method;
      const CommandRun result =
          RunSolve(DatasetDocument(run, GetParam(), form.write).dump(), options);
      ASSERT_EQ(result.status, 0) << form.name << ": " << result.err;
      EXPECT_TRUE(testing::PosesNear(PoseFromDocument(result.document["X"]), run.X, 1e-8, 1e-8))
          << form.name << " " << MethodName(method);
      EXPECT_EQ(result.document["pose_count"], 8);
      EXPECT_EQ(result.document["residuals"]["per_pose"][3]["id"], "stop-3");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, EveryForm,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

// The daemon's cap on all-pairs motions (issue 11 item 9): 330 stops would form 54,285 motions
// (3,000 stops: 4.5 million, minutes and gigabytes); the CLI solves on consecutive pairs, as the
// daemon does, and says so.
TEST(SolveCommand, ManyStopsAreSolvedOnConsecutivePairsLikeTheDaemon) {
  Rng rng(8);
  RunScenario scenario;
  scenario.stops = 330;
  const SimulatedRun run = SimulateRun(scenario, rng);
  SolveCommandOptions options;
  options.refine = false;
  options.translation_norm = TranslationNorm::kL2;
  const CommandRun result =
      RunSolve(DatasetDocument(run, Configuration::kEyeInHand, Matrix).dump(), options);
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.document["motion_count"], 329);
  EXPECT_NE(result.document["diagnostics"]["warnings"].dump().find("consecutive pairs"),
            std::string::npos)
      << result.document["diagnostics"]["warnings"];
  EXPECT_TRUE(testing::PosesNear(PoseFromDocument(result.document["X"]), run.X, 1e-8, 1e-8));
}

TEST(SolveCommand, OutputLengthsFollowTheDocumentUnit) {
  Rng rng(4);
  const SimulatedRun run = SimulateRun({}, rng);
  json doc = DatasetDocument(run, Configuration::kEyeInHand, Matrix);
  doc["units"] = {{"length", "mm"}};
  for (json& pair : doc["pairs"])
    for (const char* side : {"robot", "camera"})
      for (int r = 0; r < 3; ++r)
        pair[side]["matrix"][r][3] = pair[side]["matrix"][r][3].get<double>() * 1e3;
  const CommandRun result = RunSolve(doc.dump());
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(result.document["X"]["length_unit"], "mm");
  EXPECT_EQ(result.document["residuals"]["translation"]["unit"], "mm");
  EXPECT_NEAR(result.document["X"]["translation"][0].get<double>(), run.X.translation().x() * 1e3,
              1e-6);
}

struct BadInput {
  const char* name;
  std::string document;
  const char* expected_in_message;
};

TEST(SolveCommand, MalformedInputExitsTwoAndNamesTheField) {
  Rng rng(5);
  const SimulatedRun run = SimulateRun({}, rng);
  json good = DatasetDocument(run, Configuration::kEyeInHand, Matrix);
  json non_orthonormal = good;
  non_orthonormal["pairs"][2]["robot"]["matrix"][0][0] = 1.5;
  json unknown_field = good;
  unknown_field["pairs"][1]["camera"]["colour"] = "red";
  json bad_configuration = good;
  bad_configuration["configuration"] = "eye_on_hand";
  const BadInput cases[] = {
      {"syntax", "{\"configuration\": ", "JSON"},
      {"not orthonormal", non_orthonormal.dump(), "/pairs/2/robot/matrix"},
      {"unknown field", unknown_field.dump(), "/pairs/1/camera"},
      {"configuration", bad_configuration.dump(), "/configuration"},
      {"nan",
       "{\"configuration\":\"eye_in_hand\",\"pairs\":[{\"robot\":{\"translation\":[NaN,0,0],"
       "\"rotation_vector\":[0,0,0]},\"camera\":{\"matrix\":[]}}]}",
       "JSON"},
      {"huge number",
       std::string(R"({"configuration":"eye_in_hand","pairs":[{"robot":)") +
           R"({"translation":[1e400,0,0],"rotation_vector":[0,0,0]},)" +
           R"("camera":{"translation":[0,0,0],"rotation_vector":[0,0,0]}}]})",
       "1e400"},  // the JSON parser itself rejects numbers beyond double range
  };
  for (const BadInput& c : cases) {
    const CommandRun result = RunSolve(c.document);
    EXPECT_EQ(result.status, kExitBadInput) << c.name;
    EXPECT_NE(result.err.find(c.expected_in_message), std::string::npos)
        << c.name << ": " << result.err;
  }
}

TEST(SolveCommand, DegenerateDataExitsThreeWithAReason) {
  Rng rng(6);
  SimulatedRun run = SimulateRun({}, rng);
  run.pairs.resize(2);
  const CommandRun result =
      RunSolve(DatasetDocument(run, Configuration::kEyeInHand, Matrix).dump());
  EXPECT_EQ(result.status, kExitDegenerate);
  EXPECT_NE(result.err.find("at least 3 stops"), std::string::npos) << result.err;
}

TEST(SolveCommand, MissingFileExitsTwo) {
  SolveCommandOptions options;
  options.input = "/nonexistent/dataset.json";
  const CommandRun result = RunSolve("", options);
  EXPECT_EQ(result.status, kExitBadInput);
  EXPECT_NE(result.err.find("/nonexistent/dataset.json"), std::string::npos);
}

}  // namespace
}  // namespace handeye
