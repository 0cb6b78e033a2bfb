// Two handeyed on one PostgreSQL database (issue 17): a session created through one is read
// through the other at once, and its ETag changes there with a pair stored here (its calibration
// too, with a solve stored here); clients stream
// pairs spread over both daemons while one of them is SIGKILLed and restarted again and again
// (a client whose daemon died sends its pair again to the other). Afterwards every acknowledged
// pair is readable once through either daemon, every session ends `solved` on all its pairs, and
// no session revision was solved twice at once (two solves reading one revision would each have
// marked the session `solving` after the other, see SolveAndRecord: distinct read revisions).
// Skipped where PostgreSQL is not installed.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>
#include <set>

#include "daemon_fixture.h"
#include "postgres_fixture.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

constexpr int kSessions = 4;
constexpr int kClientsPerSession = 2;
constexpr int kClients = kSessions * kClientsPerSession;
// Labelled `slow`; under a sanitizer a shortened form.
constexpr int kPairsPerClient = kSanitized ? 25 : 250;
constexpr int kKills = kSanitized ? 1 : 5;
constexpr auto kDeadline = kSanitized ? 240s : 60s;

// Short lease and catch-up: a killed daemon's claim passes in 2 s and its sessions are found
// within a second after.
const std::vector<std::string> kFlags = {"--solve-claim-lease", "2", "--catch-up-interval", "1",
                                         "--threads",           "16"};

std::string Path(const std::string& id, const std::string& rest = "") {
  return "/v1/sessions/" + id + rest;
}

HttpReply Post(int port, const std::string& path, const std::string& body) {
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(1, 0);
  client.set_read_timeout(10, 0);
  client.set_tcp_nodelay(true);
  return ToReply(client.Post(path, body, "application/json"));
}

struct Cell {
  Configuration configuration = Configuration::kEyeInHand;
  SimulatedRun run;
  std::string id;
};

class DaemonPostgresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    PostgresServer* server = PostgresServer::Shared();
    if (server == nullptr) GTEST_SKIP() << PostgresServer::SkipReason();
    const std::string uri = server->Database();
    for (Daemon& daemon : daemons_) {
      daemon.set_db(uri);
      ASSERT_TRUE(daemon.Start(kFlags));
    }
    for (std::size_t i = 0; i < 2; ++i) ports_[i] = daemons_[i].port();
  }

  Daemon daemons_[2];
  std::atomic<int> ports_[2] = {-1, -1};  // read by the clients while a daemon restarts
};

TEST_F(DaemonPostgresTest, ASessionCreatedThroughOneIsReadThroughTheOtherAtOnce) {
  Daemon& a = daemons_[0];
  Daemon& b = daemons_[1];
  const std::string id = a.CreateSession({{"name", "shared"}, {"configuration", "eye_in_hand"}});
  ASSERT_FALSE(id.empty());
  const HttpReply read = b.Get(Path(id));
  ASSERT_EQ(read.status, 200) << read.body;
  EXPECT_EQ(read.doc.value("name", ""), "shared");
  const std::string etag = read.Header("ETag");
  EXPECT_EQ(a.Get(Path(id)).Header("ETag"), etag);
  EXPECT_EQ(b.Get(Path(id), {{"If-None-Match", etag}}).status, 304);
  // A pair stored through b changes the revision a sees: no stale 304 there.
  Rng rng(7);
  const SimulatedRun run = SimulateRun(RunScenario{}, rng);
  ASSERT_EQ(b.Post(Path(id, "/poses"), PairJson(run.pairs[0], PoseForm::kMatrix, "p0")).status,
            201);
  const HttpReply after = a.Get(Path(id), {{"If-None-Match", etag}});
  EXPECT_EQ(after.status, 200);
  EXPECT_EQ(after.doc.value("pose_count", -1), 1) << after.body;
  EXPECT_EQ(a.AllPairs(id).size(), 1u);
}

