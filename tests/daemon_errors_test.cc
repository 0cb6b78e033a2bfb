// Every error status of the daemon answers a problem+json document (never an HTML page, never a
// 500 for bad input): 400, 404, 405, 409, 413, 415, 422; and the operational routes.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "daemon_fixture.h"
#include "raw_http_client.h"
#include "solver/simulation.h"

namespace handeye::testing {
namespace {

class DaemonErrorsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    daemon_ = std::make_unique<Daemon>();
    // A small body limit so that 413 needs no megabytes.
    ASSERT_TRUE(daemon_->Start({"--durability", "normal", "--body-limit", "1000"}));
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(daemon_->Stop(SIGTERM), 0) << daemon_->Log();
    daemon_.reset();
  }
  void SetUp() override {
    ASSERT_TRUE(daemon_ && daemon_->running());
    session_ = daemon_->CreateSession({{"configuration", "eye_in_hand"}});
    ASSERT_FALSE(session_.empty());
  }
  std::string Path(const std::string& rest = "") const { return "/v1/sessions/" + session_ + rest; }

  static json OnePair() {
    Rng rng(3);
    RunScenario scenario;
    scenario.stops = 1;
    const SimulatedRun run = SimulateRun(scenario, rng);
    return PairJson(run.pairs[0], PoseForm::kRotationVector);
  }

  static std::unique_ptr<Daemon> daemon_;
  std::string session_;
};
std::unique_ptr<Daemon> DaemonErrorsTest::daemon_;

TEST_F(DaemonErrorsTest, MalformedJsonIs400) {
  EXPECT_TRUE(daemon_->Send("POST", "/v1/sessions", "{\"configuration\": ", "application/json")
                  .IsProblem(400));
  EXPECT_TRUE(
      daemon_->Send("POST", Path("/poses"), "{\"robot\": [1,", "application/json").IsProblem(400));
  EXPECT_TRUE(daemon_->Send("PATCH", Path("/poses/0"), "nope", "application/json").IsProblem(400));
  EXPECT_TRUE(daemon_->Send("POST", Path("/solve"), "{]", "application/json").IsProblem(400));
  EXPECT_TRUE(daemon_->Get("/v1/sessions?limit=0").IsProblem(400));
  EXPECT_TRUE(daemon_->Get("/v1/sessions?limit=abc").IsProblem(400));
}

TEST_F(DaemonErrorsTest, UnknownThingsAre404) {
  EXPECT_TRUE(daemon_->Get("/v1/sessions/no-such-session").IsProblem(404));
  EXPECT_TRUE(daemon_->Get("/v1/sessions/no-such-session/calibration").IsProblem(404));
  EXPECT_TRUE(daemon_->Get("/v1/sessions/no-such-session/poses").IsProblem(404));
  EXPECT_TRUE(daemon_->Get("/v1/sessions/no-such-session/solves").IsProblem(404));
  EXPECT_TRUE(daemon_->Post("/v1/sessions/no-such-session/poses", OnePair()).IsProblem(404));
  EXPECT_TRUE(daemon_->Post("/v1/sessions/no-such-session/solve", json::object()).IsProblem(404));
  EXPECT_TRUE(daemon_->Delete("/v1/sessions/no-such-session").IsProblem(404));
  EXPECT_TRUE(daemon_->Get("/no/such/route").IsProblem(404));
  EXPECT_TRUE(daemon_->Get("/v1/sessions/bad%20id!").IsProblem(404));
  EXPECT_TRUE(daemon_->Get(Path("/solves/7")).IsProblem(404));
}

