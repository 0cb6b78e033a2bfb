// The daemon's defences against hostile clients and web pages, and the small input rules of
// issue 11 (items 10-13): Host check (421, DNS rebinding) and Origin check (403) with
// --allowed-hosts; log lines a request path cannot forge; the dashboard's Content-Security-Policy
// on every dashboard response; loopback decided by the parsed address; empty tokens refused at
// start; the Bearer scheme in any case; angles beyond ±1e4°; duplicate JSON keys; the name limit
// in characters; a response for a client that half-closed after its request.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "daemon_fixture.h"
#include "raw_http_client.h"

namespace handeye::testing {
namespace {

class DaemonGuardTest : public SharedDaemonTest<> {
 protected:
  static std::string Port() { return std::to_string(daemon_->port()); }
  static HttpReply GetWithHost(const std::string& path, const std::string& host) {
    return daemon_->Get(path, {{"Host", host}});
  }
  static json ValidCamera() {
    return {{"translation", {0.0, 0.0, 0.4}}, {"quaternion_wxyz", {1.0, 0.0, 0.0, 0.0}}};
  }
};

TEST_F(DaemonGuardTest, HostThatIsNotTheDaemonsIs421) {
  for (const std::string& host :
       std::vector<std::string>{"evil.example:" + Port(), "evil.example",
                                "127.0.0.1.example.invalid:" + Port(), "localhost.evil.example"}) {
    const HttpReply reply = GetWithHost("/v1/sessions", host);
    EXPECT_TRUE(reply.IsProblem(421)) << host;
    EXPECT_NE(reply.doc.value("detail", "").find(host), std::string::npos) << reply.body;
  }
  for (const std::string& host :
       std::vector<std::string>{"127.0.0.1:" + Port(), "localhost:" + Port(), "LOCALHOST",
                                "[::1]:" + Port(), "localhost.:" + Port()}) {
    EXPECT_EQ(GetWithHost("/v1/sessions", host).status, 200) << host;
  }
  // The dashboard too: a rebound page must not read it either.
  EXPECT_TRUE(GetWithHost("/", "evil.example").IsProblem(421));
  // Probes answer whatever Host a container's prober sends.
  EXPECT_EQ(GetWithHost("/healthz", "10.1.2.3:8080").status, 200);
}

TEST_F(DaemonGuardTest, WriteFromAnotherOriginIs403AndChangesNothing) {
  const std::string body = json{{"configuration", "eye_in_hand"}, {"name", "rebound"}}.dump();
  const HttpReply before = daemon_->Get("/v1/sessions");
  for (const std::string& origin : std::vector<std::string>{
           "http://evil.example", "null", "https://127.0.0.1:" + Port(), "http://127.0.0.1:1"}) {
    const HttpReply reply =
        daemon_->Send("POST", "/v1/sessions", body, "application/json", {{"Origin", origin}});
    EXPECT_TRUE(reply.IsProblem(403)) << origin;
  }
  EXPECT_EQ(daemon_->Get("/v1/sessions").doc["sessions"].size(), before.doc["sessions"].size());
  // The daemon's own pages (Origin = its scheme and Host) and clients without Origin may write.
  EXPECT_EQ(daemon_
                ->Send("POST", "/v1/sessions", body, "application/json",
                       {{"Origin", "http://127.0.0.1:" + Port()}})
                .status,
            201);
  EXPECT_EQ(daemon_->Send("POST", "/v1/sessions", body, "application/json").status, 201);
  // Reads are not state-changing (the Host check covers them).
  EXPECT_EQ(daemon_->Get("/v1/sessions", {{"Origin", "http://evil.example"}}).status, 200);
}

TEST(DaemonAllowedHostsTest, FlagEnvironmentAndConfigKeyReplaceTheDefaults) {
  Daemon daemon;
  const std::string config =
      daemon.WriteFile("hosts.json", R"({"allowed_hosts": ["cell7.example", "10.0.0.7"]})");
  ASSERT_TRUE(daemon.Start({"--config", config}));
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Host", "cell7.example:8080"}}).status, 200);
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Host", "10.0.0.7"}}).status, 200);
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Host", "localhost"}}).status, 421);
  ASSERT_EQ(daemon.Stop(SIGTERM), 0);

  ASSERT_TRUE(daemon.Start({"--config", config, "--allowed-hosts", "a.example,b.example"}));
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Host", "b.example"}}).status, 200);
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Host", "cell7.example"}}).status, 421);
  ASSERT_EQ(daemon.Stop(SIGTERM), 0);

  setenv("HANDEYE_ALLOWED_HOSTS", "*", 1);
  const bool started = daemon.Start();
  unsetenv("HANDEYE_ALLOWED_HOSTS");
  ASSERT_TRUE(started);
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Host", "anything.example"}}).status, 200);
}

TEST_F(DaemonGuardTest, RequestPathCannotForgeALogLine) {
  const std::string path = "/v1/sessions/x%0d%0a2026-01-01T00:00:00.000Z%20critical%20FORGED%1b[2J";
  EXPECT_EQ(daemon_->Get(path).status, 404);
  std::string log = daemon_->Log();  // the access line follows the response: wait for it
  for (int attempt = 0; attempt < 200 && log.find("FORGED") == std::string::npos; ++attempt) {
    std::this_thread::sleep_for(10ms);
    log = daemon_->Log();
  }
  std::istringstream lines(log);
  std::string line;
  bool escaped_seen = false;
  while (std::getline(lines, line)) {
    EXPECT_NE(line.rfind("2026-01-01", 0), 0u) << "forged line: " << line;
    EXPECT_EQ(line.find('\x1b'), std::string::npos) << "raw escape sequence: " << line;
    escaped_seen = escaped_seen || line.find(
                                       "x\\r\\n2026-01-01T00:00:00.000Z critical FORGED"
                                       "\\x1B[2J") != std::string::npos;
  }
  EXPECT_TRUE(escaped_seen) << log;
}

TEST_F(DaemonGuardTest, EveryDashboardResponseCarriesTheContentSecurityPolicy) {
  const HttpReply page = daemon_->Get("/");
  ASSERT_EQ(page.status, 200);
  const std::vector<HttpReply> replies = {
      page,
      daemon_->Get("/ui/index.html"),
      daemon_->Get("/ui/app.js"),
      daemon_->Get("/ui/style.css"),
      daemon_->Get("/ui/missing.js"),
      daemon_->Get("/", {{"If-None-Match", page.Header("ETag")}}),
  };
  const std::vector<int> statuses = {200, 200, 200, 200, 404, 304};
  for (std::size_t k = 0; k < replies.size(); ++k) {
    EXPECT_EQ(replies[k].status, statuses[k]) << k;
    const std::string policy = replies[k].Header("Content-Security-Policy");
    EXPECT_NE(policy.find("frame-ancestors 'none'"), std::string::npos) << k << ": " << policy;
    EXPECT_NE(policy.find("default-src 'self'"), std::string::npos) << k << ": " << policy;
  }
  EXPECT_EQ(daemon_->Get("/v1/sessions").Header("Content-Security-Policy"), "");
}

TEST(DaemonStartRefusalTest, LoopbackByAddressAndNoEmptyToken) {
  Daemon daemon;
  struct Case {
    std::vector<std::string> args;
    std::string reason;
  };
  const std::string empty_token =
      daemon.WriteFile("empty.json", R"({"tokens": [{"token": "", "role": "admin"}]})");
  const std::vector<Case> cases = {
      {{"--listen", "127.0.0.1.example.invalid:0"}, "without API tokens"},
      {{"--listen", "127.evil.example:0"}, "without API tokens"},
      {{"--listen", "127.0.0.1:0", "--config", empty_token}, "must not be empty"},
  };
  for (const Case& c : cases) {
    const std::string log = daemon.dir() + "/refused.log";
    std::filesystem::remove(log);
    std::vector<std::string> args = c.args;
    args.insert(args.end(), {"--db", daemon.db_path()});
    EXPECT_EQ(WaitForExit(SpawnDaemon(args, log), 5s), 2) << c.args[1] << ReadWholeFile(log);
    EXPECT_NE(ReadWholeFile(log).find(c.reason), std::string::npos) << ReadWholeFile(log);
  }
}

TEST(DaemonBearerSchemeTest, SchemeIsCaseInsensitive) {
  Daemon daemon;
  const std::string config = daemon.WriteFile(
      "tokens.json", R"({"tokens": [{"token": "s3cret", "role": "read", "name": "t"}]})");
  ASSERT_TRUE(daemon.Start({"--config", config}));
  for (const std::string scheme : {"Bearer", "bearer", "BEARER", "bEaReR"}) {
    EXPECT_EQ(daemon.Get("/v1/sessions", {{"Authorization", scheme + " s3cret"}}).status, 200)
        << scheme;
  }
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Authorization", "Basic s3cret"}}).status, 401);
  EXPECT_EQ(daemon.Get("/v1/sessions", {{"Authorization", "bearer wrong"}}).status, 401);
}

TEST_F(DaemonGuardTest, AnglesBeyondTenThousandDegreesAre422) {
  const std::string id = daemon_->CreateSession({{"configuration", "eye_in_hand"}});
  struct Case {
    json robot;
    std::string path;
  };
  const std::vector<Case> cases = {
      {{{"format", "kuka"}, {"values", {500.0, 0.0, 300.0, 1e300, 0.0, 0.0}}}, "/robot/values/3"},
      {{{"format", "fanuc"}, {"values", {500.0, 0.0, 300.0, 0.0, 0.0, -2e4}}}, "/robot/values/5"},
      {{{"format", "ur"}, {"values", {0.5, 0.0, 0.3, 0.0, 200.0, 0.0}}}, "/robot/values/4"},
      {{{"translation", {0.5, 0.0, 0.3}},
        {"euler", {{"sequence", "ZYX"}, {"angles", {0.0, 1e300, 0.0}}}},
        {"angle_unit", "deg"}},
       "/robot/euler/angles/1"},
      {{{"translation", {0.5, 0.0, 0.3}}, {"rotation_vector", {0.0, 0.0, 1e300}}},
       "/robot/rotation_vector/2"},
  };
  for (const Case& c : cases) {
    const HttpReply reply = daemon_->Post("/v1/sessions/" + id + "/poses",
                                          {{"robot", c.robot}, {"camera", ValidCamera()}});
    ASSERT_TRUE(reply.IsProblem(422)) << c.robot.dump();
    EXPECT_EQ(reply.doc["errors"][0].value("path", ""), c.path) << reply.body;
    EXPECT_NE(reply.doc["errors"][0].value("message", "").find("±10000°"), std::string::npos)
        << reply.body;
  }
  // Several turns stay valid.
  const json turns = {{"format", "kuka"}, {"values", {500.0, 0.0, 300.0, 720.0, -9999.0, 0.0}}};
  EXPECT_EQ(
      daemon_->Post("/v1/sessions/" + id + "/poses", {{"robot", turns}, {"camera", ValidCamera()}})
          .status,
      201);
}

TEST_F(DaemonGuardTest, DuplicateJsonKeysAre422NamingTheKey) {
  const std::string id = daemon_->CreateSession({{"configuration", "eye_in_hand"}});
  struct Case {
    std::string path;
    std::string body;
    std::string key_path;
  };
  const std::string robot = R"({"format": "ur", "values": [0.5, 0, 0.3, 0, 0, 0]})";
  const std::vector<Case> cases = {
      {"/v1/sessions", R"({"name": "a", "configuration": "eye_in_hand", "name": "b"})", "/name"},
      {"/v1/sessions/" + id + "/poses",
       R"({"pairs": [{"robot": )" + robot + R"(, "camera": {"translation": [0, 0, 0.4],
         "quaternion_wxyz": [1, 0, 0, 0]}}, {"robot": )" +
           robot +
           R"(, "camera": {"translation": [0, 0, 0.4], "translation": [0, 0, 0.5],
         "quaternion_wxyz": [1, 0, 0, 0]}}]})",
       "/pairs/1/camera/translation"},
      {"/v1/sessions/" + id + "/poses",
       R"({"robot": {"format": "ur", "values": [0.5, 0, 0.3, 0, 0, 0], "format": "kuka"},
          "camera": {"translation": [0, 0, 0.4], "quaternion_wxyz": [1, 0, 0, 0]}})",
       "/robot/format"},
  };
  const std::size_t pairs_before = daemon_->AllPairs(id).size();
  for (const Case& c : cases) {
    const HttpReply reply = daemon_->Send("POST", c.path, c.body, "application/json");
    ASSERT_TRUE(reply.IsProblem(422)) << c.body;
    EXPECT_EQ(reply.doc["errors"][0].value("path", ""), c.key_path) << reply.body;
    EXPECT_NE(reply.doc.value("detail", "").find("duplicate key"), std::string::npos) << reply.body;
  }
  EXPECT_EQ(daemon_->AllPairs(id).size(), pairs_before);
  // The same key in different objects is no duplicate.
  EXPECT_EQ(daemon_
                ->Send("POST", "/v1/sessions",
                       R"({"name": "n", "configuration": "eye_in_hand",
                           "solver": {"method": "idq"}, "auto_solve": {"enabled": true}})",
                       "application/json")
                .status,
            201);
}

