// The daemon end to end: sessions, poses in every form and both configurations, the calibration
// against simulated ground truth, NDJSON streaming, atomic batches, duplicates, ETag polling,
// exclusion and manual solves. One handeyed process serves the whole suite.
#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "daemon_fixture.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

SimulatedRun Simulate(Configuration configuration, int stops, std::uint64_t seed) {
  Rng rng(seed);
  RunScenario scenario;
  scenario.configuration = configuration;
  scenario.stops = stops;
  return SimulateRun(scenario, rng);
}

const char* ConfigurationJsonName(Configuration c) {
  return c == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
}

class DaemonFlowTest : public SharedDaemonTest<> {
 protected:
  static std::string NewSession(Configuration configuration, const json& extra = json::object()) {
    json body = {{"name", "flow"},
                 {"configuration", ConfigurationJsonName(configuration)},
                 {"solver", {{"method", "idq"}, {"translation_norm", "l2"}}}};
    body.update(extra);
    return daemon_->CreateSession(body);
  }
  static std::string Path(const std::string& id, const std::string& rest = "") {
    return "/v1/sessions/" + id + rest;
  }
  static json Batch(const SimulatedRun& run, PoseForm form = PoseForm::kMatrix,
                    const std::string& id_prefix = "") {
    json pairs = json::array();
    for (std::size_t k = 0; k < run.pairs.size(); ++k) {
      pairs.push_back(
          PairJson(run.pairs[k], form, id_prefix.empty() ? "" : id_prefix + std::to_string(k)));
    }
    return {{"pairs", pairs}};
  }
  static int PoseCount(const std::string& id) {
    return daemon_->Get(Path(id)).doc.value("pose_count", -1);
  }
};

// ---- the full flow, every pose form, both configurations ----

class DaemonFormsTest : public DaemonFlowTest,
                        public ::testing::WithParamInterface<std::tuple<PoseForm, Configuration>> {
};

TEST_P(DaemonFormsTest, CalibrationMatchesGroundTruth) {
  const auto [form, configuration] = GetParam();
  const SimulatedRun run = Simulate(configuration, 6, 1000 + static_cast<int>(form));
  const std::string id = NewSession(configuration);
  ASSERT_FALSE(id.empty());

  const json batch = Batch(run, form, "stop-");
  const HttpReply posted = daemon_->Post(Path(id, "/poses"), batch);
  ASSERT_EQ(posted.status, 201) << posted.body;
  EXPECT_EQ(posted.doc["accepted"], 6);
  EXPECT_EQ(posted.doc["duplicates"], 0);
  EXPECT_EQ(posted.doc["indices"], json::array({0, 1, 2, 3, 4, 5}));

  // Auto-solve: no solve request.
  const HttpReply calibration = daemon_->WaitForCalibration(id, 6);
  ASSERT_EQ(calibration.status, 200) << calibration.body;
  EXPECT_EQ(calibration.doc["configuration"], ConfigurationJsonName(configuration));
  EXPECT_EQ(calibration.doc["method"], "idq");
  EXPECT_EQ(calibration.doc["X"]["length_unit"], "m");
  const Pose X = PoseFromMatrixJson(calibration.doc["X"]["matrix"]);
  EXPECT_TRUE(PosesNear(X, run.X, 1e-8, 1e-8));
  const Pose Y = PoseFromMatrixJson(calibration.doc["Y"]["matrix"]);
  EXPECT_TRUE(PosesNear(Y, run.Y, 1e-8, 1e-8));
  ASSERT_EQ(calibration.doc["residuals"]["per_pose"].size(), 6u);
  EXPECT_EQ(calibration.doc["residuals"]["per_pose"][3]["id"], "stop-3");

  const HttpReply session = daemon_->Get(Path(id));
  ASSERT_EQ(session.status, 200);
  EXPECT_EQ(session.doc["pose_count"], 6);
  EXPECT_EQ(session.doc["readiness"]["ready"], true);
  EXPECT_EQ(session.doc["state"], "solved") << session.body;
  EXPECT_FALSE(session.doc["latest_solve"].is_null());

  // The pairs as received, in order, with their canonical matrices.
  const std::vector<json> pairs = daemon_->AllPairs(id);
  ASSERT_EQ(pairs.size(), 6u);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_EQ(pairs[k]["index"], k);
    EXPECT_EQ(pairs[k]["id"], "stop-" + std::to_string(k));
    EXPECT_EQ(pairs[k]["robot"], batch["pairs"][k]["robot"]);
    EXPECT_EQ(pairs[k]["camera"], batch["pairs"][k]["camera"]);
    EXPECT_EQ(pairs[k]["excluded"], false);
    const Pose G = PoseFromMatrixJson(pairs[k]["canonical"]["robot"]["matrix"]);
    EXPECT_TRUE(PosesNear(G, run.pairs[k].T_base_flange, 1e-9, 1e-9));
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllForms, DaemonFormsTest,
    ::testing::Combine(::testing::ValuesIn(kAllPoseForms),
                       ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand)),
    [](const ::testing::TestParamInfo<std::tuple<PoseForm, Configuration>>& param_info) {
      return std::string(PoseFormName(std::get<0>(param_info.param))) +
             ConfigurationLabel(std::get<1>(param_info.param));
    });

