// The daemon over its life: restart on the same database, SIGTERM and SIGKILL while poses stream
// in (every pair acknowledged 201 is stored), background solving (the calibration appears by
// itself within a second of the third stop; a burst of 200 poses gives at most 5 solves).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <mutex>
#include <set>

#include "daemon_fixture.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

SimulatedRun Simulate(int stops, std::uint64_t seed,
                      Configuration configuration = Configuration::kEyeInHand) {
  Rng rng(seed);
  RunScenario scenario;
  scenario.configuration = configuration;
  scenario.stops = stops;
  return SimulateRun(scenario, rng);
}

std::string Path(const std::string& id, const std::string& rest = "") {
  return "/v1/sessions/" + id + rest;
}

// Everything a client can read about a session, for before/after comparisons.
json Snapshot(const Daemon& daemon, const std::string& id) {
  json pairs = json::array();
  for (const json& pair : daemon.AllPairs(id)) pairs.push_back(pair);
  const HttpReply session = daemon.Get(Path(id));
  const HttpReply solves = daemon.Get(Path(id, "/solves"));
  const HttpReply calibration = daemon.Get(Path(id, "/calibration"));
  return {{"session", session.doc},
          {"etag", session.Header("ETag")},
          {"pairs", pairs},
          {"solves", solves.doc},
          {"calibration_status", calibration.status},
          {"calibration", calibration.doc}};
}

