// Bearer tokens with roles from the config file (read: GET only; write: poses and solves; admin:
// delete), and the refusal to listen on a public address without tokens.
#include <gtest/gtest.h>

#include <memory>

#include "daemon_fixture.h"
#include "solver/simulation.h"

namespace handeye::testing {
namespace {

constexpr const char* kTokens = R"({"tokens": [
  {"token": "r", "role": "read", "name": "dashboard"},
  {"token": "w", "role": "write", "name": "cell"},
  {"token": "a", "role": "admin", "name": "operator"}]})";

class DaemonAuthTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    daemon_ = std::make_unique<Daemon>();
    const std::string config = daemon_->WriteFile("handeyed.json", kTokens);
    ASSERT_TRUE(daemon_->Start({"--config", config, "--durability", "normal"}));
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(daemon_->Stop(SIGTERM), 0) << daemon_->Log();
    daemon_.reset();
  }
  void SetUp() override { ASSERT_TRUE(daemon_ && daemon_->running()); }
  void TearDown() override { daemon_->set_token(""); }

  // A session created with the write token.
  static std::string NewSession() {
    daemon_->set_token("w");
    std::string id = daemon_->CreateSession({{"configuration", "eye_in_hand"}});
    daemon_->set_token("");
    return id;
  }
  static json OnePair() {
    Rng rng(5);
    RunScenario scenario;
    scenario.stops = 1;
    return PairJson(SimulateRun(scenario, rng).pairs[0]);
  }

  static std::unique_ptr<Daemon> daemon_;
};
std::unique_ptr<Daemon> DaemonAuthTest::daemon_;

TEST_F(DaemonAuthTest, NoTokenIs401) {
  const std::string id = NewSession();
  const HttpReply list = daemon_->Get("/v1/sessions");
  ASSERT_TRUE(list.IsProblem(401));
  EXPECT_EQ(list.Header("WWW-Authenticate").rfind("Bearer", 0), 0u);
  EXPECT_TRUE(daemon_->Get("/v1/sessions/" + id).IsProblem(401));
  EXPECT_TRUE(daemon_->Post("/v1/sessions/" + id + "/poses", OnePair()).IsProblem(401));
  EXPECT_TRUE(daemon_->Get("/metrics").IsProblem(401));
  daemon_->set_token("wrong");
  EXPECT_TRUE(daemon_->Get("/v1/sessions").IsProblem(401));
  // A token in the wrong scheme is no token.
  daemon_->set_token("");
  EXPECT_TRUE(daemon_->Send("GET", "/v1/sessions", "", "", {{"Authorization", "Basic cjpy"}})
                  .IsProblem(401));
  // Nothing was stored by the refused POST.
  daemon_->set_token("r");
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id).doc["pose_count"], 0);
}

TEST_F(DaemonAuthTest, ProbesArePublic) {
  EXPECT_EQ(daemon_->Get("/healthz").status, 200);
  EXPECT_EQ(daemon_->Get("/readyz").status, 200);
}

TEST_F(DaemonAuthTest, ReadTokenReadsButDoesNotWrite) {
  const std::string id = NewSession();
  daemon_->set_token("r");
  EXPECT_EQ(daemon_->Get("/v1/sessions").status, 200);
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id).status, 200);
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id + "/poses").status, 200);
  EXPECT_EQ(daemon_->Get("/v1/openapi.yaml").status, 200);
  EXPECT_EQ(daemon_->Get("/metrics").status, 200);
  const HttpReply post = daemon_->Post("/v1/sessions/" + id + "/poses", OnePair());
  ASSERT_TRUE(post.IsProblem(403));
  EXPECT_NE(post.doc["detail"].get<std::string>().find("read"), std::string::npos) << post.body;
  EXPECT_TRUE(daemon_->Post("/v1/sessions", {{"configuration", "eye_in_hand"}}).IsProblem(403));
  EXPECT_TRUE(daemon_->Post("/v1/sessions/" + id + "/solve", json::object()).IsProblem(403));
  EXPECT_TRUE(
      daemon_->Patch("/v1/sessions/" + id + "/poses/0", {{"excluded", true}}).IsProblem(403));
  EXPECT_TRUE(daemon_->Delete("/v1/sessions/" + id).IsProblem(403));
  // NDJSON goes through the same check.
  EXPECT_TRUE(daemon_
                  ->Send("POST", "/v1/sessions/" + id + "/poses", OnePair().dump() + "\n",
                         "application/x-ndjson")
                  .IsProblem(403));
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id).doc["pose_count"], 0);
  // A refused body does not spill into the next request of a keep-alive connection.
  httplib::Client client = daemon_->Client();
  client.set_keep_alive(true);
  client.set_bearer_token_auth("r");
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(
        client.Post("/v1/sessions/" + id + "/poses", OnePair().dump(), "application/json")->status,
        403);
    EXPECT_EQ(client.Get("/v1/sessions/" + id)->status, 200);
  }
}