TEST_F(DaemonFlowTest, DefaultSolverAndSinglePairPosts) {
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 5, 7);
  const std::string id = daemon_->CreateSession({{"configuration", "eye_in_hand"}});
  for (std::size_t k = 0; k < run.pairs.size(); ++k) {
    const HttpReply posted = daemon_->Post(Path(id, "/poses"), PairJson(run.pairs[k]));
    ASSERT_EQ(posted.status, 201) << posted.body;
    EXPECT_EQ(posted.doc["indices"], json::array({k}));
    EXPECT_EQ(posted.doc["session"]["pose_count"], k + 1);
  }
  const HttpReply calibration = daemon_->WaitForCalibration(id, 5);
  ASSERT_EQ(calibration.status, 200) << calibration.body;
  EXPECT_EQ(calibration.doc["translation_norm"], "linf");
  EXPECT_TRUE(PosesNear(PoseFromMatrixJson(calibration.doc["X"]["matrix"]), run.X, 1e-8, 1e-8));
}

TEST_F(DaemonFlowTest, SessionUnitsMillimetreDegree) {
  const SimulatedRun run = Simulate(Configuration::kEyeToHand, 6, 11);
  const std::string id =
      NewSession(Configuration::kEyeToHand, {{"units", {{"length", "mm"}, {"angle", "deg"}}}});
  json pairs = json::array();
  for (const PosePair& pair : run.pairs) {
    auto pose = [](const Pose& T) {
      const Eigen::Vector3d angles =
          EulerFromRotation(*ParseEulerSequence("ZYX"), T.linear()) * (180.0 / kPi);
      return json{{"translation", Vec3Json(T.translation() * 1000.0)},
                  {"euler", {{"sequence", "ZYX"}, {"angles", Vec3Json(angles)}}}};
    };
    pairs.push_back({{"robot", pose(pair.T_base_flange)}, {"camera", pose(pair.T_cam_target)}});
  }
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), {{"pairs", pairs}}).status, 201);
  const HttpReply calibration = daemon_->WaitForCalibration(id, 6);
  ASSERT_EQ(calibration.status, 200) << calibration.body;
  EXPECT_EQ(calibration.doc["X"]["length_unit"], "mm");
  Pose X = PoseFromMatrixJson(calibration.doc["X"]["matrix"]);
  X.translation() /= 1000.0;
  EXPECT_TRUE(PosesNear(X, run.X, 1e-8, 1e-8));
}

// ---- NDJSON ----

