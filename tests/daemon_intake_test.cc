// The daemon's intake of data as real controllers send it (issue 12): rounded rotations are
// repaired and reported in the session and the calibration; beyond --pose-tolerance they are
// refused with their path; a length-unit mistake leaves the session `inconsistent` with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <vector>

#include "daemon_fixture.h"
#include "rounded_json.h"
#include "solver/calibrate.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

const char* ConfigurationJsonName(Configuration c) {
  return c == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
}

class DaemonIntakeTest : public SharedDaemonTest<::testing::TestWithParam<Configuration>> {
 protected:
  static std::string NewSession(Configuration configuration) {
    return daemon_->CreateSession({{"name", "intake"},
                                   {"configuration", ConfigurationJsonName(configuration)},
                                   {"solver", {{"method", "idq"}, {"translation_norm", "l2"}}}});
  }
  static SimulatedRun Run(Configuration configuration, std::uint64_t seed) {
    Rng rng(seed);
    return SimulateRun(RealisticCellScenario(configuration, 12), rng);
  }
  // Polls the session until its state is `state` (10 s at most); returns the last document.
  static json WaitForState(const std::string& id, const std::string& state) {
    json doc;
    for (int k = 0; k < 2000; ++k) {
      doc = daemon_->Get("/v1/sessions/" + id).doc;
      if (doc.value("state", "") == state) break;
      std::this_thread::sleep_for(5ms);
    }
    return doc;
  }
};

TEST_P(DaemonIntakeTest, RoundedPosesAreRepairedAndReported) {
  const SimulatedRun run = Run(GetParam(), 11);
  const std::string id = NewSession(GetParam());
  json pairs = json::array();
  const PoseForm forms[] = {PoseForm::kMatrix, PoseForm::kQuaternionWxyz, PoseForm::kAbb};
  for (std::size_t k = 0; k < run.pairs.size(); ++k) {
    pairs.push_back(Rounded(PairJson(run.pairs[k], forms[k % 3]), 4));
  }
  const HttpReply posted = daemon_->Post("/v1/sessions/" + id + "/poses", {{"pairs", pairs}});
  ASSERT_EQ(posted.status, 201) << posted.body;
  const HttpReply calibration = daemon_->WaitForCalibration(id, 12);
  ASSERT_EQ(calibration.status, 200) << calibration.body;
  const json& repaired = calibration.doc["diagnostics"]["repaired_poses"];
  EXPECT_GE(repaired["count"].get<int>(), 12) << repaired;
  EXPECT_GT(repaired["max_deviation"].get<double>(), 1e-6);
  EXPECT_LT(repaired["max_deviation"].get<double>(), 1e-3);
  const std::string warnings = calibration.doc["diagnostics"]["warnings"].dump();
  EXPECT_NE(warnings.find("repaired onto the nearest rotation"), std::string::npos) << warnings;
  const json session = daemon_->Get("/v1/sessions/" + id).doc;
  EXPECT_EQ(session["diagnostics"]["repaired_poses"], repaired);
  EXPECT_NE(session["diagnostics"]["warnings"].dump().find("repaired"), std::string::npos);
  // Rounding to 1e-4 m and 1e-4 per rotation entry moves X by far less than the cell's noise.
  EXPECT_TRUE(
      PosesNear(PoseFromMatrixJson(calibration.doc["X"]["matrix"]), run.X, DegToRad(0.5), 5e-3));
}

TEST_P(DaemonIntakeTest, BeyondTheToleranceIsRefusedNamingThePath) {
  const SimulatedRun run = Run(GetParam(), 12);
  const std::string id = NewSession(GetParam());
  json pair = PairJson(run.pairs[0], PoseForm::kQuaternionWxyz);
  pair["camera"]["quaternion_wxyz"][0] = pair["camera"]["quaternion_wxyz"][0].get<double>() + 5e-3;
  const HttpReply refused = daemon_->Post("/v1/sessions/" + id + "/poses", {{"pairs", {pair}}});
  ASSERT_TRUE(refused.IsProblem(422)) << refused.body;
  EXPECT_EQ(refused.doc["errors"][0]["path"], "/pairs/0/camera/quaternion_wxyz") << refused.body;
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id).doc["pose_count"], 0);

  // A daemon started with a larger --pose-tolerance takes it.
  Daemon lenient;
  ASSERT_TRUE(lenient.Start({"--durability", "normal", "--pose-tolerance", "1e-2"}));
  const std::string lenient_id =
      lenient.CreateSession({{"configuration", ConfigurationJsonName(GetParam())}});
  EXPECT_EQ(lenient.Post("/v1/sessions/" + lenient_id + "/poses", pair).status, 201);
  EXPECT_EQ(lenient.Stop(SIGTERM), 0);
}

