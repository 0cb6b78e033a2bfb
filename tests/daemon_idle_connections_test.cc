// Idle connections against the real daemon (issue 11 item 6; server/idle_connections.h): 2,000
// connections that send nothing, and a stream of 15 new idle connections a second, leave
// /healthz and a session GET fast (p99 under 1 s); the listen backlog is 1,024; one client
// address holding more than --max-connections-per-client connections is answered 503. Raw
// sockets play the idle clients, from 127.0.0.1 like the requests timed beside them (the
// default cap, 4096, leaves that room); the cap test plays clients at 127.0.0.5 and 127.0.0.6
// (all of 127.0.0.0/8 is this machine).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "daemon_fixture.h"
#include "raw_http_client.h"

namespace handeye::testing {
namespace {

// The test holds thousands of sockets: take what the hard limit allows.
void RaiseOpenFileLimit() {
  rlimit limit{};
  getrlimit(RLIMIT_NOFILE, &limit);
  limit.rlim_cur = limit.rlim_max;
  setrlimit(RLIMIT_NOFILE, &limit);
}

// Latencies of /healthz and of a session GET, each on a fresh connection (as a prober and a
// dashboard's first request), measured one after the other for `duration`.
struct Latencies {
  std::vector<double> healthz;
  std::vector<double> session;
  int failures = 0;

  static double Percentile(std::vector<double> seconds, double q) {
    if (seconds.empty()) return 1e9;
    std::sort(seconds.begin(), seconds.end());
    const auto at =
        static_cast<std::size_t>(std::lround(q * static_cast<double>(seconds.size() - 1)));
    return seconds[std::min(at, seconds.size() - 1)];
  }
  void Print(const char* what) const {
    std::printf(
        "figure: idle connections: %s: /healthz p50 %.1f ms p99 %.1f ms, session GET p50 %.1f "
        "ms p99 %.1f ms (%zu + %zu requests, %d failed)\n",
        what, Percentile(healthz, 0.5) * 1e3, Percentile(healthz, 0.99) * 1e3,
        Percentile(session, 0.5) * 1e3, Percentile(session, 0.99) * 1e3, healthz.size(),
        session.size(), failures);
  }
};

Latencies Measure(const Daemon& daemon, const std::string& session_id,
                  std::chrono::milliseconds duration) {
  Latencies latencies;
  const auto end = Clock::now() + duration;
  while (Clock::now() < end) {
    for (const std::string& path :
         std::vector<std::string>{"/healthz", "/v1/sessions/" + session_id}) {
      const auto start = Clock::now();
      const HttpReply reply = daemon.Get(path);
      const double seconds = SecondsSince(start);
      if (reply.status != 200) ++latencies.failures;
      (path == "/healthz" ? latencies.healthz : latencies.session).push_back(seconds);
    }
    std::this_thread::sleep_for(20ms);
  }
  return latencies;
}

TEST(DaemonIdleConnectionsTest, TwoThousandIdleConnectionsLeaveHealthzAndSessionsFast) {
  RaiseOpenFileLimit();
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  const std::string id = daemon.CreateSession({{"configuration", "eye_in_hand"}});
  std::vector<std::unique_ptr<RawClient>> idle;
  const auto start = Clock::now();
  for (int k = 0; k < 2000; ++k) {
    idle.push_back(std::make_unique<RawClient>(daemon.port()));
    ASSERT_TRUE(idle.back()->connected()) << "connection " << k << " refused or timed out";
  }
  std::printf("figure: idle connections: 2000 opened in %.2f s\n", SecondsSince(start));

  const Latencies latencies = Measure(daemon, id, 3s);  // within the 5 s keep-alive timeout

  const auto still_open = std::count_if(idle.begin(), idle.end(),
                                        [](const auto& client) { return client->OpenAndSilent(); });
  EXPECT_GE(still_open, 1990) << "the daemon dropped idle connections instead of holding them";
  latencies.Print("2000 held open");
  EXPECT_EQ(latencies.failures, 0);
  EXPECT_LT(Latencies::Percentile(latencies.healthz, 0.99), 1.0);
  EXPECT_LT(Latencies::Percentile(latencies.session, 0.99), 1.0);
  ::testing::Test::RecordProperty("idle_held", std::to_string(still_open));
}

TEST(DaemonIdleConnectionsTest, FifteenNewIdleConnectionsASecondLeaveHealthzAndSessionsFast) {
  RaiseOpenFileLimit();
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  const std::string id = daemon.CreateSession({{"configuration", "eye_in_hand"}});
  std::atomic<bool> done{false};
  std::atomic<int> opened{0};
  std::thread churn([&] {
    std::vector<std::unique_ptr<RawClient>> idle;  // kept open by the client; the daemon closes
    auto next = Clock::now();
    for (int k = 0; !done; ++k) {
      idle.push_back(std::make_unique<RawClient>(daemon.port()));
      if (idle.back()->connected()) ++opened;
      next += std::chrono::microseconds(1000000 / 15);
      std::this_thread::sleep_until(next);
    }
  });
  // 64 workers, each held 5 s by an idle connection, were all taken after 64 / 15 = 4.3 s.
  const Latencies latencies = Measure(daemon, id, 12s);
  done = true;
  churn.join();

  latencies.Print("15 new a second for 12 s");
  EXPECT_GE(opened.load(), 15 * 11);
  EXPECT_EQ(latencies.failures, 0);
  EXPECT_LT(Latencies::Percentile(latencies.healthz, 0.99), 1.0);
  EXPECT_LT(Latencies::Percentile(latencies.session, 0.99), 1.0);
}

TEST(DaemonIdleConnectionsTest, ListenBacklogIsAtLeast1024) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  // ss shows a listening socket's backlog as its Send-Q.
  const std::string out = daemon.dir() + "/ss.txt";
  const std::string command =
      "ss -ltnH 'sport = :" + std::to_string(daemon.port()) + "' > " + out + " 2>&1";
  if (std::system(command.c_str()) != 0) GTEST_SKIP() << "ss (iproute2) is not available";
  std::istringstream line(ReadWholeFile(out));
  std::string state;
  long receive_queue = -1;
  long backlog = -1;
  line >> state >> receive_queue >> backlog;
  EXPECT_EQ(state, "LISTEN") << ReadWholeFile(out);
  EXPECT_GE(backlog, 1024) << ReadWholeFile(out);
}

TEST(DaemonIdleConnectionsTest, ConnectionsBeyondThePerClientCapAre503) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--max-connections-per-client", "4"}));
  std::vector<std::unique_ptr<RawClient>> held;
  for (int k = 0; k < 4; ++k) {
    held.push_back(std::make_unique<RawClient>(daemon.port(), "127.0.0.5"));
    ASSERT_TRUE(held.back()->connected());
    // Answered, so admitted (and still open: keep-alive), whatever the machine's load.
    ASSERT_TRUE(held.back()->Send(kHealthzRequest));
    ASSERT_EQ(held.back()->ReadResponses(1, 10s).size(), 1u) << "connection " << k;
  }
  RawClient fifth(daemon.port(), "127.0.0.5");
  ASSERT_TRUE(fifth.connected());
  ASSERT_TRUE(fifth.Send(kHealthzRequest));
  const Exchange refused = fifth.ReadUntilClosed(5s);
  const std::vector<HttpReply> replies = ParseResponses(refused.received);
  ASSERT_EQ(replies.size(), 1u) << refused.received;
  EXPECT_TRUE(replies[0].IsProblem(503));
  EXPECT_EQ(replies[0].doc.value("type", ""), "https://handeye.dev/problems/too-many-connections");
  EXPECT_EQ(replies[0].Header("Connection"), "close");
  EXPECT_TRUE(refused.closed);