TEST_F(DaemonFlowTest, NdjsonStreamedChunkedAnswersEveryLine) {
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 6, 21);
  const std::string id = NewSession(Configuration::kEyeInHand);
  auto line = [&](int k, const std::string& pair_id) {
    return PairJson(run.pairs[k], PoseForm::kQuaternion, pair_id).dump() + "\n";
  };
  // Line 1, 2: pairs; 3: malformed JSON; 4: blank; 5: an invalid quaternion; 6: a duplicate of
  // line 1; 7..10: the remaining pairs, line 8 split across two chunks and no final newline.
  json bad = PairJson(run.pairs[2], PoseForm::kQuaternion);
  bad["camera"]["quaternion"]["w"] = 3.0;
  std::string second_half = line(2, "c") + line(3, "d") + line(4, "e") + line(5, "f");
  second_half.pop_back();
  const std::vector<std::string> chunks = {
      line(0, "a") + line(1, "b"),
      "{\"robot\": nope\n\n" + bad.dump() + "\n" + line(0, "a"),
      second_half.substr(0, second_half.size() / 2 - 7),
      second_half.substr(second_half.size() / 2 - 7),
  };
  std::size_t next = 0;
  int stored_while_streaming = -1;
  httplib::Client client = daemon_->Client();
  const httplib::Result result = client.Post(
      Path(id, "/poses"),
      [&](std::size_t, httplib::DataSink& sink) {
        if (next == 1) {
          // The first chunk's pairs are stored before the stream ends.
          const auto deadline = std::chrono::steady_clock::now() + 3s;
          while (PoseCount(id) < 2 && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(5ms);
          stored_while_streaming = PoseCount(id);
        }
        if (next == chunks.size()) {
          sink.done();
          return true;
        }
        const std::string& chunk = chunks[next++];
        return sink.write(chunk.data(), chunk.size());
      },
      "application/x-ndjson");
  const HttpReply reply = ToReply(result);
  ASSERT_EQ(reply.status, 201) << reply.body;
  EXPECT_EQ(stored_while_streaming, 2);
  EXPECT_EQ(reply.doc["accepted"], 6);
  EXPECT_EQ(reply.doc["duplicates"], 1);
  EXPECT_EQ(reply.doc["rejected"], 2);
  const json& lines = reply.doc["lines"];
  ASSERT_EQ(lines.size(), 9u) << reply.body;  // the blank line 4 is skipped
  const std::vector<int> numbers = {1, 2, 3, 5, 6, 7, 8, 9, 10};
  for (std::size_t k = 0; k < numbers.size(); ++k) EXPECT_EQ(lines[k]["line"], numbers[k]);
  EXPECT_EQ(lines[0]["index"], 0);
  EXPECT_EQ(lines[1]["index"], 1);
  ASSERT_TRUE(lines[2].contains("errors"));
  ASSERT_TRUE(lines[3].contains("errors"));
  EXPECT_EQ(lines[3]["errors"][0]["path"], "/camera/quaternion") << lines[3];
  EXPECT_EQ(lines[4]["index"], 0);  // line 6 repeats id "a"
  EXPECT_EQ(lines[4]["duplicate"], true);
  for (int k = 5; k < 9; ++k) EXPECT_EQ(lines[k]["index"], k - 3);
  EXPECT_EQ(PoseCount(id), 6);
  EXPECT_EQ(daemon_->WaitForCalibration(id, 6).status, 200);
}

TEST_F(DaemonFlowTest, NdjsonWithOnlyBadLinesIs422) {
  const std::string id = NewSession(Configuration::kEyeInHand);
  const HttpReply reply =
      daemon_->Send("POST", Path(id, "/poses"), "{}\n[1]\n", "application/x-ndjson");
  EXPECT_EQ(reply.status, 422) << reply.body;
  EXPECT_EQ(reply.doc["rejected"], 2);
  EXPECT_EQ(PoseCount(id), 0);
}

// ---- atomic batches and duplicates ----

TEST_F(DaemonFlowTest, BatchWithOneBadPairStoresNothing) {
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 6, 31);
  const std::string id = NewSession(Configuration::kEyeInHand);
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), PairJson(run.pairs[0])).status, 201);
  json batch = Batch(run);
  batch["pairs"][3]["robot"]["matrix"][1][2] = 5.0;  // not orthonormal
  const HttpReply reply = daemon_->Post(Path(id, "/poses"), batch);
  ASSERT_TRUE(reply.IsProblem(422));
  ASSERT_EQ(reply.doc["errors"].size(), 1u) << reply.body;
  EXPECT_EQ(reply.doc["errors"][0]["path"].get<std::string>().rfind("/pairs/3/robot/matrix", 0), 0u)
      << reply.body;
  EXPECT_EQ(PoseCount(id), 1);
  EXPECT_EQ(daemon_->AllPairs(id).size(), 1u);
}