TEST_P(DaemonIntakeTest, UnitMistakeMakesTheSessionInconsistent) {
  const SimulatedRun run = Run(GetParam(), 13);
  const std::string id = NewSession(GetParam());
  json pairs = json::array();
  for (const PosePair& p : run.pairs) {
    json pair = PairJson(p, PoseForm::kQuaternionWxyz);
    for (json& v : pair["camera"]["translation"]) v = v.get<double>() * 1e3;  // mm, undeclared
    pairs.push_back(pair);
  }
  ASSERT_EQ(daemon_->Post("/v1/sessions/" + id + "/poses", {{"pairs", pairs}}).status, 201);
  const json session = WaitForState(id, "inconsistent");
  ASSERT_EQ(session["state"], "inconsistent") << session.dump();
  EXPECT_NE(session["state_reason"].get<std::string>().find(
                "camera translations look like millimetres while the robot's are metres"),
            std::string::npos)
      << session["state_reason"];
  const HttpReply solve = daemon_->Post("/v1/sessions/" + id + "/solve", json::object());
  ASSERT_TRUE(solve.IsProblem(409)) << solve.body;
  EXPECT_NE(solve.doc["type"].get<std::string>().find("inconsistent"), std::string::npos);
  EXPECT_TRUE(daemon_->Get("/v1/sessions/" + id + "/calibration").IsProblem(409));
}

// The numbers after "data: [" of an OpenCV matrix node `name`, row by row.
std::vector<double> OpenCvData(const std::string& yaml, const std::string& name) {
  std::vector<double> values;
  const std::size_t node = yaml.find("\n" + name + ": !!opencv-matrix");
  if (node == std::string::npos) return values;
  const std::size_t open = yaml.find("data: [", node), close = yaml.find(']', open);
  std::istringstream numbers(yaml.substr(open + 7, close - open - 7));
  std::string item;
  while (std::getline(numbers, item, ',')) values.push_back(std::stod(item));
  return values;
}

// The per-motion rows the daemon forms again on request (it stores none) are the rows an
// in-process solve of the same pairs with the same (default) settings writes.
void ExpectRowsOfAnInProcessSolve(const json& rows, const SimulatedRun& run,
                                  Configuration configuration) {
  CalibrationOptions options;
  options.configuration = configuration;
  const Result<Calibration> solved = Calibrate(run.pairs, options);
  ASSERT_TRUE(solved) << solved.error().message;
  const std::vector<MotionResidual>& written = solved->residuals.per_motion;
  ASSERT_EQ(rows.size(), written.size());
  for (std::size_t k = 0; k < written.size(); ++k) {
    EXPECT_EQ(rows[k]["i"], written[k].i) << k;
    EXPECT_EQ(rows[k]["j"], written[k].j) << k;
    const double rotation = written[k].rotation_deg, translation = written[k].translation_m;
    EXPECT_NEAR(rows[k]["rotation_deg"].get<double>(), rotation, 1e-9 * rotation + 1e-12) << k;
    EXPECT_NEAR(rows[k]["translation"].get<double>(), translation, 1e-9 * translation + 1e-12) << k;
  }
}

