// Stream sessions over HTTP (issue 16): the robot's and the camera's samples posted on their own
// clocks, stored durably and idempotently, refused with the field and the reason, and solved in
// the background with the clock offset estimated - on the ETH robot arm's raw streams, posted as
// they were recorded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <vector>

#include "daemon_fixture.h"
#include "eth_streams.h"
#include "matrix_json.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

json SampleJson(double t_s, const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d t = pose.translation();
  return {{"t", t_s},
          {"pose",
           {{"translation", {t.x(), t.y(), t.z()}},
            {"quaternion", {{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}}}}}};
}

std::string Ndjson(const std::vector<TimedPose>& samples) {
  std::string body;
  for (const TimedPose& s : samples) body += SampleJson(s.t_s, s.pose).dump() + "\n";
  return body;
}

Pose Turned(double angle_rad) {
  return MakePose(Eigen::AngleAxisd(angle_rad, Eigen::Vector3d(1, 2, 3).normalized()).matrix(),
                  Eigen::Vector3d(0.1 * angle_rad, 0.2, 0.3));
}

class DaemonStreamsTest : public SharedDaemonTest<> {
 protected:
  static std::string NewStreamSession(const json& extra = json::object()) {
    json body = {{"name", "streams"}, {"configuration", "eye_in_hand"}, {"pairing", "stream"}};
    body.update(extra);
    return daemon_->CreateSession(body);
  }
  static std::string Path(const std::string& id, const std::string& rest) {
    return "/v1/sessions/" + id + rest;
  }
};

TEST_F(DaemonStreamsTest, AStreamSessionSaysSoAndRefusesMisplacedSettings) {
  const std::string id = NewStreamSession({{"time_offset_s", -0.02}});
  const HttpReply session = daemon_->Get(Path(id, ""));
  ASSERT_EQ(session.status, 200);
  EXPECT_EQ(session.doc["pairing"], "stream");
  EXPECT_EQ(session.doc["stream"]["time_offset_s"], -0.02);
  EXPECT_EQ(session.doc["stream"]["robot_samples"], 0);

  const HttpReply on_pairs = daemon_->Post(
      "/v1/sessions", {{"name", "p"}, {"configuration", "eye_in_hand"}, {"time_offset_s", 0.01}});
  EXPECT_TRUE(on_pairs.IsProblem(422, "/time_offset_s")) << on_pairs.body;
  const HttpReply too_far = daemon_->Post("/v1/sessions", {{"name", "s"},
                                                           {"configuration", "eye_in_hand"},
                                                           {"pairing", "stream"},
                                                           {"time_offset_s", 99}});
  EXPECT_TRUE(too_far.IsProblem(422, "/time_offset_s")) << too_far.body;
  const HttpReply bad_cap = daemon_->Post("/v1/sessions", {{"name", "s"},
                                                           {"configuration", "eye_in_hand"},
                                                           {"pairing", "stream"},
                                                           {"stream", {{"max_samples", 2}}}});
  EXPECT_TRUE(bad_cap.IsProblem(422, "/stream/max_samples")) << bad_cap.body;
}

TEST_F(DaemonStreamsTest, SamplesAreStoredOnceAndListedInArrivalOrder) {
  const std::string id = NewStreamSession({{"auto_solve", {{"enabled", false}}}});
  const json batch = {{"samples", {SampleJson(2.0, Turned(0.2)), SampleJson(1.0, Turned(0.1))}}};
  const HttpReply first = daemon_->Post(Path(id, "/streams/robot"), batch);
  ASSERT_EQ(first.status, 201) << first.body;
  EXPECT_EQ(first.doc["accepted"], 2);
  EXPECT_EQ(first.doc["indices"], json::array({0, 1}));
  EXPECT_EQ(first.doc["session"]["robot_samples"], 2);

  const HttpReply again = daemon_->Post(Path(id, "/streams/robot"), batch);
  ASSERT_EQ(again.status, 201) << again.body;
  EXPECT_EQ(again.doc["accepted"], 0);
  EXPECT_EQ(again.doc["duplicates"], 2);

  const HttpReply ndjson =
      daemon_->Send("POST", Path(id, "/streams/camera"),
                    Ndjson({{0.5, Turned(0.3)}, {0.6, Turned(0.4)}}), "application/x-ndjson");
  ASSERT_EQ(ndjson.status, 201) << ndjson.body;
  EXPECT_EQ(ndjson.doc["accepted"], 2);
  EXPECT_EQ(ndjson.doc["session"]["camera_samples"], 2);

  const HttpReply page = daemon_->Get(Path(id, "/streams/robot?limit=1"));
  ASSERT_EQ(page.status, 200) << page.body;
  ASSERT_EQ(page.doc["samples"].size(), 1u);
  EXPECT_EQ(page.doc["samples"][0]["t"], 2.0);
  EXPECT_EQ(page.doc["samples"][0]["index"], 0);
  ASSERT_TRUE(page.doc["next_cursor"].is_string());
  const HttpReply rest = daemon_->Get(
      Path(id, "/streams/robot?limit=1&cursor=" + page.doc["next_cursor"].get<std::string>()));
  ASSERT_EQ(rest.doc["samples"].size(), 1u);
  EXPECT_EQ(rest.doc["samples"][0]["t"], 1.0);
  EXPECT_TRUE(rest.doc["next_cursor"].is_null());
}