TEST_F(DaemonFlowTest, DuplicateClientIdsAreAcknowledgedNotStored) {
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 4, 41);
  const std::string id = NewSession(Configuration::kEyeInHand);
  const json pair = PairJson(run.pairs[0], PoseForm::kMatrix, "retry-me");
  const HttpReply first = daemon_->Post(Path(id, "/poses"), pair);
  ASSERT_EQ(first.status, 201) << first.body;
  const HttpReply retry = daemon_->Post(Path(id, "/poses"), pair);
  ASSERT_EQ(retry.status, 201) << retry.body;
  EXPECT_EQ(retry.doc["accepted"], 0);
  EXPECT_EQ(retry.doc["duplicates"], 1);
  EXPECT_EQ(retry.doc["indices"], first.doc["indices"]);
  // A batch mixing a known id with new pairs stores only the new ones.
  json batch = {{"pairs",
                 {pair, PairJson(run.pairs[1], PoseForm::kMatrix, "n1"),
                  PairJson(run.pairs[2], PoseForm::kMatrix, "n2")}}};
  const HttpReply mixed = daemon_->Post(Path(id, "/poses"), batch);
  ASSERT_EQ(mixed.status, 201) << mixed.body;
  EXPECT_EQ(mixed.doc["accepted"], 2);
  EXPECT_EQ(mixed.doc["duplicates"], 1);
  EXPECT_EQ(mixed.doc["indices"], json::array({0, 1, 2}));
  EXPECT_EQ(PoseCount(id), 3);
}

// ---- polling, exclusion, manual solves ----

TEST_F(DaemonFlowTest, UnchangedSessionAnswers304) {
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 2, 51);
  const std::string id = daemon_->CreateSession(
      {{"configuration", "eye_in_hand"}, {"auto_solve", {{"enabled", false}}}});
  const HttpReply first = daemon_->Get(Path(id));
  const std::string etag = first.Header("ETag");
  ASSERT_FALSE(etag.empty());
  const HttpReply again = daemon_->Get(Path(id), {{"If-None-Match", etag}});
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  EXPECT_EQ(again.Header("ETag"), etag);
  EXPECT_EQ(daemon_->Get(Path(id), {{"If-None-Match", "\"999999\""}}).status, 200);
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), PairJson(run.pairs[0])).status, 201);
  const HttpReply changed = daemon_->Get(Path(id), {{"If-None-Match", etag}});
  EXPECT_EQ(changed.status, 200);
  EXPECT_NE(changed.Header("ETag"), etag);
  EXPECT_EQ(changed.doc["pose_count"], 1);
}

// A daemon of its own: the suite's shared one may still be solving earlier tests' sessions.
TEST(DaemonListTest, UnchangedSessionListAnswers304) {
  Daemon own;
  ASSERT_TRUE(own.Start({"--durability", "normal"}));
  const Daemon* daemon = &own;
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 2, 52);
  const std::string id = daemon->CreateSession(
      {{"configuration", "eye_in_hand"}, {"auto_solve", {{"enabled", false}}}});
  const HttpReply first = daemon->Get("/v1/sessions");
  const std::string etag = first.Header("ETag");
  ASSERT_FALSE(etag.empty());
  const HttpReply again = daemon->Get("/v1/sessions", {{"If-None-Match", etag}});
  EXPECT_EQ(again.status, 304);
  EXPECT_TRUE(again.body.empty());
  // Another page of the same list is another body, with another tag.
  EXPECT_NE(daemon->Get("/v1/sessions?limit=1").Header("ETag"), "");
  // A change to any listed session, a new session and a deleted one each change the tag.
  ASSERT_EQ(daemon->Post("/v1/sessions/" + id + "/poses", PairJson(run.pairs[0])).status, 201);
  const HttpReply changed = daemon->Get("/v1/sessions", {{"If-None-Match", etag}});
  EXPECT_EQ(changed.status, 200);
  const std::string after_pair = changed.Header("ETag");
  EXPECT_NE(after_pair, etag);
  const std::string other = daemon->CreateSession({{"configuration", "eye_to_hand"}});
  const std::string after_create = daemon->Get("/v1/sessions").Header("ETag");
  EXPECT_NE(after_create, after_pair);
  ASSERT_EQ(daemon->Delete("/v1/sessions/" + other).status, 204);
  const HttpReply after_delete = daemon->Get("/v1/sessions", {{"If-None-Match", after_create}});
  EXPECT_EQ(after_delete.status, 200);
  EXPECT_EQ(after_delete.Header("ETag"), after_pair);  // the same sessions at the same revisions
}