TEST_P(DaemonIntakeTest, CalibrationIsLeanByDefaultAndExportsWithItsContentType) {
  const SimulatedRun run = Run(GetParam(), 14);
  const std::string id = daemon_->CreateSession(
      {{"configuration", ConfigurationJsonName(GetParam())},
       {"frames", {{"base", "cell_base"}, {"flange", "flange"}, {"camera", "wrist_cam"}}}});
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id).doc["frames"]["camera"], "wrist_cam");
  json pairs = json::array();
  for (const PosePair& p : run.pairs) pairs.push_back(PairJson(p));
  ASSERT_EQ(daemon_->Post("/v1/sessions/" + id + "/poses", {{"pairs", pairs}}).status, 201);
  const HttpReply lean = daemon_->WaitForCalibration(id, 12);
  ASSERT_EQ(lean.status, 200) << lean.body;
  EXPECT_FALSE(lean.doc["residuals"].contains("per_motion"));
  EXPECT_EQ(lean.doc["residuals"]["per_pose"].size(), 12u);
  const std::string base = "/v1/sessions/" + id + "/calibration";
  const HttpReply full = daemon_->Get(base + "?include=motions");
  ASSERT_EQ(full.status, 200);
  EXPECT_EQ(full.doc["residuals"]["per_motion"].size(), full.doc["motions_used"].get<size_t>());
  ExpectRowsOfAnInProcessSolve(full.doc["residuals"]["per_motion"], run, GetParam());
  EXPECT_TRUE(daemon_->Get(base + "?include=everything").IsProblem(400));
  EXPECT_TRUE(daemon_->Get(base + "?format=pdf").IsProblem(400));
  const int solve = daemon_->Get("/v1/sessions/" + id).doc["latest_solve"]["number"].get<int>();
  const std::string solve_path = "/v1/sessions/" + id + "/solves/" + std::to_string(solve);
  EXPECT_FALSE(daemon_->Get(solve_path).doc["calibration"]["residuals"].contains("per_motion"));
  EXPECT_EQ(
      daemon_->Get(solve_path + "?include=motions").doc["calibration"]["residuals"]["per_motion"],
      full.doc["residuals"]["per_motion"]);

  const char* parent = GetParam() == Configuration::kEyeInHand ? "flange" : "cell_base";
  const HttpReply opencv = daemon_->Get(base + "?format=opencv");
  ASSERT_EQ(opencv.status, 200);
  EXPECT_EQ(opencv.Header("Content-Type"), "application/yaml");
  const std::vector<double> X = OpenCvData(opencv.body, "X");
  ASSERT_EQ(X.size(), 16u) << opencv.body;
  for (int k = 0; k < 16; ++k) {
    EXPECT_NEAR(X[k], lean.doc["X"]["matrix"][k / 4][k % 4].get<double>(), 1e-9) << k;
  }
  const HttpReply ros = daemon_->Get(base + "?format=ros");
  EXPECT_EQ(ros.Header("Content-Type"), "application/yaml");
  EXPECT_NE(ros.body.find(std::string("parent_frame: ") + parent + "\n"), std::string::npos);
  EXPECT_NE(ros.body.find("child_frame: wrist_cam\n"), std::string::npos) << ros.body;
  const HttpReply urdf = daemon_->Get(base + "?format=urdf");
  EXPECT_EQ(urdf.Header("Content-Type"), "application/xml");
  EXPECT_NE(urdf.body.find(std::string("<parent link=\"") + parent + "\"/>"), std::string::npos)
      << urdf.body;
  const HttpReply summary = daemon_->Get(base + "?format=summary");
  EXPECT_EQ(summary.Header("Content-Type"), "text/plain; charset=utf-8");
  EXPECT_NE(summary.body.find(std::string("X = T_") + parent + "_wrist_cam"), std::string::npos)
      << summary.body;
}

TEST(DaemonVersionTest, VersionPrintsTheProjectVersion) {
  const std::string command = DaemonBinary() + " --version 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buffer[256] = {};
  const std::string output = std::fgets(buffer, sizeof buffer, pipe) ? buffer : "";
  EXPECT_EQ(pclose(pipe), 0);
  EXPECT_EQ(output, std::string("handeyed ") + HANDEYE_VERSION + "\n");
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, DaemonIntakeTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         ConfigurationName());

}  // namespace
}  // namespace handeye::testing