TEST(DaemonLifecycleTest, RestartOnTheSameDatabaseKeepsEverything) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  const SimulatedRun run = Simulate(6, 101);
  const std::string solved =
      daemon.CreateSession({{"name", "solved one"},
                            {"configuration", "eye_in_hand"},
                            {"solver", {{"method", "idq"}, {"translation_norm", "l2"}}}});
  json pairs = json::array();
  for (std::size_t k = 0; k < run.pairs.size(); ++k) {
    pairs.push_back(PairJson(run.pairs[k], kAllPoseForms[k], "p" + std::to_string(k)));
  }
  ASSERT_EQ(daemon.Post(Path(solved, "/poses"), {{"pairs", pairs}}).status, 201);
  ASSERT_EQ(daemon.WaitForCalibration(solved, 6).status, 200);
  ASSERT_EQ(daemon.Post(Path(solved, "/solve"), {{"method", "tsai"}}).status, 200);
  ASSERT_EQ(daemon.Patch(Path(solved, "/poses/4"), {{"excluded", true}}).status, 200);
  ASSERT_EQ(daemon.WaitForCalibration(solved, 5).status, 200);
  const std::string collecting = daemon.CreateSession(
      {{"name", "collecting"}, {"configuration", "eye_to_hand"}, {"units", {{"length", "mm"}}}});
  ASSERT_EQ(daemon.Post(Path(collecting, "/poses"), PairJson(run.pairs[0])).status, 201);
  // The snapshot comes after the background worker has evaluated the collecting session (its
  // reason set): a snapshot taken before would miss that change, however long it slept.
  for (int k = 0; k < 600; ++k) {  // a minute at most under the sanitizers
    if (!daemon.Get(Path(collecting)).doc.value("state_reason", "").empty()) break;
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_FALSE(daemon.Get(Path(collecting)).doc.value("state_reason", "").empty());

  const json before_solved = Snapshot(daemon, solved);
  const json before_collecting = Snapshot(daemon, collecting);
  const HttpReply list_before = daemon.Get("/v1/sessions");
  ASSERT_TRUE(daemon.Restart());

  EXPECT_EQ(Snapshot(daemon, solved), before_solved);
  EXPECT_EQ(Snapshot(daemon, collecting), before_collecting);
  EXPECT_EQ(daemon.Get("/v1/sessions").doc, list_before.doc);
  EXPECT_EQ(before_solved["solves"]["solves"].size(), 3u) << before_solved["solves"];
  EXPECT_EQ(before_collecting["calibration_status"], 409);
  // And it keeps working: a retried id is still a duplicate, a new one is appended.
  const HttpReply retry = daemon.Post(Path(solved, "/poses"), pairs[1]);
  ASSERT_EQ(retry.status, 201);
  EXPECT_EQ(retry.doc["duplicates"], 1);
  const HttpReply more = daemon.Post(Path(collecting, "/poses"), PairJson(run.pairs[1]));
  ASSERT_EQ(more.status, 201);
  EXPECT_EQ(more.doc["indices"], json::array({1}));
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

// Four writers post single pairs with unique ids until the daemon goes away under `signal`;
// after a restart every id answered with 201 is stored, exactly once.
void IngestUntilSignal(int signal) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  const std::string id = daemon.CreateSession({{"configuration", "eye_in_hand"}});
  const SimulatedRun run = Simulate(40, 202);

  std::mutex mutex;
  std::set<std::string> acknowledged;
  std::atomic<int> posted{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < 4; ++w) {
    writers.emplace_back([&, w] {
      httplib::Client client = daemon.Client();
      client.set_keep_alive(true);
      for (int n = 0; n < 100000; ++n) {
        const std::string pair_id = "w" + std::to_string(w) + "-" + std::to_string(n);
        const json pair = PairJson(run.pairs[static_cast<std::size_t>(n) % run.pairs.size()],
                                   PoseForm::kQuaternion, pair_id);
        const HttpReply reply =
            ToReply(client.Post(Path(id, "/poses"), pair.dump(), "application/json"));
        if (reply.status != 201) {
          // Once the daemon stops, nothing is acknowledged any more; a 503 is fine too.
          EXPECT_TRUE(reply.status == 0 || reply.status == 503) << reply.status << reply.body;
          return;
        }
        std::lock_guard lock(mutex);
        acknowledged.insert(pair_id);
        ++posted;
      }
    });
  }
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (posted < 60 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  const int status = daemon.Stop(signal);
  for (std::thread& t : writers) t.join();
  if (signal == SIGTERM) {
    EXPECT_EQ(status, 0) << daemon.Log();
  } else {
    EXPECT_EQ(status, 128 + signal);
  }
  ASSERT_GE(acknowledged.size(), 60u);

  ASSERT_TRUE(daemon.Start());
  std::set<std::string> stored;
  for (const json& pair : daemon.AllPairs(id)) {
    EXPECT_TRUE(stored.insert(pair["id"].get<std::string>()).second) << "twice: " << pair["id"];
  }
  std::size_t missing = 0;
  for (const std::string& pair_id : acknowledged) {
    if (!stored.count(pair_id)) ++missing;
  }
  EXPECT_EQ(missing, 0u) << "of " << acknowledged.size() << " acknowledged pairs";
  // At most one in-flight pair per writer was stored without its 201 reaching the client.
  EXPECT_LE(stored.size(), acknowledged.size() + 4);
  EXPECT_EQ(daemon.Get(Path(id)).doc["pose_count"], stored.size());
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

// A session created just before a crash, with no pair yet, has nothing to evaluate: the catch-up
// after the restart must leave it byte for byte as it was (it used to rewrite its state reason and
// bump its revision, which the fault test saw once in 20 rounds).
TEST(DaemonLifecycleTest, RestartLeavesAnEmptySessionUnchanged) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  const std::string empty =
      daemon.CreateSession({{"name", "created before a crash"}, {"configuration", "eye_in_hand"}});
  const json before = Snapshot(daemon, empty);
  daemon.Stop(SIGKILL);
  ASSERT_TRUE(daemon.Start());
  // Give the catch-up thread ample time to have evaluated it, had it been scheduled.
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(Snapshot(daemon, empty), before);
}

TEST(DaemonLifecycleTest, SigtermDuringIngestionKeepsEveryAcknowledgedPair) {
  IngestUntilSignal(SIGTERM);
}

TEST(DaemonLifecycleTest, SigkillDuringIngestionKeepsEveryAcknowledgedPair) {
  IngestUntilSignal(SIGKILL);
}

TEST(DaemonLifecycleTest, CalibrationAppearsWithinOneSecondOfTheThirdStop) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  for (const Configuration configuration : {Configuration::kEyeInHand, Configuration::kEyeToHand}) {
    const SimulatedRun run = Simulate(3, 303, configuration);
    const std::string id = daemon.CreateSession(
        {{"configuration",
          configuration == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand"},
         {"solver", {{"translation_norm", "l2"}}}});
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(daemon.Post(Path(id, "/poses"), PairJson(run.pairs[k])).status, 201);
    }
    std::this_thread::sleep_for(100ms);
    EXPECT_TRUE(daemon.Get(Path(id, "/calibration")).IsProblem(409));
    EXPECT_EQ(daemon.Get(Path(id)).doc["state"], "collecting");

    ASSERT_EQ(daemon.Post(Path(id, "/poses"), PairJson(run.pairs[2])).status, 201);
    const auto posted = std::chrono::steady_clock::now();
    const HttpReply calibration = daemon.WaitForCalibration(id, 3, 1s);
    const auto elapsed = std::chrono::steady_clock::now() - posted;
    ASSERT_EQ(calibration.status, 200) << calibration.body;
    EXPECT_LT(elapsed, 1s);
    EXPECT_TRUE(PosesNear(PoseFromMatrixJson(calibration.doc["X"]["matrix"]), run.X, 1e-8, 1e-8));
    const HttpReply session = daemon.Get(Path(id));
    EXPECT_EQ(session.doc["state"], "solved") << session.body;
    EXPECT_EQ(session.doc["usable_motion_count"], 3);
    const HttpReply solves = daemon.Get(Path(id, "/solves"));
    ASSERT_EQ(solves.doc["solves"].size(), 1u) << solves.body;
    EXPECT_EQ(solves.doc["solves"][0]["trigger"], "auto");
  }
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

TEST(DaemonLifecycleTest, DegenerateMotionsDoNotSolve) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  const std::string id = daemon.CreateSession({{"configuration", "eye_in_hand"}});
  // Three stops rotating about one axis only: motions with parallel axes cannot fix X.
  const SimulatedRun base = Simulate(1, 404);
  const Pose X = base.X, Y = base.Y;
  for (int k = 0; k < 3; ++k) {
    const Pose G = MakePose(AxisRotation(2, 0.4 * k), Eigen::Vector3d(0.1 * k, 0.0, 0.5));
    const Pose C = X.inverse() * G.inverse() * Y;
    ASSERT_EQ(daemon.Post(Path(id, "/poses"), PairJson({G, C, k})).status, 201);
  }
  std::this_thread::sleep_for(300ms);
  const HttpReply calibration = daemon.Get(Path(id, "/calibration"));
  ASSERT_TRUE(calibration.IsProblem(409));
  const HttpReply session = daemon.Get(Path(id));
  EXPECT_EQ(session.doc["readiness"]["ready"], false);
  EXPECT_FALSE(session.doc["readiness"]["reason"].get<std::string>().empty());
  EXPECT_EQ(daemon.Get(Path(id, "/solves")).doc["solves"].size(), 0u);
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

TEST(DaemonLifecycleTest, BurstOf200PosesGivesAtMostFiveSolves) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());  // durable: an fsync per pose, as in production
  const SimulatedRun run = Simulate(200, 505);
  const std::string id = daemon.CreateSession(
      {{"configuration", "eye_in_hand"}, {"solver", {{"translation_norm", "l2"}}}});
  std::atomic<int> failures{0};
  std::vector<std::thread> writers;
  const auto start = std::chrono::steady_clock::now();
  for (int w = 0; w < 4; ++w) {
    writers.emplace_back([&, w] {
      httplib::Client client = daemon.Client();
      client.set_keep_alive(true);
      for (int k = w; k < 200; k += 4) {
        const json pair = PairJson(run.pairs[static_cast<std::size_t>(k)], PoseForm::kMatrix,
                                   "b" + std::to_string(k));
        const auto res = client.Post(Path(id, "/poses"), pair.dump(), "application/json");
        if (!res || res->status != 201) ++failures;
      }
    });
  }
  for (std::thread& t : writers) t.join();
  const auto ingested = std::chrono::steady_clock::now();
  ASSERT_EQ(failures, 0);
  // The refined solve of 200 stops takes well under a second in Release; under ThreadSanitizer on
  // a loaded 2-core machine it took over 20 s, so the allowance is generous there.
  const HttpReply calibration = daemon.WaitForCalibration(id, 200, kSanitized ? 90s : 20s);
  ASSERT_EQ(calibration.status, 200) << calibration.body;
  EXPECT_TRUE(PosesNear(PoseFromMatrixJson(calibration.doc["X"]["matrix"]), run.X, 1e-8, 1e-8));
  std::this_thread::sleep_for(200ms);
  const HttpReply solves = daemon.Get(Path(id, "/solves?limit=1000"));
  ASSERT_EQ(solves.status, 200);
  std::printf("200 poses in %.0f ms gave %zu solves\n",
              std::chrono::duration<double, std::milli>(ingested - start).count(),
              solves.doc["solves"].size());
  EXPECT_GE(solves.doc["solves"].size(), 1u);
  EXPECT_LE(solves.doc["solves"].size(), 5u)
      << "ingestion took " << std::chrono::duration<double, std::milli>(ingested - start).count()
      << " ms";
  EXPECT_EQ(solves.doc["solves"][0]["pose_count"], 200);
  EXPECT_EQ(daemon.Stop(SIGTERM), 0);
}

}  // namespace
}  // namespace handeye::testing
