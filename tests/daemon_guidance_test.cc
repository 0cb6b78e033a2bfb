// Guidance over HTTP (issue 15): the session's guidance settings, verifications (201, stored,
// listed, never solved on) and the drift state with its /metrics gauge, in both configurations.
#include <gtest/gtest.h>

#include <memory>

#include "daemon_fixture.h"
#include "guided_cell.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

class DaemonGuidanceTest : public ::testing::TestWithParam<Configuration> {
 protected:
  static void SetUpTestSuite() {
    daemon_ = std::make_unique<Daemon>();
    ASSERT_TRUE(daemon_->Start({"--durability", "normal"}));
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(daemon_->Stop(SIGTERM), 0) << daemon_->Log();
    daemon_.reset();
  }
  static std::string Path(const std::string& id, const std::string& rest = "") {
    return "/v1/sessions/" + id + rest;
  }
  static const char* ConfigurationJson(Configuration c) {
    return c == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
  }
  static inline std::unique_ptr<Daemon> daemon_;
};

TEST_P(DaemonGuidanceTest, SettingsAreValidatedAndShown) {
  const HttpReply bad = daemon_->Post(
      "/v1/sessions",
      {{"configuration", ConfigurationJson(GetParam())}, {"view", {{"max_tilt_deg", 100}}}});
  ASSERT_TRUE(bad.IsProblem(422)) << bad.body;
  EXPECT_EQ(bad.doc["errors"][0]["path"], "/view/max_tilt_deg");
  const HttpReply bad_format = daemon_->Post(
      "/v1/sessions", {{"configuration", ConfigurationJson(GetParam())}, {"robot_format", "abc"}});
  ASSERT_TRUE(bad_format.IsProblem(422));
  EXPECT_EQ(bad_format.doc["errors"][0]["path"], "/robot_format");

  const std::string id =
      daemon_->CreateSession({{"configuration", ConfigurationJson(GetParam())},
                              {"units", {{"length", "mm"}, {"angle", "deg"}}},
                              {"target", {{"rotation_deg", 0.05}, {"translation", 0.5}}},
                              {"view", {{"max_off_axis_deg", 15}, {"distance", {300, 500}}}},
                              {"workspace", {{"min", {-800, -800, 0}}, {"max", {800, 800, 1200}}}},
                              {"robot_format", "kuka"},
                              {"verification_alpha", 0.02}});
  const json doc = daemon_->Get(Path(id)).doc;
  EXPECT_EQ(doc["target"], json({{"rotation_deg", 0.05}, {"translation", 0.5}}));
  EXPECT_EQ(doc["view"]["max_off_axis_deg"], 15);
  EXPECT_EQ(doc["view"]["max_tilt_deg"], 40);
  EXPECT_EQ(doc["view"]["distance"], json({300, 500}));
  EXPECT_EQ(doc["workspace"]["max"], json({800, 800, 1200}));
  EXPECT_EQ(doc["robot_format"], "kuka");
  EXPECT_EQ(doc["verification_alpha"], 0.02);
  EXPECT_EQ(doc["drift"], json({{"state", "none"}, {"since", nullptr}}));
}

TEST_P(DaemonGuidanceTest, VerificationsTestTheSolveAndTrackDrift) {
  GuidedCell cell = MakeGuidedCell(GetParam(), 42);
  const std::string id = daemon_->CreateSession({{"configuration", ConfigurationJson(GetParam())}});
  const auto verify = [&](const PosePair& pair) {
    return daemon_->Post(Path(id, "/verifications"), PairJson(pair));
  };
  EXPECT_TRUE(verify(cell.Measure(cell.RandomViewRobot(), 0)).IsProblem(409));

  json pairs = json::array();
  for (int k = 0; k < 20; ++k) pairs.push_back(PairJson(cell.Measure(cell.RandomViewRobot(), k)));
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), {{"pairs", pairs}}).status, 201);
  ASSERT_EQ(daemon_->WaitForCalibration(id, 20).status, 200);

  const HttpReply good = verify(cell.Measure(cell.RandomViewRobot(), 0));
  ASSERT_EQ(good.status, 201) << good.body;
  EXPECT_EQ(good.doc["index"], 0);
  EXPECT_EQ(good.doc["solve_number"], 1);
  for (const char* key : {"rotation_deg", "translation", "mahalanobis", "p_value"}) {
    EXPECT_TRUE(good.doc[key].is_number()) << key;
  }
  EXPECT_LT(good.doc["rotation_deg"].get<double>(), 1.0);
  EXPECT_LT(good.doc["translation"].get<double>(), 0.01);  // metres: the session's unit
  // A well-calibrated cell; one pair in a hundred may fail at 1 %: the seed is fixed.
  EXPECT_EQ(good.doc["verdict"], "consistent") << good.body;
  EXPECT_EQ(daemon_->Get(Path(id)).doc["drift"]["state"], "none");

  cell.X = cell.X * MakePose(RotationFromRotationVector(Eigen::Vector3d(0, 0, DegToRad(0.5))),
                             Eigen::Vector3d(3e-3, 0, 0));
  const HttpReply first = verify(cell.Measure(cell.RandomViewRobot(), 0));
  ASSERT_EQ(first.status, 201);
  EXPECT_EQ(first.doc["verdict"], "drifted") << first.body;
  EXPECT_LT(first.doc["p_value"].get<double>(), 0.01);
  EXPECT_EQ(daemon_->Get(Path(id)).doc["drift"]["state"], "suspected");
  ASSERT_EQ(verify(cell.Measure(cell.RandomViewRobot(), 0)).doc["verdict"], "drifted");
  const json drift = daemon_->Get(Path(id)).doc["drift"];
  EXPECT_EQ(drift["state"], "drifted");
  EXPECT_TRUE(drift["since"].is_string());
  EXPECT_NE(daemon_->Get("/metrics").body.find("handeye_session_drifted{session=\"" + id + "\"} 1"),
            std::string::npos);

  // Stored, listed in pages, never solved on.
  const HttpReply page = daemon_->Get(Path(id, "/verifications?limit=2"));
  ASSERT_EQ(page.status, 200);
  ASSERT_EQ(page.doc["verifications"].size(), 2u);
  EXPECT_EQ(page.doc["verifications"][1]["verdict"], "drifted");
  EXPECT_TRUE(page.doc["verifications"][0]["robot"].is_object());
  const HttpReply rest = daemon_->Get(
      Path(id, "/verifications?limit=2&cursor=" + page.doc["next_cursor"].get<std::string>()));
  ASSERT_EQ(rest.doc["verifications"].size(), 1u);
  EXPECT_EQ(daemon_->Get(Path(id)).doc["pose_count"], 20);

  // A new solve (a recalibration) starts the drift state afresh.
  ASSERT_EQ(daemon_->Post(Path(id, "/solve"), json::object()).status, 200);
  EXPECT_EQ(daemon_->Get(Path(id)).doc["drift"]["state"], "none");
  EXPECT_EQ(daemon_->Get("/metrics").body.find("handeye_session_drifted{session=\"" + id + "\"}"),
            std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Configurations, DaemonGuidanceTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         ConfigurationName());

}  // namespace
}  // namespace handeye::testing