  // Another address is served; so is this one once it closed a connection.
  RawClient other(daemon.port(), "127.0.0.6");
  ASSERT_TRUE(other.Send(kHealthzRequest));
  ASSERT_EQ(other.ReadResponses(1, 5s).size(), 1u);
  held.pop_back();
  // The daemon uncounts the closed connection once it sees the close: until then a new one may
  // still be refused. Within 10 s (a loaded sanitized run), one must be served.
  int served_status = 0;
  for (const auto deadline = std::chrono::steady_clock::now() + 10s;
       served_status != 200 && std::chrono::steady_clock::now() < deadline;) {
    RawClient again(daemon.port(), "127.0.0.5");
    ASSERT_TRUE(again.Send(kHealthzRequest));
    const std::vector<HttpReply> served = again.ReadResponses(1, 5s);
    ASSERT_EQ(served.size(), 1u);
    served_status = served[0].status;
    if (served_status != 200) {
      EXPECT_TRUE(served[0].IsProblem(503)) << served[0].body;
      std::this_thread::sleep_for(50ms);
    }
  }
  EXPECT_EQ(served_status, 200) << "a connection closed 10 s ago is still counted";
  EXPECT_NE(daemon.Log().find("more than 4 open from one address"), std::string::npos)
      << daemon.Log();
}

}  // namespace
}  // namespace handeye::testing
