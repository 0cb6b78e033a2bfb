// handeyed killed with SIGKILL at random moments while several clients stream pose pairs (single
// pairs, atomic batches, NDJSON streams), round after round on one database: after each restart
// every acknowledged pair is stored exactly once, no batch is partial, sessions of earlier rounds
// are unchanged, and no session is left `solving` or behind its stored pairs. And a SIGKILL in
// the middle of a solve: the restart solves again.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>
#include <random>
#include <set>

#include "daemon_fixture.h"
#include "solver/simulation.h"
#include "test_support.h"

namespace handeye::testing {
namespace {

// 20 rounds in the Release pass (labelled `slow`: about 90 s on two cores); under a sanitizer,
// where each round costs several times more, 5 rounds check the same properties.
constexpr int kRounds = kSanitized ? 5 : 20;
// Deadlines, not durations: how long a restarted daemon may take to solve a round's sessions again.
// A round settles in well under a second alone; a loaded 2-core CI machine (or a sanitizer) has
// taken over 20 s, so the allowance is generous and a failure means a session never settled.
constexpr auto kSettleAfterRestart = 90s;
constexpr auto kSettleAfterSolveKill = 90s;

std::string Path(const std::string& id, const std::string& rest = "") {
  return "/v1/sessions/" + id + rest;
}

SimulatedRun Simulate(Configuration configuration, int stops, std::uint64_t seed) {
  Rng rng(seed);
  RunScenario scenario = RealisticCellScenario(configuration, stops);
  return SimulateRun(scenario, rng);
}

// How a writer sends its pairs: each a request of its own, atomic batches, or NDJSON streams.
enum class Mode { kSingle, kBatch, kNdjson };

struct Writer {
  Mode mode;
  int session;  // index into the round's sessions
  int per_request;
  PoseForm form;
};

// Four clients on two sessions of a round (eye-in-hand, eye-to-hand in mm).
constexpr Writer kWriters[] = {{Mode::kSingle, 0, 1, PoseForm::kQuaternion},
                               {Mode::kBatch, 0, 7, PoseForm::kRotationVector},
                               {Mode::kBatch, 1, 5, PoseForm::kMillimetreDegree},
                               {Mode::kNdjson, 1, 10, PoseForm::kMillimetreDegree}};

// What the clients were told: the ids answered with 201, and every batch sent (its ids), whether
// acknowledged or not, for the all-or-nothing check.
struct Acknowledged {
  std::mutex mutex;
  std::set<std::string> ids;
  std::vector<std::vector<std::string>> batches;
  int requests = 0;
};

std::string RequestBody(const std::vector<json>& pairs, Mode mode) {
  if (mode == Mode::kSingle) return pairs.front().dump();
  if (mode == Mode::kBatch) return json{{"pairs", pairs}}.dump();
  std::string lines;
  for (const json& pair : pairs) lines += pair.dump() + "\n";
  return lines;
}

// Posts requests until one is not answered 201 (the daemon is gone).
void RunWriter(const Daemon& daemon, const std::string& session_id, const SimulatedRun& run,
               const Writer& writer, const std::string& prefix, Acknowledged* acknowledged) {
  httplib::Client client = daemon.Client();
  client.set_keep_alive(true);
  for (int request = 0;; ++request) {
    std::vector<json> pairs;
    std::vector<std::string> ids;
    for (int k = 0; k < writer.per_request; ++k) {
      const int n = request * writer.per_request + k;
      ids.push_back(prefix + "-" + std::to_string(request) + "-" + std::to_string(k));
      pairs.push_back(PairJson(run.pairs[static_cast<std::size_t>(n) % run.pairs.size()],
                               writer.form, ids.back()));
    }
    if (writer.mode == Mode::kBatch) {
      std::lock_guard lock(acknowledged->mutex);
      acknowledged->batches.push_back(ids);
    }
    const char* type = writer.mode == Mode::kNdjson ? "application/x-ndjson" : "application/json";
    const HttpReply reply =
        ToReply(client.Post(Path(session_id, "/poses"), RequestBody(pairs, writer.mode), type));
    if (reply.status != 201) {
      EXPECT_TRUE(reply.status == 0 || reply.status == 503) << reply.status << reply.body;
      return;
    }
    {
      std::lock_guard lock(acknowledged->mutex);
      acknowledged->ids.insert(ids.begin(), ids.end());
      ++acknowledged->requests;
    }
    // A cell's pace rather than a flood: keeps sessions (and the solves after each restart) small.
    std::this_thread::sleep_for(4ms);
  }
}

// Polls until no session of `ids` is `solving` (a `failed` one fails the test at once), each
// unsolved one with pairs has its reason stored, and each solved one's calibration used all its
// included pairs (the background solver caught up after the restart). Returns the session docs.
std::vector<json> WaitUntilSettled(const Daemon& daemon, const std::vector<std::string>& ids,
                                   std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<json> docs;
  std::string why, failed;
  do {
    docs.clear();
    why.clear();
    for (const std::string& id : ids) {
      const HttpReply session = daemon.Get(Path(id));
      docs.push_back(session.doc);
      const std::string state = session.doc.value("state", "");
      const int stored = session.doc.value("pose_count", 0);
      const int included = stored - session.doc.value("excluded_count", 0);
      const std::string reason = session.doc.value("state_reason", "");
      const std::string readiness = session.doc["readiness"].value("reason", "");
      if (state == "failed") {
        failed += id + "'s solve failed: " + reason + "; ";
      } else if (state == "solving" || state == "ready") {
        why = id + " is " + state;
      } else if ((state == "collecting" || state == "degenerate") && stored > 0 &&
                 reason != readiness) {
        // Not evaluated since its last pairs (a kill before the background worker came to it):
        // the restart's catch-up will store the reason, which would change the session later.
        why = id + " is " + state + " with the reason \"" + reason + "\", not yet \"" + readiness +
              "\"";
      } else if (included >= 3 && state != "solved") {
        why = id + " has " + std::to_string(included) + " pairs but is " + state + " (" + reason +
              ")";
      } else if (state == "solved") {
        const HttpReply calibration = daemon.Get(Path(id, "/calibration"));
        const int used = calibration.doc.value("pose_count", -1);
        if (used != included) {
          why = id + ": calibration of " + std::to_string(used) + " poses, " +
                std::to_string(included) + " stored";
        }
      }
    }
    if (!failed.empty()) {  // a solve that failed on these pairs does not succeed by waiting
      ADD_FAILURE() << failed;
      return docs;
    }
    if (why.empty()) return docs;
    std::this_thread::sleep_for(20ms);
  } while (std::chrono::steady_clock::now() < deadline);
  ADD_FAILURE() << "not settled after the restart: " << why;
  return docs;
}

// A session doc without the fields that tell time rather than state.
json Stable(json session) {
  session.erase("updated_at");
  return session;
}

TEST(DaemonFaultTest, SigkillAtRandomMomentsDuringStreamingLosesNothing) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  const SimulatedRun eye_in_hand = Simulate(Configuration::kEyeInHand, 12, 11);
  const SimulatedRun eye_to_hand = Simulate(Configuration::kEyeToHand, 12, 12);
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<int> kill_after_ms(20, 400);