// A calibration body kept by one daemon (server/calibration_cache.h) is not answered after the
// other stored a new solve: on a shared database a kept body is served only at the session
// revision it was rendered at.
TEST_F(DaemonPostgresTest, ACalibrationKeptByOneIsNotServedAfterASolveThroughTheOther) {
  Daemon& a = daemons_[0];
  Daemon& b = daemons_[1];
  const std::string id =
      a.CreateSession({{"configuration", "eye_in_hand"}, {"auto_solve", {{"enabled", false}}}});
  Rng rng(9);
  const SimulatedRun run = SimulateRun(RunScenario{}, rng);
  json pairs = json::array();
  for (const PosePair& pair : run.pairs) pairs.push_back(PairJson(pair));
  ASSERT_EQ(a.Post(Path(id, "/poses"), {{"pairs", pairs}}).status, 201);
  ASSERT_EQ(a.Post(Path(id, "/solve"), {{"method", "cdq"}}).status, 200);
  for (int ask = 0; ask < 2; ++ask) {
    EXPECT_EQ(a.Get(Path(id, "/calibration")).doc.value("method", ""), "cdq");
  }
  ASSERT_EQ(b.Post(Path(id, "/solve"), {{"method", "park"}}).status, 200);
  const HttpReply after = a.Get(Path(id, "/calibration"));
  ASSERT_EQ(after.status, 200) << after.body;
  EXPECT_EQ(after.doc.value("method", ""), "park");
  EXPECT_EQ(after.Header("ETag"), a.Get(Path(id)).Header("ETag"));
}

