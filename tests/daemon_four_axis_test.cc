// Four-axis (SCARA) sessions in the daemon (issue 14): readiness in four-axis mode, constraints in
// the session and the solve request, the observability of the served document. Both
// configurations, noise-free SCARA cells (solver/scara_simulation.h).
#include <gtest/gtest.h>

#include "daemon_fixture.h"
#include "daemon_poses.h"
#include "solver/scara_simulation.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

// The simulated cell's axis (flange z down): k_X = +z in X's parent frame.
const Eigen::Vector3d kAxisX(0, 0, 1);

std::string Path(const std::string& id, const std::string& rest = "") {
  return "/v1/sessions/" + id + rest;
}

const char* Name(Configuration configuration) {
  return configuration == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
}

json Batch(const SimulatedRun& run) {
  json pairs = json::array();
  for (const PosePair& p : run.pairs) pairs.push_back(PairJson(p));
  return {{"pairs", pairs}};
}

class DaemonFourAxis : public ::testing::TestWithParam<Configuration> {};

TEST_P(DaemonFourAxis, SessionConstraintCompletesXAndASolveRequestCanDropIt) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  Rng rng(31);
  ScaraScenario scenario;
  scenario.configuration = GetParam();
  scenario.stops = 8;
  const SimulatedRun run = SimulateScaraRun(scenario, rng);
  const double x_along = kAxisX.dot(run.X.translation());
  const std::string id =
      daemon.CreateSession({{"configuration", Name(GetParam())},
                            {"constraints", {{"x_translation_along_axis", x_along}}}});
  ASSERT_FALSE(id.empty());
  EXPECT_NEAR(daemon.Get(Path(id)).doc["constraints"]["x_translation_along_axis"].get<double>(),
              x_along, 1e-12);
  ASSERT_EQ(daemon.Post(Path(id, "/poses"), Batch(run)).status, 201);

  const HttpReply calibration = daemon.WaitForCalibration(id, scenario.stops);
  ASSERT_EQ(calibration.status, 200) << calibration.body;
  EXPECT_EQ(calibration.doc["observability"]["complete"], true) << calibration.body;
  EXPECT_TRUE(PosesNear(PoseFromMatrixJson(calibration.doc["X"]["matrix"]), run.X, 1e-7, 1e-7));
  const HttpReply session = daemon.Get(Path(id));
  EXPECT_EQ(session.doc["state"], "solved");
  EXPECT_EQ(session.doc["readiness"]["ready"], true);

  // Without the constraint: solved, the component named, the warning says how to fix it.
  const HttpReply bare = daemon.Post(Path(id, "/solve"), {{"constraints", json::object()}});
  ASSERT_EQ(bare.status, 200) << bare.body;
  EXPECT_EQ(bare.doc["observability"]["complete"], false);
  EXPECT_EQ(bare.doc["observability"]["unobservable"], json::array({"X.translation_along_axis"}));
  EXPECT_TRUE(bare.doc["uncertainty"]["translation"]["total"].is_null());
  bool fix_named = false;
  for (const json& w : bare.doc["diagnostics"]["warnings"]) {
    fix_named =
        fix_named || w.get<std::string>().find("x_translation_along_axis") != std::string::npos;
  }
  EXPECT_TRUE(fix_named) << bare.doc["diagnostics"].dump();
  const HttpReply solves = daemon.Get(Path(id, "/solves/2"));
  EXPECT_EQ(solves.doc["options"]["constraints"], json::object()) << solves.body;
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

TEST_P(DaemonFourAxis, OneHorizontalDirectionIsNotReadyWithAReason) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  Rng rng(32);
  ScaraScenario scenario;
  scenario.configuration = GetParam();
  scenario.stops = 6;
  scenario.translation_range_m = Eigen::Vector3d(0.15, 0.0, 0.05);
  const std::string id = daemon.CreateSession({{"configuration", Name(GetParam())}});
  ASSERT_EQ(daemon.Post(Path(id, "/poses"), Batch(SimulateScaraRun(scenario, rng))).status, 201);
  const HttpReply session = daemon.Get(Path(id));
  EXPECT_EQ(session.doc["readiness"]["ready"], false);
  EXPECT_NE(session.doc["readiness"]["reason"].get<std::string>().find(
                "move the robot in a second horizontal direction"),
            std::string::npos)
      << session.body;
  EXPECT_TRUE(daemon.Post(Path(id, "/solve"), json::object()).IsProblem(409));
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

TEST(DaemonFourAxisConstraints, BadConstraintsNameTheField) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  const HttpReply both = daemon.Post(
      "/v1/sessions",
      {{"configuration", "eye_in_hand"},
       {"constraints", {{"x_translation_along_axis", 0.1}, {"y_translation_along_axis", 0.2}}}});
  EXPECT_GE(both.status, 400);
  EXPECT_NE(both.body.find("/constraints/y_translation_along_axis"), std::string::npos)
      << both.body;
  const std::string id = daemon.CreateSession({{"configuration", "eye_in_hand"}});
  const HttpReply text =
      daemon.Post(Path(id, "/solve"), {{"constraints", {{"x_translation_along_axis", "a"}}}});
  EXPECT_GE(text.status, 400);
  EXPECT_NE(text.body.find("/constraints/x_translation_along_axis"), std::string::npos)
      << text.body;
  EXPECT_EQ(daemon.Get(Path(id)).doc["constraints"], json::object());
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, DaemonFourAxis,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         ConfigurationName());

}  // namespace
}  // namespace handeye::testing
