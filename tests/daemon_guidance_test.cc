// Guidance over HTTP (issue 15): the session's guidance settings, verifications (201, stored,
// listed, never solved on) and the drift state with its /metrics gauge, in both configurations.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "daemon_fixture.h"
#include "guided_cell.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

class DaemonGuidanceTest : public SharedDaemonTest<::testing::TestWithParam<Configuration>> {
 protected:
  static std::string Path(const std::string& id, const std::string& rest = "") {
    return "/v1/sessions/" + id + rest;
  }
  static const char* ConfigurationJson(Configuration c) {
    return c == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
  }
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

// The first suggestion moves the robot; the target stays in view and the session converges.
TEST_P(DaemonGuidanceTest, SuggestionsLeadToTheTarget) {
  GuidedCell cell = MakeGuidedCell(GetParam(), 77);
  const std::string id =
      daemon_->CreateSession({{"configuration", ConfigurationJson(GetParam())},
                              {"units", {{"length", "mm"}, {"angle", "deg"}}},
                              {"robot_format", "ur"},
                              {"target", {{"rotation_deg", 0.08}, {"translation", 0.8}}}});
  EXPECT_TRUE(daemon_->Get(Path(id, "/suggestions")).IsProblem(409));
  EXPECT_TRUE(daemon_->Get(Path(id, "/suggestions?count=11")).IsProblem(400));
  std::vector<double> distances_m;  // camera to target at each posted stop
  const auto post = [&](const PosePair& pair) {
    distances_m.push_back(pair.T_cam_target.translation().norm());
    return daemon_->Post(Path(id, "/poses"), PairJson(pair, PoseForm::kMillimetreDegree));
  };
  ASSERT_EQ(post(cell.Measure(cell.RandomViewRobot(), 0)).status, 201);
  // One stop: the default plan around it.
  const HttpReply plan = daemon_->Get(Path(id, "/suggestions?count=4"));
  ASSERT_EQ(plan.status, 200) << plan.body;
  EXPECT_EQ(plan.doc["plan"], "default");
  EXPECT_EQ(plan.doc["suggestions"].size(), 4u);
  EXPECT_TRUE(plan.doc["current_uncertainty"].is_null());
  EXPECT_TRUE(plan.doc["suggestions"][0]["robot"]["ur"].is_array());
  EXPECT_TRUE(
      daemon_->Post(Path(id, "/suggestions"), {{"candidates", {{{"matrix", {}}}}}}).IsProblem(422));
  for (int k = 1; k < 3; ++k) ASSERT_EQ(post(cell.Measure(cell.RandomViewRobot(), k)).status, 201);
  ASSERT_EQ(daemon_->WaitForCalibration(id, 3).status, 200);

  const ViewSettings view;
  int stops = 3;
  json session;
  for (; stops < 60; ++stops) {
    const HttpReply reply = daemon_->Get(Path(id, "/suggestions"));
    ASSERT_EQ(reply.status, 200) << reply.body;
    session = daemon_->Get(Path(id)).doc;
    if (reply.doc["converged"].get<bool>()) break;
    // Before the target: how far it is, in stops.
    const std::string reason = session["readiness"]["reason"].get<std::string>();
    EXPECT_EQ(reason.rfind("about ", 0), 0u) << reason;
    EXPECT_NE(reason.find(" more stops to reach the target"), std::string::npos) << reason;
    EXPECT_FALSE(session["converged"].get<bool>());
    ASSERT_EQ(reply.doc["plan"], "ranked");
    ASSERT_EQ(reply.doc["suggestions"].size(), 3u);
    const json& best = reply.doc["suggestions"][0];
    const double sigma = best["predicted_uncertainty"]["rotation_deg"]["total"].get<double>();
    EXPECT_LE(sigma, reply.doc["current_uncertainty"]["rotation_deg"]["total"].get<double>());
    Pose G = PoseFromMatrixJson(best["robot"]["matrix"]);
    G.translation() *= 1e-3;  // mm
    const Pose C = PredictCamera(cell.configuration, cell.X, cell.Y, G);
    EXPECT_LE(ViewOf(C).off_axis_deg, view.max_off_axis_deg);
    EXPECT_LE(ViewOf(C).tilt_deg, view.max_tilt_deg);
    ASSERT_EQ(post(cell.Measure(G, stops)).status, 201);
    ASSERT_EQ(daemon_->WaitForCalibration(id, stops + 1).status, 200);
  }
  EXPECT_LT(stops, 60);
  EXPECT_TRUE(session["converged"].get<bool>()) << session.dump();
  EXPECT_EQ(session["state_reason"], "target reached after " + std::to_string(stops) + " stops");

  // The controller's own candidates: ranked, out-of-view ones left out.
  json candidates = json::array();
  // Well inside the view: near the axis, at the median distance of the stops (the centre of the
  // default distance window; the stops, and so their median, follow the session's suggestions).
  ViewSettings central;
  central.max_off_axis_deg = 5;
  central.max_tilt_deg = 10;
  std::nth_element(distances_m.begin(), distances_m.begin() + distances_m.size() / 2,
                   distances_m.end());
  const double median_m = distances_m[distances_m.size() / 2];
  const auto near_robot = [&] {
    return RobotForCamera(cell.configuration, cell.X, cell.Y,
                          SampleView(central, {median_m, median_m * 1.01}, 0.0, 1, cell.rng));
  };
  Pose far = near_robot();
  far.translation() += Eigen::Vector3d(0, 0, 2.0);  // 2 m away: the target out of range
  for (const Pose& G : {near_robot(), near_robot(), far}) {
    Pose mm = G;
    mm.translation() *= 1e3;
    candidates.push_back(PoseJson(mm, PoseForm::kMatrix));
  }
  const HttpReply ranked =
      daemon_->Post(Path(id, "/suggestions"), {{"candidates", candidates}, {"count", 5}});
  ASSERT_EQ(ranked.status, 200) << ranked.body;
  EXPECT_EQ(ranked.doc["suggestions"].size(), 2u);
  EXPECT_EQ(ranked.doc["out_of_view"], 1);
}

INSTANTIATE_TEST_SUITE_P(Configurations, DaemonGuidanceTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         ConfigurationName());

}  // namespace
}  // namespace handeye::testing