TEST_F(DaemonFlowTest, PatchExclusionResolves) {
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 6, 61);
  const std::string id = NewSession(Configuration::kEyeInHand);
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), Batch(run)).status, 201);
  ASSERT_EQ(daemon_->WaitForCalibration(id, 6).status, 200);

  const HttpReply patched = daemon_->Patch(Path(id, "/poses/2"), {{"excluded", true}});
  ASSERT_EQ(patched.status, 200) << patched.body;
  EXPECT_EQ(patched.doc["excluded"], true);
  const HttpReply resolved = daemon_->WaitForCalibration(id, 5);
  ASSERT_EQ(resolved.status, 200) << resolved.body;
  for (const json& pose : resolved.doc["residuals"]["per_pose"]) EXPECT_NE(pose["index"], 2);
  EXPECT_TRUE(PosesNear(PoseFromMatrixJson(resolved.doc["X"]["matrix"]), run.X, 1e-8, 1e-8));
  EXPECT_EQ(daemon_->AllPairs(id)[2]["excluded"], true);

  ASSERT_EQ(daemon_->Patch(Path(id, "/poses/2"), {{"excluded", false}}).status, 200);
  EXPECT_EQ(daemon_->WaitForCalibration(id, 6).status, 200);
  EXPECT_TRUE(daemon_->Patch(Path(id, "/poses/99"), {{"excluded", true}}).IsProblem(404));
  EXPECT_TRUE(daemon_->Patch(Path(id, "/poses/1"), {{"excluded", 1}}).IsProblem(422));
}

TEST_F(DaemonFlowTest, ManualSolveIsStoredInTheHistory) {
  const SimulatedRun run = Simulate(Configuration::kEyeToHand, 6, 71);
  const std::string id = daemon_->CreateSession(
      {{"configuration", "eye_to_hand"}, {"auto_solve", {{"enabled", false}}}});
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), Batch(run)).status, 201);
  EXPECT_TRUE(daemon_->Get(Path(id, "/calibration")).IsProblem(409));

  const HttpReply solved =
      daemon_->Post(Path(id, "/solve"), {{"method", "cdq"}, {"translation_norm", "l2"}});
  ASSERT_EQ(solved.status, 200) << solved.body;
  EXPECT_EQ(solved.doc["method"], "cdq");
  EXPECT_TRUE(PosesNear(PoseFromMatrixJson(solved.doc["X"]["matrix"]), run.X, 1e-8, 1e-8));
  const HttpReply latest = daemon_->Get(Path(id, "/calibration"));
  ASSERT_EQ(latest.status, 200);
  EXPECT_EQ(latest.doc["method"], "cdq");

  const HttpReply history = daemon_->Get(Path(id, "/solves"));
  ASSERT_EQ(history.status, 200);
  ASSERT_EQ(history.doc["solves"].size(), 1u) << history.body;
  EXPECT_EQ(history.doc["solves"][0]["trigger"], "manual");
  const int number = history.doc["solves"][0]["number"];
  const HttpReply one = daemon_->Get(Path(id, "/solves/" + std::to_string(number)));
  ASSERT_EQ(one.status, 200) << one.body;
  EXPECT_EQ(one.doc["calibration"]["method"], "cdq");
  EXPECT_TRUE(daemon_->Get(Path(id, "/solves/12345")).IsProblem(404));
  EXPECT_TRUE(daemon_->Post(Path(id, "/solve"), {{"method", "magic"}}).IsProblem(422));
}