// PostgreSQL down: requests that need it answer 503 storage-unavailable with the reason, /readyz
// 503, /healthz still 200; once it is back, the same daemon serves again without a restart.
TEST_F(DaemonPostgresTest, AnUnreachableDatabaseIs503AndTheDaemonRecovers) {
  Daemon& a = daemons_[0];
  const std::string id = a.CreateSession({{"name", "outage"}, {"configuration", "eye_in_hand"}});
  ASSERT_FALSE(id.empty());
  PostgresServer* server = PostgresServer::Shared();
  server->Stop();
  const HttpReply down = a.Get(Path(id));
  EXPECT_TRUE(down.IsProblem(503)) << down.body;
  EXPECT_NE(down.doc.value("type", "").find("storage-unavailable"), std::string::npos) << down.body;
  EXPECT_NE(down.body.find("PostgreSQL unreachable"), std::string::npos) << down.body;
  EXPECT_EQ(a.Get("/readyz").status, 503);
  EXPECT_EQ(a.Get("/healthz").status, 200);
  ASSERT_TRUE(server->Restart());
  const auto deadline = std::chrono::steady_clock::now() + 15s;
  while (a.Get("/readyz").status != 200 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(a.Get("/readyz").status, 200);
  EXPECT_EQ(a.Get(Path(id)).status, 200);
  EXPECT_EQ(daemons_[1].Get(Path(id)).status, 200);
}

TEST_F(DaemonPostgresTest, PairsSpreadOverTwoDaemonsSurviveKillsAndEverySessionEndsSolved) {
  const auto deadline = std::chrono::steady_clock::now() + kDeadline;
  std::vector<Cell> cells(kSessions);
  for (int s = 0; s < kSessions; ++s) {
    Cell& cell = cells[static_cast<std::size_t>(s)];
    cell.configuration = s % 2 == 0 ? Configuration::kEyeInHand : Configuration::kEyeToHand;
    RunScenario scenario;
    scenario.configuration = cell.configuration;
    scenario.stops = kClientsPerSession * kPairsPerClient;
    Rng rng(4200 + static_cast<unsigned>(s));
    cell.run = SimulateRun(scenario, rng);
    cell.id = daemons_[s % 2].CreateSession(
        {{"name", "cell " + std::to_string(s)},
         {"configuration",
          cell.configuration == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand"},
         {"pairing", "consecutive"},
         {"solver", {{"refine", false}}}});
    ASSERT_FALSE(cell.id.empty());
  }

  // Clients: client c posts its stops of session c / 2, one pair per request, alternating the
  // daemons; a request without an answer (its daemon killed) goes to the other daemon.
  std::mutex acknowledged_mutex;
  std::map<std::string, std::set<std::string>> acknowledged;  // session id -> pair ids
  std::atomic<int> unexpected{0};
  std::atomic<int> clients_done{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      const Cell& cell = cells[static_cast<std::size_t>(c / kClientsPerSession)];
      for (int n = 0; n < kPairsPerClient; ++n) {
        const std::size_t stop = static_cast<std::size_t>(n) * std::size_t{kClientsPerSession} +
                                 static_cast<std::size_t>(c % kClientsPerSession);
        const std::string pair_id = "c" + std::to_string(c) + "-" + std::to_string(n);
        const std::string body = PairJson(cell.run.pairs[stop], PoseForm::kMatrix, pair_id).dump();
        int target = (c + n) % 2;
        HttpReply reply;
        while (std::chrono::steady_clock::now() < deadline) {
          reply = Post(ports_[target], Path(cell.id, "/poses"), body);
          if (reply.status == 201 || reply.status == 200) break;
          if (reply.status != 0 && reply.status != 503) {
            ++unexpected;
            ADD_FAILURE() << "POST " << pair_id << ": " << reply.status << " " << reply.body;
            break;
          }
          target = 1 - target;  // killed, or its database call failed: the other daemon
          std::this_thread::sleep_for(20ms);
        }
        if (reply.status == 201 || reply.status == 200) {
          std::lock_guard lock(acknowledged_mutex);
          acknowledged[cell.id].insert(pair_id);
        }
        std::this_thread::sleep_for(2ms);
      }
      ++clients_done;
    });
  }

  // The killer: SIGKILL one daemon, start it again on the same database, the other next time.
  int kills = 0;
  std::this_thread::sleep_for(300ms);
  for (int k = 0; k < kKills && clients_done < kClients; ++k) {
    Daemon& victim = daemons_[k % 2];
    victim.Stop(SIGKILL);
    ++kills;
    std::this_thread::sleep_for(200ms);  // requests meanwhile go to the other one
    ASSERT_TRUE(victim.Start(kFlags));
    ports_[k % 2] = victim.port();
    std::this_thread::sleep_for(400ms);
  }
  for (std::thread& client : clients) client.join();
  EXPECT_EQ(unexpected, 0);
  EXPECT_GE(kills, 1);
  std::printf("figure: daemon_postgres: %d pairs by %d clients over 2 daemons, %d kills\n",
              kClients * kPairsPerClient, kClients, kills);

  for (const Cell& cell : cells) {
    SCOPED_TRACE("session " + cell.id);
    const std::set<std::string>& acked = acknowledged[cell.id];
    EXPECT_EQ(acked.size(), static_cast<std::size_t>(kClientsPerSession * kPairsPerClient));
    // Every acknowledged pair once, through either daemon.
    std::size_t stored = 0;
    for (const Daemon& daemon : daemons_) {
      std::map<std::string, int> count;
      for (const json& pair : daemon.AllPairs(cell.id)) ++count[pair.value("id", "")];
      for (const std::string& pair_id : acked) EXPECT_EQ(count[pair_id], 1) << pair_id;
      stored = count.size();
    }
    // Solved on all of them, as both daemons see it.
    const auto remaining = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    for (const Daemon& daemon : daemons_) {
      const HttpReply calibration =
          daemon.WaitForCalibration(cell.id, static_cast<int>(stored), remaining);
      EXPECT_EQ(calibration.status, 200) << calibration.body;
      EXPECT_EQ(calibration.doc.value("pose_count", -1), static_cast<int>(stored));
    }
    std::string state;
    do {
      state = daemons_[1].Get(Path(cell.id)).doc.value("state", "");
      if (state == "solved") break;
      std::this_thread::sleep_for(20ms);
    } while (std::chrono::steady_clock::now() < deadline);
    EXPECT_EQ(state, "solved");
    // No revision solved twice at once.
    const HttpReply history = daemons_[0].Get(Path(cell.id, "/solves?limit=1000"));
    ASSERT_EQ(history.status, 200) << history.body;
    std::map<std::int64_t, int> solves_per_revision;
    for (const json& solve : history.doc["solves"]) {
      ++solves_per_revision[solve.value("read_revision", std::int64_t{0})];
    }
    for (const auto& [revision, solves] : solves_per_revision) {
      EXPECT_EQ(solves, 1) << "revision " << revision << " solved " << solves << " times";
    }
  }
  for (Daemon& daemon : daemons_) EXPECT_EQ(daemon.Stop(SIGTERM), 0) << daemon.Log();
}

}  // namespace
}  // namespace handeye::testing