TEST_F(DaemonErrorsTest, WrongMethodIs405WithAllow) {
  const HttpReply put = daemon_->Send("PUT", "/v1/sessions", "{}", "application/json");
  ASSERT_TRUE(put.IsProblem(405));
  EXPECT_NE(put.Header("Allow").find("POST"), std::string::npos) << put.Header("Allow");
  EXPECT_NE(put.Header("Allow").find("GET"), std::string::npos);
  EXPECT_TRUE(daemon_->Delete("/healthz").IsProblem(405));
  EXPECT_TRUE(daemon_->Send("PATCH", Path(), "{}", "application/json").IsProblem(405));
  EXPECT_TRUE(daemon_->Get(Path("/solve")).IsProblem(405));
  EXPECT_TRUE(daemon_->Delete(Path("/poses")).IsProblem(405));
  // The refused body is never read; the next request still gets its own answer.
  httplib::Client client = daemon_->Client();
  client.set_keep_alive(true);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(ToReply(client.Put("/v1/sessions", OnePair().dump(), "application/json")).status,
              405);
    EXPECT_EQ(ToReply(client.Get(Path())).status, 200);
  }
}

TEST_F(DaemonErrorsTest, CalibrationBeforeEnoughStopsIs409NotReady) {
  const HttpReply none = daemon_->Get(Path("/calibration"));
  ASSERT_TRUE(none.IsProblem(409));
  const std::string type = none.doc["type"];
  EXPECT_EQ(type.substr(type.size() - 9), "not-ready") << type;
  EXPECT_FALSE(none.doc["detail"].get<std::string>().empty());

  ASSERT_EQ(daemon_->Post(Path("/poses"), OnePair()).status, 201);
  const HttpReply one = daemon_->Get(Path("/calibration"));
  ASSERT_TRUE(one.IsProblem(409));
  // A manual solve on too few stops is a 409 too, not a 500.
  const HttpReply solve = daemon_->Post(Path("/solve"), json::object());
  EXPECT_TRUE(solve.IsProblem(409)) << solve.body;
}

// Robot and camera poses drawn independently fit no rigid X. Daniilidis finds no solution on some
// such sets (2 of these 8): that is the data's fault, 409 inconsistent, never the daemon's 500 (the
// router fuzzer's posted pairs and its {"method":"cdq"} seed met it).
TEST_F(DaemonErrorsTest, ASolveOfMotionsOfNoRigidTransformIsInconsistentNotA500) {
  Rng rng(41);
  int inconsistent = 0;
  for (int set = 0; set < 8; ++set) {
    const std::string id = daemon_->CreateSession({{"configuration", "eye_in_hand"}});
    const std::string path = "/v1/sessions/" + id;
    for (int k = 0; k < 4 + set % 5; ++k) {  // one a request: the suite's body limit is 1000 bytes
      const PosePair pair{RandomPose(rng, kPi, 2.0), RandomPose(rng, kPi, 2.0), k};
      ASSERT_EQ(daemon_->Post(path + "/poses", PairJson(pair, PoseForm::kRotationVector)).status,
                201);
    }
    const HttpReply solve = daemon_->Post(path + "/solve", {{"method", "cdq"}, {"refine", false}});
    EXPECT_LT(solve.status, 500) << "set " << set << ": " << solve.body;
    if (solve.IsProblem(409) && solve.doc.value("type", "").ends_with("/inconsistent")) {
      ++inconsistent;
      EXPECT_NE(solve.doc.value("detail", "").find("Daniilidis"), std::string::npos) << solve.body;
    }
  }
  EXPECT_GT(inconsistent, 0) << "no set reached Daniilidis' inconsistent case";
}

TEST_F(DaemonErrorsTest, BodyOverTheLimitIs413) {
  json pairs = json::array();
  for (int k = 0; k < 10; ++k) pairs.push_back(OnePair());
  const std::string body = json{{"pairs", pairs}}.dump();
  ASSERT_GT(body.size(), 1000u);
  EXPECT_TRUE(daemon_->Send("POST", Path("/poses"), body, "application/json").IsProblem(413));
  std::string big_name(2000, 'n');
  EXPECT_TRUE(daemon_->Post("/v1/sessions", {{"name", big_name}, {"configuration", "eye_in_hand"}})
                  .IsProblem(413));
  EXPECT_EQ(daemon_->Get(Path()).doc["pose_count"], 0);
  // Under the limit the same daemon answers normally.
  EXPECT_EQ(daemon_->Post(Path("/poses"), OnePair()).status, 201);
}