// Old documents are pruned to their summary (issue 18): with --keep-solve-documents 2, four
// manual solves leave solves 1 and 2 as summaries (listed as before, "pruned" when fetched), 3
// and 4 whole, and the latest calibration served.
TEST_F(DaemonFlowTest, SolvesOlderThanTheKeptOnesKeepTheirSummary) {
  Daemon own;
  ASSERT_TRUE(own.Start({"--durability", "normal", "--keep-solve-documents", "2"}));
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 6, 73);
  const std::string id =
      own.CreateSession({{"configuration", "eye_in_hand"}, {"auto_solve", {{"enabled", false}}}});
  ASSERT_EQ(own.Post("/v1/sessions/" + id + "/poses", DaemonFlowTest::Batch(run)).status, 201);
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(own.Post("/v1/sessions/" + id + "/solve", json::object()).status, 200);
  }
  const HttpReply history = own.Get("/v1/sessions/" + id + "/solves");
  ASSERT_EQ(history.status, 200);
  ASSERT_EQ(history.doc["solves"].size(), 4u) << history.body;
  for (const json& solve : history.doc["solves"]) {
    EXPECT_TRUE(solve.contains("X")) << solve.dump();  // the summary lists the same fields
    EXPECT_EQ(solve["pose_count"], 6) << solve.dump();
  }
  for (int number = 1; number <= 4; ++number) {
    const HttpReply one = own.Get("/v1/sessions/" + id + "/solves/" + std::to_string(number));
    ASSERT_EQ(one.status, 200) << one.body;
    const bool pruned = number <= 2;
    EXPECT_EQ(one.doc.value("pruned", false), pruned) << number << ": " << one.body;
    EXPECT_EQ(one.doc.contains("calibration"), !pruned) << number;
    if (!pruned) {
      EXPECT_TRUE(one.doc["calibration"]["residuals"].contains("per_pose"));
    }
    // A pruned solve answers its summary with or without ?include=motions; a kept one its rows,
    // formed again from its pairs.
    const HttpReply motions =
        own.Get("/v1/sessions/" + id + "/solves/" + std::to_string(number) + "?include=motions");
    ASSERT_EQ(motions.status, 200) << motions.body;
    EXPECT_EQ(motions.doc.value("pruned", false), pruned) << number;
    if (!pruned) {
      const json& calibration = motions.doc["calibration"];
      EXPECT_EQ(calibration["residuals"]["per_motion"].size(),
                calibration["motions_used"].get<std::size_t>());
    }
  }
  const HttpReply latest = own.Get("/v1/sessions/" + id + "/calibration");
  ASSERT_EQ(latest.status, 200);
  EXPECT_TRUE(latest.doc["residuals"].contains("per_pose")) << latest.body;
  EXPECT_EQ(latest.Header("ETag"), own.Get("/v1/sessions/" + id).Header("ETag"));
}

// GET .../calibration keeps rendered bodies (server/calibration_cache.h): each view asked for
// twice, so that the second answer is the kept one, and after every new solve (manual or in the
// background) each view must show the new solve with a new ETag, never the body kept before it.
TEST_F(DaemonFlowTest, ABodyKeptBeforeANewSolveIsNeverServedAfterIt) {
  const SimulatedRun run = Simulate(Configuration::kEyeInHand, 8, 79);
  const std::string id =
      NewSession(Configuration::kEyeInHand, {{"auto_solve", {{"enabled", false}}}});
  json batch = Batch(run);
  const json last = batch["pairs"].back();
  batch["pairs"].erase(batch["pairs"].size() - 1);
  const json second_last = batch["pairs"].back();
  batch["pairs"].erase(batch["pairs"].size() - 1);
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), batch).status, 201);
  const std::vector<std::string> views = {"", "?include=motions", "?format=summary"};
  std::set<std::string> etags;
  const auto expect_views_show = [&](const std::string& method, int pose_count) {
    for (const std::string& view : views) {
      std::string etag;
      for (int ask = 0; ask < 2; ++ask) {
        const HttpReply reply = daemon_->Get(Path(id, "/calibration" + view));
        ASSERT_EQ(reply.status, 200) << view << ": " << reply.body;
        if (ask == 1) {
          EXPECT_EQ(reply.Header("ETag"), etag) << view;
        }
        etag = reply.Header("ETag");
        if (view == "?format=summary") {
          EXPECT_NE(reply.body.find("method " + method), std::string::npos) << reply.body;
          EXPECT_NE(reply.body.find(std::to_string(pose_count) + " stops"), std::string::npos)
              << reply.body;
          continue;
        }
        EXPECT_EQ(reply.doc["method"], method) << view << " asked " << ask + 1 << " times";
        EXPECT_EQ(reply.doc["pose_count"], pose_count) << view;
      }
      if (view.empty()) {
        EXPECT_TRUE(etags.insert(etag).second) << "ETag " << etag << " again";
      }
    }
  };
  ASSERT_EQ(daemon_->Post(Path(id, "/solve"), {{"method", "cdq"}}).status, 200);
  expect_views_show("cdq", 6);
  ASSERT_EQ(daemon_->Post(Path(id, "/solve"), {{"method", "park"}}).status, 200);
  expect_views_show("park", 6);
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), second_last).status, 201);
  ASSERT_EQ(daemon_->Post(Path(id, "/solve"), {{"method", "tsai"}}).status, 200);
  expect_views_show("tsai", 7);
  // A background solve (its settings: IDQ) of a session with auto-solve on.
  const std::string auto_id = NewSession(Configuration::kEyeInHand);
  ASSERT_EQ(daemon_->Post(Path(auto_id, "/poses"), batch).status, 201);
  ASSERT_EQ(daemon_->WaitForCalibration(auto_id, 6).status, 200);
  for (const std::string& view : views) daemon_->Get(Path(auto_id, "/calibration" + view));
  ASSERT_EQ(daemon_->Post(Path(auto_id, "/poses"), last).status, 201);
  EXPECT_EQ(daemon_->WaitForCalibration(auto_id, 7).status, 200);
  EXPECT_EQ(daemon_->Get(Path(auto_id, "/calibration?include=motions")).doc["pose_count"], 7);
  ASSERT_EQ(daemon_->Delete(Path(id)).status, 204);
  for (const std::string& view : views) {
    EXPECT_TRUE(daemon_->Get(Path(id, "/calibration" + view)).IsProblem(404)) << view;
  }
}