TEST_F(DaemonGuardTest, NameLimitCountsCharactersNotBytes) {
  std::string two_hundred;
  for (int k = 0; k < 200; ++k) two_hundred += "\xC3\xA9";  // é: 2 bytes, 1 character
  const HttpReply fits =
      daemon_->Post("/v1/sessions", {{"name", two_hundred}, {"configuration", "eye_in_hand"}});
  EXPECT_EQ(fits.status, 201) << fits.body;
  EXPECT_EQ(fits.doc.value("name", ""), two_hundred);
  const HttpReply too_long =
      daemon_->Post("/v1/sessions",
                    {{"name", two_hundred + "\xF0\x9F\xA4\x96"}, {"configuration", "eye_in_hand"}});
  EXPECT_TRUE(too_long.IsProblem(422)) << too_long.body;
}

TEST_F(DaemonGuardTest, ClientThatHalfClosesAfterItsRequestGetsTheResponse) {
  {
    RawClient client(daemon_->port());
    ASSERT_TRUE(client.Send(kHealthzRequest));
    client.ShutdownWrite();
    const std::vector<HttpReply> replies = client.ReadResponses(1, 5s);
    ASSERT_EQ(replies.size(), 1u);
    EXPECT_EQ(replies[0].status, 200);
  }
  const std::string body = json{{"configuration", "eye_in_hand"}, {"name", "half"}}.dump();
  RawClient client(daemon_->port());
  ASSERT_TRUE(
      client.Send("POST /v1/sessions HTTP/1.1\r\nHost: localhost\r\nContent-Type: "
                  "application/json\r\nContent-Length: " +
                  std::to_string(body.size()) + "\r\n\r\n" + body));
  client.ShutdownWrite();
  const std::vector<HttpReply> replies = client.ReadResponses(1, 5s);
  ASSERT_EQ(replies.size(), 1u);
  EXPECT_EQ(replies[0].status, 201) << replies[0].body;
}

}  // namespace
}  // namespace handeye::testing
