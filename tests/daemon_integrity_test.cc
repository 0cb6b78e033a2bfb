// The daemon keeps its data whole and its results current (issue 11): a pair id taken by a pair of
// different content is 409 `conflict` and stores nothing (single, batch, NDJSON); ids over 256
// bytes are 422; a session holds at most max_pairs_per_session pairs (409 `session-full`); a -wal
// beside an empty or missing database stops the start; every start logs what it found; a manual
// solve whose pairs changed while it ran never becomes the latest calibration, and the session is
// solved again on its current pairs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <thread>

#include "daemon_fixture.h"
#include "solver/simulation.h"
#include "sqlite_pages.h"

namespace handeye::testing {
namespace {

std::string Path(const std::string& id, const std::string& rest = "") {
  return "/v1/sessions/" + id + rest;
}

std::vector<PosePair> Stops(int count, std::uint64_t seed = 7) {
  Rng rng(seed);
  return SimulateRun(RealisticCellScenario(Configuration::kEyeInHand, count), rng).pairs;
}

json Batch(const std::vector<PosePair>& stops, int first, int count, const std::string& prefix) {
  json pairs = json::array();
  for (int k = first; k < first + count; ++k) {
    pairs.push_back(PairJson(stops[static_cast<std::size_t>(k)], PoseForm::kMatrix,
                             prefix + std::to_string(k)));
  }
  return {{"pairs", pairs}};
}

json ManualSession() {
  return {{"name", "integrity"},
          {"configuration", "eye_in_hand"},
          {"auto_solve", {{"enabled", false}}}};
}

class DaemonIntegrityTest : public ::testing::Test {
 protected:
  Daemon daemon_;
};

TEST_F(DaemonIntegrityTest, SameIdWithOtherContentIs409ConflictAndStoresNothing) {
  ASSERT_TRUE(daemon_.Start());
  const std::string id = daemon_.CreateSession(ManualSession());
  const std::vector<PosePair> stops = Stops(12);
  ASSERT_EQ(daemon_.Post(Path(id, "/poses"), Batch(stops, 0, 4, "stop-")).status, 201);

  // The controller rebooted and counts from 0 again: stop-1 is a new stop.
  json batch = Batch(stops, 4, 3, "new-");
  batch["pairs"][2]["id"] = "stop-1";
  HttpReply reply = daemon_.Post(Path(id, "/poses"), batch);
  ASSERT_TRUE(reply.IsProblem(409)) << reply.body;
  EXPECT_EQ(reply.doc["type"], "https://handeye.dev/problems/conflict");
  EXPECT_EQ(reply.doc["batch_index"], 2);
  EXPECT_EQ(reply.doc["id"], "stop-1");
  EXPECT_EQ(reply.doc["stored_index"], 1);
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/pairs/2/id");
  EXPECT_NE(reply.doc["detail"].get<std::string>().find("stop-1"), std::string::npos);
  EXPECT_EQ(daemon_.AllPairs(id).size(), 4u);  // new-4 and new-5 were not stored either

  // One pair alone.
  json single = PairJson(stops[9], PoseForm::kMatrix, "stop-0");
  reply = daemon_.Post(Path(id, "/poses"), single);
  ASSERT_TRUE(reply.IsProblem(409)) << reply.body;
  EXPECT_EQ(reply.doc["batch_index"], 0);
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/id");

  // Within one batch.
  batch = Batch(stops, 4, 3, "b-");
  batch["pairs"][2]["id"] = "b-4";
  reply = daemon_.Post(Path(id, "/poses"), batch);
  ASSERT_TRUE(reply.IsProblem(409)) << reply.body;
  EXPECT_EQ(reply.doc["batch_index"], 2);
  EXPECT_EQ(reply.doc["earlier_batch_index"], 0);
  EXPECT_EQ(daemon_.AllPairs(id).size(), 4u);

  // The same content in another pose form is still a duplicate.
  reply = daemon_.Post(Path(id, "/poses"), PairJson(stops[1], PoseForm::kUr, "stop-1"));
  EXPECT_EQ(reply.status, 201) << reply.body;
  EXPECT_EQ(reply.doc["duplicates"], 1);
  EXPECT_EQ(reply.doc["indices"][0], 1);

  // NDJSON: the chunk holding the conflict stores nothing; the answer names its line.
  const std::string ndjson = PairJson(stops[7], PoseForm::kMatrix, "n-7").dump() + "\n" +
                             PairJson(stops[8], PoseForm::kMatrix, "stop-2").dump() + "\n";
  reply = daemon_.Send("POST", Path(id, "/poses"), ndjson, "application/x-ndjson");
  ASSERT_TRUE(reply.IsProblem(409)) << reply.body;
  EXPECT_EQ(reply.doc["line"], 2);
  EXPECT_EQ(reply.doc["id"], "stop-2");
  EXPECT_EQ(reply.doc["accepted"], 0);
  EXPECT_EQ(daemon_.AllPairs(id).size(), 4u);
}

TEST_F(DaemonIntegrityTest, IdsOver256BytesAre422NamingTheField) {
  ASSERT_TRUE(daemon_.Start());
  const std::string id = daemon_.CreateSession(ManualSession());
  const std::vector<PosePair> stops = Stops(3);
  json batch = Batch(stops, 0, 3, "s");
  batch["pairs"][1]["id"] = std::string(4 << 20, 'x');  // 4 MB
  HttpReply reply = daemon_.Post(Path(id, "/poses"), batch);
  ASSERT_TRUE(reply.IsProblem(422)) << reply.body.substr(0, 300);
  EXPECT_EQ(reply.doc["errors"][0]["path"], "/pairs/1/id");
  EXPECT_LT(reply.body.size(), 4096u);  // the id is not echoed back
  EXPECT_EQ(daemon_.AllPairs(id).size(), 0u);
  batch["pairs"][1]["id"] = std::string(256, 'y');
  EXPECT_EQ(daemon_.Post(Path(id, "/poses"), batch).status, 201);
}

TEST_F(DaemonIntegrityTest, MaxPairsPerSessionGives409SessionFullAtomically) {
  ASSERT_TRUE(daemon_.Start({"--max-pairs-per-session", "5"}));
  const std::string id = daemon_.CreateSession(ManualSession());
  const std::vector<PosePair> stops = Stops(8);
  ASSERT_EQ(daemon_.Post(Path(id, "/poses"), Batch(stops, 0, 3, "p")).status, 201);
  HttpReply reply = daemon_.Post(Path(id, "/poses"), Batch(stops, 3, 3, "p"));
  ASSERT_TRUE(reply.IsProblem(409)) << reply.body;
  EXPECT_EQ(reply.doc["type"], "https://handeye.dev/problems/session-full");
  EXPECT_EQ(daemon_.AllPairs(id).size(), 3u);  // atomic: none of the three
  EXPECT_EQ(daemon_.Post(Path(id, "/poses"), Batch(stops, 3, 2, "p")).status, 201);
  reply = daemon_.Post(Path(id, "/poses"), PairJson(stops[6]));
  EXPECT_TRUE(reply.IsProblem(409)) << reply.body;
  reply = daemon_.Send("POST", Path(id, "/poses"), PairJson(stops[7]).dump() + "\n",
                       "application/x-ndjson");
  EXPECT_TRUE(reply.IsProblem(409)) << reply.body;
  EXPECT_EQ(daemon_.AllPairs(id).size(), 5u);
  // Retries of stored pairs are still acknowledged.
  EXPECT_EQ(daemon_.Post(Path(id, "/poses"), Batch(stops, 0, 2, "p")).status, 201);
  // The default is 20000, in --help; the environment sets it too.
  daemon_.Stop();
  setenv("HANDEYE_MAX_PAIRS_PER_SESSION", "4", 1);
  ASSERT_TRUE(daemon_.Start());
  unsetenv("HANDEYE_MAX_PAIRS_PER_SESSION");
  const std::string other = daemon_.CreateSession(ManualSession());
  EXPECT_TRUE(daemon_.Post(Path(other, "/poses"), Batch(stops, 0, 5, "q")).IsProblem(409));
  EXPECT_EQ(daemon_.Post(Path(other, "/poses"), Batch(stops, 0, 4, "q")).status, 201);
}

// The count is logged by the catch-up thread, off the path to listening: waited for.
bool LogShowsWithin(const Daemon& daemon, const std::string& text, std::chrono::seconds allowance) {
  const auto deadline = std::chrono::steady_clock::now() + allowance;
  while (daemon.Log().find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

TEST_F(DaemonIntegrityTest, EveryStartLogsWhatItFound) {
  ASSERT_TRUE(daemon_.Start());
  EXPECT_TRUE(LogShowsWithin(daemon_, "holds 0 sessions and 0 pose pairs", 30s)) << daemon_.Log();
  const std::vector<PosePair> stops = Stops(7);
  const std::string a = daemon_.CreateSession(ManualSession());
  const std::string b = daemon_.CreateSession(ManualSession());
  ASSERT_EQ(daemon_.Post(Path(a, "/poses"), Batch(stops, 0, 7, "")).status, 201);
  ASSERT_EQ(daemon_.Post(Path(b, "/poses"), Batch(stops, 0, 3, "")).status, 201);
  ASSERT_TRUE(daemon_.Restart());
  EXPECT_TRUE(LogShowsWithin(daemon_, "holds 2 sessions and 10 pose pairs", 30s)) << daemon_.Log();
}

// After a crash the database lost its main file (0 bytes, or gone) but not its log: the daemon
// must not start afresh on an empty database.
TEST_F(DaemonIntegrityTest, AWalBesideAnEmptyOrMissingDatabaseIsRefusedAtStart) {
  ASSERT_TRUE(daemon_.Start());
  const std::string id = daemon_.CreateSession(ManualSession());
  ASSERT_EQ(daemon_.Post(Path(id, "/poses"), Batch(Stops(5), 0, 5, "")).status, 201);
  daemon_.Stop(SIGKILL);  // leaves handeye.db-wal
  const std::string db = daemon_.db_path();
  ASSERT_TRUE(std::filesystem::exists(db + "-wal"));
  const std::string wal = ReadWholeFile(db + "-wal");
  for (const bool remove : {false, true}) {
    if (remove) {
      std::filesystem::remove(db);
    } else {
      std::filesystem::resize_file(db, 0);
    }
    const std::string log = daemon_.dir() + "/refused.log";
    const pid_t pid = SpawnDaemon({"--listen", "127.0.0.1:0", "--db", db}, log);
    EXPECT_EQ(WaitForExit(pid, std::chrono::seconds(20)), 1);
    const std::string output = ReadWholeFile(log);
    EXPECT_NE(output.find(db + "-wal"), std::string::npos) << output;
    EXPECT_NE(output.find(db + " "), std::string::npos) << output;
    EXPECT_EQ(ReadWholeFile(db + "-wal"), wal);  // the log is kept for the operator
  }
}

// A damaged page past the schema (issue 18: no full check before listening): by default the
// daemon listens at once, its background check finds the damage, logs it and /readyz turns 503;
// with --integrity-check startup it refuses to start, as every start did before.
TEST_F(DaemonIntegrityTest, ADamagedPageTurnsReadyzTo503OrRefusesAStartupCheck) {
  ASSERT_TRUE(daemon_.Start());
  const std::vector<PosePair> stops = Stops(100);
  for (int k = 0; k < 5; ++k) {
    const std::string id = daemon_.CreateSession(ManualSession());
    ASSERT_EQ(daemon_.Post(Path(id, "/poses"), Batch(stops, 0, 100, "")).status, 201);
  }
  EXPECT_EQ(daemon_.Get("/readyz").status, 200);
  ASSERT_EQ(daemon_.Stop(SIGTERM), 0);  // checkpoints the log into the main file
  DamageRootPage(daemon_.db_path(), "pairs");
  ASSERT_TRUE(daemon_.Start());
  EXPECT_EQ(daemon_.Get("/healthz").status, 200);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  int readyz = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    readyz = daemon_.Get("/readyz").status;
    if (readyz == 503) break;
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(readyz, 503) << daemon_.Log();
  EXPECT_NE(daemon_.Get("/readyz").body.find("integrity check"), std::string::npos);
  EXPECT_NE(daemon_.Log().find("database integrity check failed"), std::string::npos)
      << daemon_.Log();
  daemon_.Stop(SIGTERM);

  const std::string log = daemon_.dir() + "/startup-check.log";
  const pid_t pid = SpawnDaemon(
      {"--listen", "127.0.0.1:0", "--db", daemon_.db_path(), "--integrity-check", "startup"}, log);
  EXPECT_EQ(WaitForExit(pid, std::chrono::seconds(20)), 1);
  EXPECT_NE(ReadWholeFile(log).find("quick_check"), std::string::npos) << ReadWholeFile(log);
}

// A manual solve reads the pairs, then (the test hook) waits 3 s before solving and storing; the
// test changes the pairs meanwhile. Its result is stored as stale, never the latest calibration,
// and the session is solved again on the current pairs.
class StaleSolveTest : public DaemonIntegrityTest {
 protected:
  void SetUp() override {
    setenv("HANDEYE_TEST_MANUAL_SOLVE_PAUSE_MS", "3000", 1);
    const ::testing::AssertionResult started = daemon_.Start();
    unsetenv("HANDEYE_TEST_MANUAL_SOLVE_PAUSE_MS");
    ASSERT_TRUE(started);
    id_ = daemon_.CreateSession(
        {{"name", "stale"}, {"configuration", "eye_in_hand"}, {"solver", {{"refine", false}}}});
    stops_ = Stops(40, 11);
    ASSERT_EQ(daemon_.Post(Path(id_, "/poses"), Batch(stops_, 0, 30, "s")).status, 201);
    ASSERT_EQ(daemon_.WaitForCalibration(id_, 30, std::chrono::seconds(30)).status, 200);
  }

  // Runs the manual solve on a thread, calls `change` once the solve has read its pairs (the
  // hook's log line), and returns the solve's reply.
  template <typename Change>
  HttpReply SolveWhile(Change change) {
    HttpReply solve;
    std::thread solver([&] { solve = daemon_.Post(Path(id_, "/solve"), {{"refine", false}}); });
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (daemon_.Log().find("test hook: manual solve of session " + id_) == std::string::npos &&
           std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    change();
    solver.join();
    return solve;
  }

  // Once the daemon is idle, the latest calibration is on `expected` poses and the state is solved.
  void ExpectCurrent(int expected) {
    const HttpReply calibration =
        daemon_.WaitForCalibration(id_, expected, std::chrono::seconds(30));
    EXPECT_EQ(calibration.doc.value("pose_count", -1), expected) << calibration.body.substr(0, 200);
    HttpReply session;
    for (int k = 0; k < 3000; ++k) {
      session = daemon_.Get(Path(id_));
      if (session.doc.value("state", "") == "solved") break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_EQ(session.doc.value("state", ""), "solved") << session.body.substr(0, 400);
    // And it stays so: nothing older overwrites it later.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(daemon_.Get(Path(id_, "/calibration")).doc.value("pose_count", -1), expected);
  }

  // The history holds the stale solve, on the pairs it read.
  void ExpectStaleSolveInHistory(const HttpReply& solve) {
    ASSERT_EQ(solve.status, 200) << solve.body.substr(0, 300);
    EXPECT_EQ(solve.doc.value("stale", false), true);
    EXPECT_EQ(solve.doc.value("pose_count", -1), 30);
    const HttpReply stored =
        daemon_.Get(Path(id_, "/solves/" + std::to_string(solve.doc.value("solve_number", 0))));
    ASSERT_EQ(stored.status, 200) << stored.body.substr(0, 300);
    EXPECT_EQ(stored.doc.value("stale", false), true);
  }

  std::string id_;
  std::vector<PosePair> stops_;
};

TEST_F(StaleSolveTest, ExcludingAStopDuringAManualSolve) {
  const HttpReply solve = SolveWhile([&] {
    EXPECT_EQ(daemon_.Patch(Path(id_, "/poses/0"), {{"excluded", true}}).status, 200);
  });
  ExpectStaleSolveInHistory(solve);
  ExpectCurrent(29);
  const json per_pose = daemon_.Get(Path(id_, "/calibration")).doc["residuals"]["per_pose"];
  for (const json& pose : per_pose) EXPECT_NE(pose.value("index", -1), 0);
}

TEST_F(StaleSolveTest, NewStopsDuringAManualSolve) {
  const HttpReply solve = SolveWhile([&] {
    EXPECT_EQ(daemon_.Post(Path(id_, "/poses"), Batch(stops_, 30, 10, "s")).status, 201);
  });
  ExpectStaleSolveInHistory(solve);
  ExpectCurrent(40);
}

}  // namespace
}  // namespace handeye::testing