TEST_F(DaemonAuthTest, WriteTokenWritesButDoesNotDelete) {
  daemon_->set_token("w");
  const std::string id = daemon_->CreateSession({{"configuration", "eye_in_hand"}});
  ASSERT_FALSE(id.empty());
  EXPECT_EQ(daemon_->Post("/v1/sessions/" + id + "/poses", OnePair()).status, 201);
  EXPECT_EQ(daemon_
                ->Send("POST", "/v1/sessions/" + id + "/poses", OnePair().dump() + "\n",
                       "application/x-ndjson")
                .status,
            201);
  EXPECT_EQ(daemon_->Patch("/v1/sessions/" + id + "/poses/0", {{"excluded", true}}).status, 200);
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id).status, 200);
  EXPECT_TRUE(daemon_->Delete("/v1/sessions/" + id).IsProblem(403));
}

TEST_F(DaemonAuthTest, AdminTokenDeletes) {
  const std::string id = NewSession();
  daemon_->set_token("a");
  EXPECT_EQ(daemon_->Get("/v1/sessions/" + id).status, 200);
  EXPECT_EQ(daemon_->Post("/v1/sessions/" + id + "/poses", OnePair()).status, 201);
  EXPECT_EQ(daemon_->Delete("/v1/sessions/" + id).status, 204);
  EXPECT_TRUE(daemon_->Get("/v1/sessions/" + id).IsProblem(404));
}

TEST_F(DaemonAuthTest, UnknownRouteWithoutTokenIsStillAProblem) {
  const HttpReply reply = daemon_->Get("/nothing/here");
  EXPECT_TRUE(reply.status == 401 || reply.status == 404) << reply.status;
  EXPECT_TRUE(reply.IsProblem(reply.status));
}

// ---- listening on a public address ----

TEST(DaemonListenTest, PublicAddressWithoutTokensRefusesToStart) {
  Daemon scratch;  // only for its temporary directory
  const int port = FreePort();
  const pid_t pid =
      SpawnDaemon({"--listen", "0.0.0.0:" + std::to_string(port), "--db", scratch.db_path()},
                  scratch.log_path());
  EXPECT_EQ(WaitForExit(pid, 10s), 2);
  EXPECT_NE(scratch.Log().find("token"), std::string::npos) << scratch.Log();
}

TEST(DaemonListenTest, PublicAddressStartsWithInsecureOrTokens) {
  for (const bool with_tokens : {false, true}) {
    Daemon scratch;
    const int port = FreePort();
    std::vector<std::string> args = {"--listen", "0.0.0.0:" + std::to_string(port), "--db",
                                     scratch.db_path()};
    if (with_tokens) {
      args.emplace_back("--config");
      args.push_back(scratch.WriteFile("tokens.json", kTokens));
    } else {
      args.emplace_back("--insecure");
    }
    const pid_t pid = SpawnDaemon(args, scratch.log_path());
    bool answered = false;
    for (int k = 0; k < 500 && !answered; ++k) {
      httplib::Client probe("127.0.0.1", port);
      auto res = probe.Get("/healthz");
      answered = res && res->status == 200;
      if (!answered) std::this_thread::sleep_for(10ms);
    }
    EXPECT_TRUE(answered) << scratch.Log();
    kill(pid, SIGTERM);
    EXPECT_EQ(WaitForExit(pid, 10s), 0) << scratch.Log();
  }
}

TEST(DaemonListenTest, BadConfigurationExits2) {
  Daemon scratch;
  const std::string db = scratch.db_path();
  const std::string bad_role =
      scratch.WriteFile("bad.json", R"({"tokens": [{"token": "x", "role": "root"}]})");
  const std::string unknown_key = scratch.WriteFile("unknown.json", R"({"colour": "red"})");
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--listen", "127.0.0.1:notaport", "--db", db},
           {"--config", bad_role, "--db", db},
           {"--config", unknown_key, "--db", db},
           {"--config", scratch.dir() + "/missing.json", "--db", db},
           {"--no-such-flag"}}) {
    const pid_t pid = SpawnDaemon(args, scratch.log_path());
    EXPECT_EQ(WaitForExit(pid, 10s), 2) << args[0];
  }
  const pid_t help = SpawnDaemon({"--help"}, scratch.log_path());
  EXPECT_EQ(WaitForExit(help, 10s), 0);
  EXPECT_NE(scratch.Log().find("--body-limit"), std::string::npos);
}

}  // namespace
}  // namespace handeye::testing