TEST_F(DaemonStreamsTest, BadSamplesAreRefusedWithTheirFieldAndNothingIsStored) {
  const std::string id = NewStreamSession({{"auto_solve", {{"enabled", false}}}});
  const json no_time = {{"samples", {SampleJson(1.0, Turned(0.1)), {{"pose", {{"matrix", 1}}}}}}};
  const HttpReply missing = daemon_->Post(Path(id, "/streams/robot"), no_time);
  EXPECT_TRUE(missing.IsProblem(422, "/samples/1/t")) << missing.body;
  json text_time = SampleJson(1.0, Turned(0.1));
  text_time["t"] = "noon";
  const HttpReply wrong_type = daemon_->Post(Path(id, "/streams/camera"), text_time);
  EXPECT_TRUE(wrong_type.IsProblem(422, "/t")) << wrong_type.body;
  json extra = SampleJson(1.0, Turned(0.1));
  extra["robot"] = 1;
  EXPECT_TRUE(daemon_->Post(Path(id, "/streams/camera"), extra).IsProblem(422, "/robot"));
  EXPECT_EQ(daemon_->Get(Path(id, "")).doc["stream"]["robot_samples"], 0);
  EXPECT_EQ(daemon_->Get(Path(id, "")).doc["stream"]["camera_samples"], 0);

  // Another pose at a stored time: 409 naming the sample, and the batch is not stored.
  ASSERT_EQ(daemon_->Post(Path(id, "/streams/robot"), SampleJson(1.0, Turned(0.1))).status, 201);
  const HttpReply clash =
      daemon_->Post(Path(id, "/streams/robot"),
                    {{"samples", {SampleJson(3.0, Turned(0.3)), SampleJson(1.0, Turned(0.9))}}});
  EXPECT_TRUE(clash.IsProblem(409, "/samples/1/t")) << clash.body;
  EXPECT_EQ(clash.doc["batch_index"], 1);
  EXPECT_EQ(clash.doc["t"], 1.0);
  EXPECT_EQ(daemon_->Get(Path(id, "")).doc["stream"]["robot_samples"], 1);
}

TEST_F(DaemonStreamsTest, PairsAndStreamsGoOnlyWhereTheyBelong) {
  const std::string stream_id = NewStreamSession();
  const HttpReply pair = daemon_->Post(
      Path(stream_id, "/poses"),
      {{"robot",
        {{"translation", {0, 0, 0}}, {"quaternion", {{"w", 1}, {"x", 0}, {"y", 0}, {"z", 0}}}}},
       {"camera",
        {{"translation", {0, 0, 0}}, {"quaternion", {{"w", 1}, {"x", 0}, {"y", 0}, {"z", 0}}}}}});
  EXPECT_TRUE(pair.IsProblem(409)) << pair.body;
  const std::string pairs_id =
      daemon_->CreateSession({{"name", "pairs"}, {"configuration", "eye_in_hand"}});
  EXPECT_TRUE(
      daemon_->Post(Path(pairs_id, "/streams/robot"), SampleJson(1.0, Turned(0.1))).IsProblem(409));
  EXPECT_TRUE(daemon_->Get(Path(pairs_id, "/streams")).IsProblem(409));
}