// Issue 18: the background solve after one more stop starts from the previous calibration (the
// first solve and a manual solve under another method start cold), and its document covers all
// the pairs.
TEST_F(DaemonFlowTest, BackgroundSolvesAreWarmStartedFromThePreviousCalibration) {
  Rng rng(83);
  const SimulatedRun run = SimulateRun(RealisticCellScenario(Configuration::kEyeToHand, 13), rng);
  SimulatedRun first = run;
  first.pairs.pop_back();
  const std::string id = NewSession(Configuration::kEyeToHand);
  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), Batch(first)).status, 201);
  const HttpReply cold = daemon_->WaitForCalibration(id, 12);
  ASSERT_EQ(cold.status, 200) << cold.body;
  EXPECT_EQ(cold.doc["diagnostics"]["warm_start"], false);

  ASSERT_EQ(daemon_->Post(Path(id, "/poses"), PairJson(run.pairs.back())).status, 201);
  const HttpReply warm = daemon_->WaitForCalibration(id, 13);
  ASSERT_EQ(warm.status, 200) << warm.body;
  EXPECT_EQ(warm.doc["diagnostics"]["warm_start"], true);
  EXPECT_EQ(warm.doc["residuals"]["per_pose"].size(), 13u);
  EXPECT_TRUE(PosesNear(PoseFromMatrixJson(warm.doc["X"]["matrix"]), run.X, DegToRad(0.5), 5e-3));

  const HttpReply tsai = daemon_->Post(Path(id, "/solve"), {{"method", "tsai"}});
  ASSERT_EQ(tsai.status, 200) << tsai.body;
  EXPECT_EQ(tsai.doc["diagnostics"]["warm_start"], false);
}

TEST_F(DaemonFlowTest, SessionsListAndDelete) {
  const std::string a = NewSession(Configuration::kEyeInHand);
  const std::string b = NewSession(Configuration::kEyeToHand);
  const HttpReply page = daemon_->Get("/v1/sessions?limit=1");
  ASSERT_EQ(page.status, 200);
  EXPECT_EQ(page.doc["sessions"].size(), 1u);
  EXPECT_TRUE(page.doc["next_cursor"].is_string()) << page.body;
  EXPECT_EQ(daemon_->Delete(Path(a)).status, 204);
  EXPECT_TRUE(daemon_->Get(Path(a)).IsProblem(404));
  EXPECT_EQ(daemon_->Get(Path(b)).status, 200);
}

}  // namespace
}  // namespace handeye::testing
