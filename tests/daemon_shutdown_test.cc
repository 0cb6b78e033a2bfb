// SIGTERM with a queue of background solves (issue 11 item 8): the daemon finishes the solves
// that are running, leaves the queued ones to the catch-up at its next start, and exits at once
// (it used to run the whole queue first: 1,200 ready sessions kept it 20 s without HTTP service).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "daemon_fixture.h"
#include "solver/simulation.h"

namespace handeye::testing {
namespace {

using Clock = std::chrono::steady_clock;

TEST(DaemonShutdownTest, SigtermLeavesQueuedSolvesToTheCatchUpAtTheNextStart) {
  constexpr int kSessions = 60;
  Daemon daemon;
  // Solves wait a minute for more poses: every session's solve is queued, none due.
  const std::vector<std::string> hold = {
      "--solve-settle-ms", "60000", "--solve-max-delay-ms", "60000", "--durability", "normal"};
  ASSERT_TRUE(daemon.Start(hold));
  Rng rng(811);
  RunScenario scenario;
  scenario.stops = 40;
  std::vector<std::string> ids;
  for (int k = 0; k < kSessions; ++k) {
    ids.push_back(daemon.CreateSession({{"configuration", "eye_in_hand"}}));
    json pairs = json::array();
    for (const PosePair& pair : SimulateRun(scenario, rng).pairs) pairs.push_back(PairJson(pair));
    ASSERT_EQ(daemon.Post("/v1/sessions/" + ids.back() + "/poses", {{"pairs", pairs}}).status, 201);
  }

  const auto start = Clock::now();
  ASSERT_EQ(daemon.Stop(SIGTERM), 0) << daemon.Log();
  const double seconds_to_exit = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_LT(seconds_to_exit, 3.0);
  std::printf("figure: shutdown: %d queued solves: SIGTERM to exit %.2f s\n", kSessions,
              seconds_to_exit);

  // Nothing was solved on the way out (the queue was left), and the next start still holds the
  // solves back: every session is unsolved.
  ASSERT_TRUE(daemon.Start(hold));
  for (const std::string& id : ids) {
    const HttpReply session = daemon.Get("/v1/sessions/" + id);
    EXPECT_NE(session.doc.value("state", ""), "solved") << session.body;
    EXPECT_TRUE(daemon.Get("/v1/sessions/" + id + "/solves").doc["solves"].empty());
  }
  ASSERT_EQ(daemon.Stop(SIGTERM), 0);

  // A normal start: the catch-up solves every one of them on all its pairs.
  ASSERT_TRUE(daemon.Start({"--durability", "normal"}));
  for (const std::string& id : ids) {
    const HttpReply calibration = daemon.WaitForCalibration(id, scenario.stops, 60s);
    EXPECT_EQ(calibration.status, 200) << calibration.body;
  }
}

}  // namespace
}  // namespace handeye::testing
