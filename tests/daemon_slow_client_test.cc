// Slow clients against the real daemon (server/deadline_server.h): a request trickled in one byte
// a second is answered 408 problem+json at --header-timeout / --request-timeout and its
// connection closed, so slow clients on every worker delay a normal client only until then; an
// idle keep-alive connection is closed silently; keep-alive and pipelining still work; SIGTERM
// does not wait for a slow client. Raw sockets play the slow clients.
#include <gtest/gtest.h>
#include <netinet/tcp.h>
#include <poll.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "daemon_fixture.h"
#include "raw_http_client.h"

namespace handeye::testing {
namespace {

void Report(const char* name, double seconds) {
  std::printf("figure: slow client: %s: %.2f s\n", name, seconds);
  ::testing::Test::RecordProperty(name, std::to_string(seconds));
}

TEST(DaemonSlowClientTest, HeadersTrickledInGet408AtTheHeaderTimeout) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--header-timeout", "2"}));
  RawClient slow(daemon.port());
  ASSERT_TRUE(slow.connected());

  const Exchange exchange = slow.Trickle(kHealthzRequest, std::chrono::seconds(1), 8s);

  EXPECT_TRUE(IsRequestTimeout(exchange, "the request headers did not arrive within 2 s"));
  EXPECT_LT(exchange.bytes_sent, kHealthzRequest.size());
  EXPECT_GE(exchange.seconds_to_answer, 1.9);
  EXPECT_LE(exchange.seconds_to_answer, 4.0);
  EXPECT_LE(exchange.seconds_to_close - exchange.seconds_to_answer, 0.5);
  Report("seconds_to_408_headers", exchange.seconds_to_answer);
  EXPECT_NE(daemon.Log().find("slow client 127.0.0.1:"), std::string::npos) << daemon.Log();
}

TEST(DaemonSlowClientTest, BodyTrickledInGets408AtTheRequestTimeout) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--request-timeout", "3"}));
  RawClient slow(daemon.port());
  ASSERT_TRUE(slow.connected());
  ASSERT_TRUE(slow.Send(
      "POST /v1/sessions HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
      "Content-Length: 100\r\n\r\n"));

  const Exchange exchange = slow.Trickle(std::string(100, ' '), std::chrono::seconds(1), 8s);

  EXPECT_TRUE(IsRequestTimeout(exchange, "the request did not arrive completely within 3 s"));
  EXPECT_LT(exchange.bytes_sent, 100u);
  EXPECT_GE(exchange.seconds_to_answer, 2.9);  // from the headers, sent just before
  EXPECT_LE(exchange.seconds_to_answer, 5.0);
  Report("seconds_to_408_body", exchange.seconds_to_answer);
  // The access line and the metrics say what the client got, not cpp-httplib's own 400. They are
  // written after the 408 went out, so give the worker a moment.
  HttpReply metrics;
  for (int attempt = 0; attempt < 100; ++attempt) {
    metrics = daemon.Get("/metrics");
    if (metrics.body.find("status=\"408\"") != std::string::npos) break;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_NE(metrics.body.find("status=\"408\""), std::string::npos) << metrics.body;
  ASSERT_EQ(daemon.Stop(SIGTERM), 0);
  EXPECT_NE(daemon.Log().find("POST /v1/sessions 408"), std::string::npos) << daemon.Log();
}

TEST(DaemonSlowClientTest, SlowClientsOnEveryWorkerAreCutAndAQueuedClientIsServed) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--threads", "2", "--header-timeout", "2"}));
  // Both slow clients are connected and have sent their first byte before the queued client
  // connects (a thread's late start on a loaded machine must not let the queued one in first);
  // then they trickle the rest from threads of their own.
  std::vector<std::unique_ptr<RawClient>> slow(2);
  std::vector<Exchange> slow_exchanges(2);
  std::vector<std::thread> slow_clients;
  for (std::unique_ptr<RawClient>& client : slow) {
    client = std::make_unique<RawClient>(daemon.port());
    ASSERT_TRUE(client->Send(kHealthzRequest.substr(0, 1)));
  }
  for (std::size_t k = 0; k < slow.size(); ++k) {
    slow_clients.emplace_back([&slow, &slow_exchanges, k] {
      slow_exchanges[k] = slow[k]->Trickle(kHealthzRequest.substr(1), std::chrono::seconds(1), 8s);
    });
  }
  std::this_thread::sleep_for(300ms);  // both workers now hold a slow client

  const auto start = Clock::now();
  const HttpReply queued = daemon.Get("/healthz");
  const double seconds_queued = SecondsSince(start);
  for (std::thread& client : slow_clients) client.join();

  EXPECT_EQ(queued.status, 200) << queued.body;
  EXPECT_GE(seconds_queued, 1.0) << "the slow clients did not occupy both workers";
  EXPECT_LE(seconds_queued, 4.0);
  Report("seconds_queued_behind_2_slow_clients", seconds_queued);
  for (const Exchange& exchange : slow_exchanges) {
    EXPECT_TRUE(IsRequestTimeout(exchange, "headers did not arrive"));
  }
  EXPECT_EQ(daemon.Get("/healthz").status, 200);
}