  std::map<std::string, json> settled;  // every earlier round's sessions, as they were
  int total_acknowledged = 0;
  int total_stored = 0;
  int in_flight_stored = 0;
  for (int round = 0; round < kRounds; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const std::vector<std::string> sessions = {
        daemon.CreateSession({{"name", "round " + std::to_string(round) + " eye-in-hand"},
                              {"configuration", "eye_in_hand"}}),
        daemon.CreateSession({{"name", "round " + std::to_string(round) + " eye-to-hand"},
                              {"configuration", "eye_to_hand"},
                              {"units", {{"length", "mm"}}}})};
    ASSERT_FALSE(sessions[0].empty() || sessions[1].empty());

    Acknowledged acknowledged;
    std::vector<std::thread> clients;
    for (std::size_t w = 0; w < std::size(kWriters); ++w) {
      const Writer& writer = kWriters[w];
      const SimulatedRun& run = writer.session == 0 ? eye_in_hand : eye_to_hand;
      clients.emplace_back([&, w, writer] {
        RunWriter(daemon, sessions[static_cast<std::size_t>(writer.session)], run, writer,
                  "r" + std::to_string(round) + "w" + std::to_string(w), &acknowledged);
      });
    }
    const int delay_ms = kill_after_ms(rng);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ASSERT_EQ(daemon.Stop(SIGKILL), 128 + SIGKILL);
    for (std::thread& client : clients) client.join();
    ASSERT_TRUE(daemon.Start());

    std::set<std::string> stored;
    for (const std::string& id : sessions) {
      const std::vector<json> pairs = daemon.AllPairs(id);
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        EXPECT_EQ(pairs[k]["index"], k) << "indices are not contiguous in " << id;
        EXPECT_TRUE(stored.insert(pairs[k]["id"].get<std::string>()).second)
            << "stored twice: " << pairs[k]["id"];
      }
      EXPECT_EQ(daemon.Get(Path(id)).doc["pose_count"], pairs.size());
    }
    int missing = 0;
    for (const std::string& id : acknowledged.ids) missing += stored.count(id) ? 0 : 1;
    EXPECT_EQ(missing, 0) << "of " << acknowledged.ids.size() << " acknowledged pairs";
    for (const std::vector<std::string>& batch : acknowledged.batches) {
      std::size_t present = 0;
      for (const std::string& id : batch) present += stored.count(id);
      EXPECT_TRUE(present == 0 || present == batch.size())
          << "partial batch " << batch.front() << ": " << present << " of " << batch.size();
    }
    total_acknowledged += static_cast<int>(acknowledged.ids.size());
    total_stored += static_cast<int>(stored.size());
    in_flight_stored += static_cast<int>(stored.size() - acknowledged.ids.size());