// The ETH robot arm's raw recording (tests/data/ethz_raw, BSD): the robot at 50 Hz, the camera at
// 30 Hz on its own clock. The reference: δ = -17 ms minimises the AX = XB angle mismatch;
// the Park–Martin X of the 169 synchronised pairs (tests/data/ethz_sr300_reference.json).
TEST_F(DaemonStreamsTest, TheEthRawStreamsAreAlignedAndSolvedInTheBackground) {
  const EthStreams eth = LoadEthStreams();
  ASSERT_GT(eth.robot.size(), 2000u);
  ASSERT_GT(eth.camera.size(), 1500u);
  const std::string id = NewStreamSession();
  const HttpReply robot =
      daemon_->Send("POST", Path(id, "/streams/robot"), Ndjson(eth.robot), "application/x-ndjson");
  ASSERT_EQ(robot.status, 201) << robot.body.substr(0, 500);
  // The camera's samples in two posts, as a cell streams them: the background solve after the
  // second starts from the first one's calibration (issue 18), and describes all the samples.
  // Each part is one JSON batch, stored at once: an NDJSON body is stored as its lines arrive, so
  // that a solve may start on part of it, and the first calibration on the whole first part
  // would then be warm-started already (it was, once, under the sanitizers).
  const std::size_t first_part = eth.camera.size() * 2 / 3;
  const auto post_camera = [&](std::size_t from, std::size_t to) {
    json samples = json::array();
    for (std::size_t k = from; k < to; ++k) {
      samples.push_back(SampleJson(eth.camera[k].t_s, eth.camera[k].pose));
    }
    return daemon_->Post(Path(id, "/streams/camera"), {{"samples", samples}});
  };
  const auto wait_for_camera_samples = [&](std::size_t count) {
    HttpReply reply;
    for (int k = 0; k < 600; ++k) {  // a minute at most under the sanitizers
      reply = daemon_->Get(Path(id, "/calibration"));
      if (reply.status == 200 && reply.doc["stream"]["camera_samples"] == static_cast<int>(count)) {
        break;
      }
      std::this_thread::sleep_for(100ms);
    }
    return reply;
  };
  const HttpReply first = post_camera(0, first_part);
  ASSERT_EQ(first.status, 201) << first.body.substr(0, 500);
  const HttpReply cold = wait_for_camera_samples(first_part);
  ASSERT_EQ(cold.status, 200) << daemon_->Get(Path(id, "")).body;
  EXPECT_EQ(cold.doc["diagnostics"]["warm_start"], false);
  const HttpReply camera = post_camera(first_part, eth.camera.size());
  ASSERT_EQ(camera.status, 201) << camera.body.substr(0, 500);

  const HttpReply calibration = wait_for_camera_samples(eth.camera.size());
  ASSERT_EQ(calibration.status, 200) << daemon_->Get(Path(id, "")).body;
  ASSERT_EQ(calibration.doc["stream"]["camera_samples"], static_cast<int>(eth.camera.size()));
  EXPECT_EQ(calibration.doc["diagnostics"]["warm_start"], true);
  const json& offset = calibration.doc["time_offset"];
  EXPECT_TRUE(offset["estimated"].get<bool>());
  EXPECT_NEAR(offset["seconds"].get<double>(), -0.017, 0.010) << offset;
  EXPECT_GT(offset["sd"].get<double>(), 0.0);
  EXPECT_LE(calibration.doc["stream"]["used"].get<int>(), 300);
  const Pose X = PoseFromMatrixJson(calibration.doc["X"]["matrix"]);
  const Pose reference = EthReferenceX();
  EXPECT_LT(RotationError(X, reference) * 180.0 / M_PI, 0.6);
  EXPECT_LT((X.translation() - reference.translation()).norm(), 0.010);

  // The dashboard's view: both rates, and the camera's angular speed on the robot clock.
  const HttpReply view = daemon_->Get(Path(id, "/streams"));
  ASSERT_EQ(view.status, 200) << view.body;
  EXPECT_NEAR(view.doc["robot"]["rate_hz"].get<double>(), 50.0, 5.0);
  EXPECT_NEAR(view.doc["camera"]["rate_hz"].get<double>(), 30.0, 3.0);
  EXPECT_EQ(view.doc["time_offset"], offset);
  EXPECT_GT(view.doc["angular_speed"]["robot"].size(), 100u);
  EXPECT_LE(view.doc["angular_speed"]["camera"].size(), 600u);

  // Guidance on the stream solve: the next stops, and a stop verified against it (a camera sample
  // with the robot sample nearest its time + δ).
  const HttpReply suggestions = daemon_->Get(Path(id, "/suggestions?count=2"));
  ASSERT_EQ(suggestions.status, 200) << suggestions.body;
  EXPECT_EQ(suggestions.doc["suggestions"].size(), 2u);
  const double delta = offset["seconds"].get<double>();
  const TimedPose& camera_sample = eth.camera[800];
  const TimedPose* robot_sample = &eth.robot.front();
  for (const TimedPose& r : eth.robot) {
    if (std::abs(r.t_s - (camera_sample.t_s + delta)) <
        std::abs(robot_sample->t_s - (camera_sample.t_s + delta))) {
      robot_sample = &r;
    }
  }
  const HttpReply verified = daemon_->Post(Path(id, "/verifications"),
                                           {{"robot", SampleJson(0, robot_sample->pose)["pose"]},
                                            {"camera", SampleJson(0, camera_sample.pose)["pose"]}});
  ASSERT_EQ(verified.status, 201) << verified.body;
  EXPECT_TRUE(verified.doc["verdict"].is_string()) << verified.body;
}

}  // namespace
}  // namespace handeye::testing