TEST(DaemonSlowClientTest, OneSlowClientDoesNotDelayOthersWithDefaultTimeouts) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  Exchange slow_exchange;
  std::thread slow_client([&] {
    RawClient slow(daemon.port());
    slow_exchange = slow.Trickle(kHealthzRequest, std::chrono::seconds(1), 2500ms);
  });
  std::this_thread::sleep_for(300ms);

  double slowest = 0;
  for (int k = 0; k < 5; ++k) {
    const auto start = Clock::now();
    EXPECT_EQ(daemon.Get("/healthz").status, 200);
    slowest = std::max(slowest, SecondsSince(start));
  }
  slow_client.join();

  EXPECT_LE(slowest, 1.0);
  Report("slowest_normal_request_beside_a_slow_client", slowest);
  EXPECT_EQ(slow_exchange.received, "") << "answered before the 10 s header timeout";
  EXPECT_FALSE(slow_exchange.closed);
}

TEST(DaemonSlowClientTest, IdleConnectionIsClosedAfterTheKeepAliveTimeoutWithoutA408) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--header-timeout", "1"}));
  RawClient idle(daemon.port());
  ASSERT_TRUE(idle.connected());

  const Exchange exchange = idle.ReadUntilClosed(10s);

  EXPECT_TRUE(exchange.closed);
  EXPECT_EQ(exchange.received, "") << "an idle connection has no request to answer";
  EXPECT_GE(exchange.seconds_to_close, 4.5);  // handeyed's keep-alive timeout is 5 s
  EXPECT_LE(exchange.seconds_to_close, 7.0);
  Report("seconds_until_idle_connection_closed", exchange.seconds_to_close);
}

TEST(DaemonSlowClientTest, KeepAliveAndPipelinedRequestsShareOneConnection) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--header-timeout", "2"}));
  RawClient client(daemon.port());
  ASSERT_TRUE(client.connected());
  for (int k = 0; k < 3; ++k) {  // one after the other, waiting between them
    ASSERT_TRUE(client.Send(kHealthzRequest));
    const std::vector<HttpReply> replies = client.ReadResponses(1, 5s);
    ASSERT_EQ(replies.size(), 1u) << "request " << k;
    EXPECT_EQ(replies[0].status, 200);
    EXPECT_NE(replies[0].Header("Connection"), "close");
    std::this_thread::sleep_for(k == 1 ? 2500ms : 100ms);  // longer than the header timeout
  }
  ASSERT_TRUE(client.Send(kHealthzRequest + kHealthzRequest + kHealthzRequest));  // pipelined
  const std::vector<HttpReply> pipelined = client.ReadResponses(3, 5s);
  ASSERT_EQ(pipelined.size(), 3u);
  for (const HttpReply& reply : pipelined) EXPECT_EQ(reply.status, 200) << reply.body;
}

TEST(DaemonSlowClientTest, SigtermWithASlowClientConnectedExitsPromptly) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  Exchange slow_exchange;
  std::thread slow_client([&] {
    RawClient slow(daemon.port());
    slow_exchange = slow.Trickle(kHealthzRequest, std::chrono::seconds(1), 8s);
  });
  std::this_thread::sleep_for(1500ms);

  const auto start = Clock::now();
  const int exit_status = daemon.Stop(SIGTERM);
  const double seconds_to_exit = SecondsSince(start);
  slow_client.join();

  EXPECT_EQ(exit_status, 0) << daemon.Log();
  EXPECT_LE(seconds_to_exit, 3.0) << "the stop waited for the slow client";
  Report("seconds_from_sigterm_to_exit", seconds_to_exit);
  EXPECT_TRUE(slow_exchange.closed);
  EXPECT_EQ(slow_exchange.received.find(" 408 "), std::string::npos) << "a stop is no timeout";
}

// Both settings reach the daemon from flags, environment and config file; zero is refused.
TEST(DaemonSlowClientTest, TimeoutSettingsMustBePositive) {
  Daemon daemon;
  const std::string zero_in_file = daemon.WriteFile("zero.json", R"({"request_timeout_s": 0})");
  const std::string valid_file =
      daemon.WriteFile("valid.json", R"({"header_timeout_s": 3, "request_timeout_s": 30})");
  struct Case {
    std::vector<std::string> args;
    const char* header_timeout_env;  // HANDEYE_HEADER_TIMEOUT, or nullptr for none
    int expected_exit;
  };
  const std::vector<Case> cases = {
      {{"--header-timeout", "0"}, nullptr, 2},          {{"--request-timeout", "-1"}, nullptr, 2},
      {{"--config", zero_in_file}, nullptr, 2},         {{}, "0", 2},
      {{"--config", valid_file, "--help"}, nullptr, 0},
  };
  for (const Case& c : cases) {
    if (c.header_timeout_env) setenv("HANDEYE_HEADER_TIMEOUT", c.header_timeout_env, 1);
    const pid_t pid = SpawnDaemon(c.args, daemon.dir() + "/refused.log");
    unsetenv("HANDEYE_HEADER_TIMEOUT");
    EXPECT_EQ(WaitForExit(pid, 5s), c.expected_exit)
        << (c.args.empty() ? "HANDEYE_HEADER_TIMEOUT" : c.args[0]) << "\n"
        << ReadWholeFile(daemon.dir() + "/refused.log");
  }
}

}  // namespace
}  // namespace handeye::testing