TEST_F(DaemonErrorsTest, StreamedNdjsonOverTheLimitIs413) {
  std::string body;
  for (int k = 0; k < 10; ++k) body += OnePair().dump() + "\n";
  httplib::Client client = daemon_->Client();
  std::size_t sent = 0;
  const HttpReply reply = ToReply(client.Post(
      Path("/poses"),
      [&](std::size_t, httplib::DataSink& sink) {
        if (sent >= body.size()) {
          sink.done();
          return true;
        }
        const std::size_t n = std::min<std::size_t>(300, body.size() - sent);
        sent += n;
        return sink.write(body.data() + sent - n, n);
      },
      "application/x-ndjson"));
  // Either refused outright or cut off: never a 2xx for a body past the limit, never a 500.
  EXPECT_TRUE(reply.status == 0 || reply.IsProblem(413)) << reply.status << " " << reply.body;
}

TEST_F(DaemonErrorsTest, WrongContentTypeIs415) {
  const std::string pair = OnePair().dump();
  EXPECT_TRUE(daemon_->Send("POST", Path("/poses"), pair, "text/plain").IsProblem(415));
  EXPECT_TRUE(daemon_->Send("POST", Path("/poses"), pair, "").IsProblem(415));
  EXPECT_TRUE(
      daemon_->Send("POST", "/v1/sessions", "{\"configuration\":\"eye_in_hand\"}", "text/csv")
          .IsProblem(415));
  EXPECT_TRUE(
      daemon_->Send("PATCH", Path("/poses/0"), "{\"excluded\":true}", "text/plain").IsProblem(415));
  // A refused body does not poison the keep-alive connection it came on.
  httplib::Client client = daemon_->Client();
  client.set_keep_alive(true);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(ToReply(client.Post(Path("/poses"), pair, "text/plain")).status, 415);
    EXPECT_EQ(ToReply(client.Get(Path())).status, 200);
  }
  // Parameters and case do not matter.
  EXPECT_EQ(daemon_->Send("POST", Path("/poses"), pair, "Application/JSON; charset=utf-8").status,
            201);
}

TEST_F(DaemonErrorsTest, InvalidPairIs422WithThePath) {
  json pair = OnePair();
  pair["robot"]["rotation_vector"] = {1.0, "two", 3.0};
  HttpReply reply = daemon_->Post(Path("/poses"), pair);
  ASSERT_TRUE(reply.IsProblem(422));
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/robot/rotation_vector/1") << reply.body;
  EXPECT_FALSE(reply.doc["errors"][0]["message"].get<std::string>().empty());

  pair = OnePair();
  pair.erase("camera");
  reply = daemon_->Post(Path("/poses"), pair);
  ASSERT_TRUE(reply.IsProblem(422));
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/camera") << reply.body;

  json batch = {{"pairs", {OnePair(), OnePair()}}};
  batch["pairs"][1]["camera"]["translation"] = {0.0, 0.0};
  reply = daemon_->Post(Path("/poses"), batch);
  ASSERT_TRUE(reply.IsProblem(422));
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/pairs/1/camera/translation") << reply.body;

  reply = daemon_->Post("/v1/sessions", {{"configuration", "eye_on_head"}});
  ASSERT_TRUE(reply.IsProblem(422));
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/configuration");
  reply = daemon_->Post("/v1/sessions", {{"configuration", "eye_in_hand"}, {"colour", "red"}});
  ASSERT_TRUE(reply.IsProblem(422));
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/colour");
  reply = daemon_->Post("/v1/sessions", json::array());
  EXPECT_TRUE(reply.IsProblem(422));
  EXPECT_EQ(daemon_->Get(Path()).doc["pose_count"], 0);
}