    // Earlier rounds' sessions are exactly as they were; this round's settle.
    for (const auto& [id, before] : settled) {
      EXPECT_EQ(Stable(daemon.Get(Path(id)).doc), before) << "session " << id << " changed";
    }
    const auto restarted = std::chrono::steady_clock::now();
    const std::vector<json> docs = WaitUntilSettled(daemon, sessions, kSettleAfterRestart);
    const double settle_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - restarted).count();
    for (std::size_t s = 0; s < sessions.size(); ++s) settled[sessions[s]] = Stable(docs[s]);
    std::printf(
        "round %2d: killed after %3d ms, %4zu pairs acknowledged (%3d requests), %4zu "
        "stored, settled in %.2f s\n",
        round, delay_ms, acknowledged.ids.size(), acknowledged.requests, stored.size(), settle_s);
  }
  EXPECT_GT(total_acknowledged, kRounds * 20) << "the kills came too early to test anything";
  std::printf(
      "figure: SIGKILL faults: %d rounds: %d pairs acknowledged, %d stored (%d in flight at the "
      "kill)\n",
      kRounds, total_acknowledged, total_stored, in_flight_stored);
  RecordProperty("rounds", kRounds);
  RecordProperty("pairs_acknowledged", total_acknowledged);
  RecordProperty("pairs_stored", total_stored);
  EXPECT_EQ(daemon.Stop(SIGTERM), 0) << daemon.Log();
}

TEST(DaemonFaultTest, SigkillDuringASolveLeavesNoSessionSolving) {
  Daemon daemon;
  ASSERT_TRUE(daemon.Start());
  for (const Configuration configuration : {Configuration::kEyeInHand, Configuration::kEyeToHand}) {
    const bool in_hand = configuration == Configuration::kEyeInHand;
    SCOPED_TRACE(in_hand ? "eye-in-hand" : "eye-to-hand");
    // Enough stops that the refined solve takes long enough to be caught in the act.
    const SimulatedRun run = Simulate(configuration, 150, in_hand ? 21 : 22);
    const std::string id =
        daemon.CreateSession({{"configuration", in_hand ? "eye_in_hand" : "eye_to_hand"}});
    json pairs = json::array();
    for (const PosePair& pair : run.pairs) pairs.push_back(PairJson(pair));
    ASSERT_EQ(daemon.Post(Path(id, "/poses"), {{"pairs", pairs}}).status, 201);

    const auto deadline = std::chrono::steady_clock::now() + 10s;
    std::string state;
    while (state != "solving" && std::chrono::steady_clock::now() < deadline) {
      state = daemon.Get(Path(id)).doc.value("state", "");
    }
    ASSERT_EQ(state, "solving") << "the solve was never seen running";
    ASSERT_EQ(daemon.Stop(SIGKILL), 128 + SIGKILL);

    ASSERT_TRUE(daemon.Start());
    const std::vector<json> docs = WaitUntilSettled(daemon, {id}, kSettleAfterSolveKill);
    EXPECT_EQ(docs[0]["state"], "solved") << docs[0];
    const HttpReply calibration = daemon.Get(Path(id, "/calibration"));
    ASSERT_EQ(calibration.status, 200) << calibration.body;
    EXPECT_EQ(calibration.doc["pose_count"], run.pairs.size());
    // Realistic-cell noise over 150 stops: X within a few tenths of a degree and millimetres.
    const Pose X = PoseFromMatrixJson(calibration.doc["X"]["matrix"]);
    EXPECT_LT(RadToDeg(RotationError(X, run.X)), 0.2);
    EXPECT_LT(TranslationError(X, run.X), 2e-3);
  }
  EXPECT_EQ(daemon.Stop(SIGTERM), 0) << daemon.Log();
}

}  // namespace
}  // namespace handeye::testing
