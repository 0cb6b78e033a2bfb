// `handeye solve` end to end (in-process): every pose form and both configurations give the truth
// on noise-free data; exit statuses 0 / 2 / 3 with messages that say why.
#include "tools/solve_command.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rounded_json.h"
#include "solver/motion_selection.h"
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

CommandRun RunSolve(const std::string& input, const SolveCommandOptions& options = {}) {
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

// Beyond kAllPairsMaxStops stops (issue 18) the CLI, like the daemon, solves on the informative
// selection of at most kPartnersPerStop motions per stop (330 stops: not 54,285 all-pairs motions)
// as the default, not as a fallback: no warning, the pairing still "all".
TEST(SolveCommand, ManyStopsAreSolvedOnSelectedMotionsLikeTheDaemon) {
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
  EXPECT_LE(result.document["motion_count"].get<int>(), kPartnersPerStop * 330);
  EXPECT_GT(result.document["motion_count"].get<int>(), 330);
  EXPECT_EQ(result.document["pairing"], "all");
  EXPECT_EQ(result.document["diagnostics"]["warnings"], json::array())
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

// `--warm-start`: the document of the solve before the last stop (in mm, read back in its own
// unit) starts the refinement; the X is the cold solve's. A file that is no calibration document
// exits 2 naming the field.
TEST(SolveCommand, WarmStartFromAnEarlierDocument) {
  Rng rng(12);
  const SimulatedRun run = SimulateRun(RealisticCellScenario(Configuration::kEyeToHand, 20), rng);
  const json dataset = DatasetDocument(run, Configuration::kEyeToHand, Matrix);
  json earlier_dataset = dataset;
  earlier_dataset["pairs"].erase(earlier_dataset["pairs"].size() - 1);
  // Solved in mm: the warm start reads each pose's and the noise model's own unit.
  const CommandRun earlier_mm = [&] {
    json mm = earlier_dataset;
    mm["units"] = {{"length", "mm"}};
    for (json& pair : mm["pairs"])
      for (const char* side : {"robot", "camera"})
        for (int r = 0; r < 3; ++r)
          pair[side]["matrix"][r][3] = pair[side]["matrix"][r][3].get<double>() * 1e3;
    return RunSolve(mm.dump());
  }();
  ASSERT_EQ(earlier_mm.status, 0) << earlier_mm.err;
  const std::string path = ::testing::TempDir() + "/warm_start_earlier.json";
  std::ofstream(path) << earlier_mm.document.dump();

  const CommandRun cold = RunSolve(dataset.dump());
  SolveCommandOptions options;
  options.warm_start = path;
  const CommandRun warm = RunSolve(dataset.dump(), options);
  ASSERT_EQ(warm.status, 0) << warm.err;
  EXPECT_EQ(cold.document["diagnostics"]["warm_start"], false);
  EXPECT_EQ(warm.document["diagnostics"]["warm_start"], true);
  EXPECT_TRUE(testing::PosesNear(PoseFromDocument(warm.document["X"]),
                                 PoseFromDocument(cold.document["X"]), 1e-6, 1e-6));

  std::ofstream(path) << dataset.dump();  // a dataset, not a calibration
  const CommandRun wrong = RunSolve(dataset.dump(), options);
  EXPECT_EQ(wrong.status, kExitBadInput);
  EXPECT_NE(wrong.err.find("--warm-start"), std::string::npos) << wrong.err;
  EXPECT_NE(wrong.err.find("/X: missing"), std::string::npos) << wrong.err;
  std::remove(path.c_str());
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

json ReadJsonFile(const std::string& path) {
  std::ifstream file(path);
  return json::parse(file);
}

// The bundled ETH set printed to 6 decimals (max |RᵀR - I| ≈ 1e-6): accepted, every rotation
// projected and the repair reported, X within what the rounding can move it.
TEST(SolveCommand, SixDecimalEthExampleIsRepairedAndReported) {
  const json full = ReadJsonFile(HANDEYE_EXAMPLES_DIR "/ethz_sr300_eye_in_hand.json");
  json rounded = full;
  rounded["pairs"] = testing::Rounded(full["pairs"], 6);
  for (json& pair : rounded["pairs"]) pair["timestamp"] = 0;
  SolveCommandOptions options;
  options.translation_norm = TranslationNorm::kL2;
  options.refine = false;
  const CommandRun exact = RunSolve(full.dump(), options);
  const CommandRun result = RunSolve(rounded.dump(), options);
  ASSERT_EQ(exact.status, 0) << exact.err;
  ASSERT_EQ(result.status, 0) << result.err;
  EXPECT_EQ(exact.document["diagnostics"]["repaired_poses"]["count"], 0);
  const json& repaired = result.document["diagnostics"]["repaired_poses"];
  EXPECT_GT(repaired["count"].get<int>(), 169) << repaired;  // robot and camera of most stops
  EXPECT_GT(repaired["max_deviation"].get<double>(), 5e-7);
  EXPECT_LT(repaired["max_deviation"].get<double>(), 1e-5);
  bool warned = false;
  for (const json& w : result.document["diagnostics"]["warnings"])
    warned = warned ||
             w.get<std::string>().find("repaired onto the nearest rotation") != std::string::npos;
  EXPECT_TRUE(warned) << result.document["diagnostics"];
  // Rounding by 5e-7 m and 1e-6 rad per entry over 169 stops moves X by far less than its noise.
  EXPECT_TRUE(testing::PosesNear(PoseFromDocument(result.document["X"]),
                                 PoseFromDocument(exact.document["X"]), 1e-4, 1e-4));
  // Beyond the tolerance: refused at the path, exit 2.
  options.pose_tolerance = 1e-7;
  const CommandRun strict = RunSolve(rounded.dump(), options);
  EXPECT_EQ(strict.status, kExitBadInput);
  EXPECT_NE(strict.err.find("/pairs/0/"), std::string::npos) << strict.err;
}

TEST(SolveCommand, MissingFileExitsTwoWithTheSystemsReason) {
  SolveCommandOptions options;
  options.input = "/nonexistent/dataset.json";
  const CommandRun result = RunSolve("", options);
  EXPECT_EQ(result.status, kExitBadInput);
  EXPECT_NE(result.err.find("/nonexistent/dataset.json"), std::string::npos);
  EXPECT_NE(result.err.find(std::strerror(ENOENT)), std::string::npos) << result.err;
}

TEST(SolveCommand, UnreadableFileExitsTwoWithTheSystemsReason) {
  if (geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  const std::string path = ::testing::TempDir() + "/unreadable.json";
  std::ofstream(path) << "{}";
  ASSERT_EQ(chmod(path.c_str(), 0), 0);
  SolveCommandOptions options;
  options.input = path;
  const CommandRun result = RunSolve("", options);
  EXPECT_EQ(result.status, kExitBadInput);
  EXPECT_NE(result.err.find(std::strerror(EACCES)), std::string::npos) << result.err;
}

// The binary itself: a directory used to abort (exit 134); --version prints the project's version.
int RunBinary(const std::string& arguments, std::string* output) {
  const std::string command =
      std::string(HANDEYE_BINARY_DIR) + "/tools/handeye " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[4096];
  output->clear();
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) *output += buffer;
  const int status = pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(SolveCommandBinary, DirectoryInputExitsTwoWithTheSystemsReason) {
  std::string output;
  EXPECT_EQ(RunBinary(std::string("solve ") + HANDEYE_EXAMPLES_DIR, &output), kExitBadInput);
  EXPECT_NE(output.find(std::strerror(EISDIR)), std::string::npos) << output;
}

TEST(SolveCommandBinary, VersionPrintsTheProjectVersion) {
  std::string output;
  EXPECT_EQ(RunBinary("--version", &output), 0);
  EXPECT_EQ(output, std::string("handeye ") + HANDEYE_VERSION + "\n");
}

// Camera translations in mm in a document declared in metres: refused, exit 3, the mistake named.
TEST(SolveCommand, UnitMistakeExitsThreeNamingTheLikelyMistake) {
  for (Configuration configuration : {Configuration::kEyeInHand, Configuration::kEyeToHand}) {
    Rng rng(8);
    const SimulatedRun run = SimulateRun(RealisticCellScenario(configuration), rng);
    json doc = DatasetDocument(run, configuration, QuaternionObject);
    for (json& pair : doc["pairs"])
      for (json& v : pair["camera"]["translation"]) v = v.get<double>() * 1e3;
    const CommandRun result = RunSolve(doc.dump());
    EXPECT_EQ(result.status, kExitDegenerate) << result.err;
    EXPECT_NE(result.err.find("camera translations look like millimetres while the robot's are "
                              "metres: declare units.length"),
              std::string::npos)
        << result.err;
  }
}

}  // namespace
}  // namespace handeye