TEST_F(DaemonErrorsTest, OperationalRoutes) {
  const HttpReply health = daemon_->Get("/healthz");
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.doc["status"], "ok");
  EXPECT_EQ(daemon_->Get("/readyz").status, 200);

  const HttpReply openapi = daemon_->Get("/v1/openapi.yaml");
  ASSERT_EQ(openapi.status, 200);
  EXPECT_NE(openapi.body.find("openapi: 3.1"), std::string::npos) << openapi.body.substr(0, 200);
  EXPECT_NE(openapi.body.find("/v1/sessions/{id}/calibration"), std::string::npos);

  daemon_->Get("/no/such/route");
  daemon_->Get(Path());
  const HttpReply metrics = daemon_->Get("/metrics");
  ASSERT_EQ(metrics.status, 200);
  EXPECT_EQ(metrics.Header("Content-Type").rfind("text/plain", 0), 0u);
  EXPECT_NE(metrics.body.find("handeye_http_requests_total"), std::string::npos) << metrics.body;
  EXPECT_NE(metrics.body.find("/v1/sessions/{id}"), std::string::npos);
  EXPECT_NE(metrics.body.find("status=\"404\""), std::string::npos) << metrics.body;

  const HttpReply page = daemon_->Get("/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.Header("Content-Type").rfind("text/html", 0), 0u);
}

// Any token can stand as a request line's method. Each used to become a label of its own, kept
// forever and written as sent: quotes and all, which broke the exposition format.
TEST_F(DaemonErrorsTest, MetricsCountUnknownMethodsAsOther) {
  for (const char* method : {"BREW", "GE\"T", "POST!/v1"}) {
    RawClient client(daemon_->port());
    ASSERT_TRUE(client.Send(std::string(method) + " /healthz HTTP/1.1\r\nHost: localhost\r\n\r\n"));
    client.ReadResponses(1, 5s);
  }
  const std::string metrics = daemon_->Get("/metrics").body;
  for (const char* method : {"BREW", "GE\"T", "POST!/v1"}) {
    EXPECT_EQ(metrics.find(std::string("method=\"") + method), std::string::npos) << metrics;
  }
  EXPECT_NE(metrics.find("method=\"other\""), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("method=\"GET\""), std::string::npos) << metrics;
}

// The sessions-by-state gauge counts every stored session, each state named, empty ones as 0.
double SessionsInState(const std::string& metrics, const std::string& state) {
  const std::string key = "handeye_sessions{state=\"" + state + "\"} ";
  const std::size_t at = metrics.find(key);
  return at == std::string::npos ? -1.0 : std::stod(metrics.substr(at + key.size()));
}

TEST(DaemonMetricsTest, SessionsByStateCountEveryStoredSession) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i)
    ids.push_back(daemon.CreateSession({{"configuration", "eye_in_hand"}}));
  Rng rng(5);
  RunScenario scenario;
  scenario.stops = 12;
  json pairs = json::array();
  for (const PosePair& pair : SimulateRun(scenario, rng).pairs) {
    pairs.push_back(PairJson(pair, PoseForm::kRotationVector));
  }
  ASSERT_EQ(daemon.Post("/v1/sessions/" + ids[0] + "/poses", {{"pairs", pairs}}).status, 201);
  ASSERT_EQ(daemon.WaitForCalibration(ids[0], 12).status, 200);
  ASSERT_EQ(daemon.Delete("/v1/sessions/" + ids[2]).status, 204);

  const std::string metrics = daemon.Get("/metrics").body;
  EXPECT_NE(metrics.find("# TYPE handeye_sessions gauge"), std::string::npos) << metrics;
  EXPECT_EQ(SessionsInState(metrics, "solved"), 1.0) << metrics;
  EXPECT_EQ(SessionsInState(metrics, "collecting"), 1.0) << metrics;
  for (const char* state : {"ready", "solving", "degenerate", "failed", "inconsistent"}) {
    EXPECT_EQ(SessionsInState(metrics, state), 0.0) << state << "\n" << metrics;
  }
  EXPECT_EQ(daemon.Stop(SIGTERM), 0) << daemon.Log();
}

}  // namespace
}  // namespace handeye::testing
