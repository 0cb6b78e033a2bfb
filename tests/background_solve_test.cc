// The daemon's background solves (server/daemon.cc): a request to solve that finds the session
// unchanged since its latest auto solve solves nothing; new or excluded pairs are solved.
// Such a request comes in while a solve runs (a stream's samples arrive in many batches, each
// asking for a solve), and solving the same data again only cost a worker and replaced the
// calibration with a copy of itself.
#include <gtest/gtest.h>

#include <span>

#include "server/daemon.h"
#include "solver/simulation.h"
#include "storage_test_support.h"
#include "test_support.h"

namespace handeye::server {
namespace {

using storage::testing::MustOpen;
using storage::testing::NewPairs;
using storage::testing::TempDir;

class BackgroundSolveTest : public ::testing::TestWithParam<Configuration> {
 protected:
  void SetUp() override {
    std::unique_ptr<storage::Store> store = MustOpen(dir_.File("handeye.db"));
    ASSERT_NE(store, nullptr);
    ServerConfig config;
    config.solver_threads = 2;
    config.solve_settle_ms = 1;
    context_ = std::make_unique<DaemonContext>(config, std::move(store));
    storage::SessionSpec spec;
    spec.name = "background";
    spec.configuration = GetParam();
    id_ = context_->store->CreateSession(spec).value().id;
    Rng rng(11);
    run_ = SimulateRun(RealisticCellScenario(GetParam(), 14), rng).pairs;
  }

  void Append(std::size_t from, std::size_t to) {
    const std::span<const PosePair> stops(run_);
    ASSERT_TRUE(context_->store->AppendPairs(id_, NewPairs(stops.subspan(from, to - from))).ok());
  }

  // Asks for a solve, as a handler does after storing, and waits for the workers to finish.
  storage::Session SolveInTheBackground() {
    context_->OnPairsChanged(id_);
    context_->scheduler.WaitIdle();
    return context_->store->GetSession(id_).value();
  }

  TempDir dir_;
  std::unique_ptr<DaemonContext> context_;
  std::string id_;
  std::vector<PosePair> run_;
};

TEST_P(BackgroundSolveTest, AnUnchangedSessionIsNotSolvedAgain) {
  Append(0, 10);
  const storage::Session solved = SolveInTheBackground();
  ASSERT_EQ(solved.state, storage::SessionState::kSolved) << solved.state_reason;
  ASSERT_EQ(solved.solve_count, 1);

  for (int k = 0; k < 3; ++k) {
    const storage::Session again = SolveInTheBackground();
    EXPECT_EQ(again.solve_count, 1) << "request " << k;
    EXPECT_EQ(again.revision, solved.revision) << "request " << k;
    EXPECT_EQ(again.state, storage::SessionState::kSolved);
  }
}

TEST_P(BackgroundSolveTest, NewAndExcludedPairsAreSolved) {
  Append(0, 10);
  ASSERT_EQ(SolveInTheBackground().solve_count, 1);
  Append(10, 14);
  const storage::Session appended = SolveInTheBackground();
  EXPECT_EQ(appended.solve_count, 2);
  EXPECT_EQ(appended.state, storage::SessionState::kSolved) << appended.state_reason;
  ASSERT_TRUE(context_->store->SetExcluded(id_, 2, true).ok());
  const storage::Session excluded = SolveInTheBackground();
  EXPECT_EQ(excluded.solve_count, 3);
  const auto latest = context_->store->LatestSolve(id_).value();
  ASSERT_TRUE(latest.has_value());
  EXPECT_EQ(nlohmann::json::parse(latest->calibration_json)["pose_count"], 13);
}

// A manual solve is the client's choice of settings: the next request solves with the session's.
TEST_P(BackgroundSolveTest, AManualSolveIsFollowedByAnAutoSolveWhenAsked) {
  Append(0, 10);
  ASSERT_EQ(SolveInTheBackground().solve_count, 1);
  storage::NewSolve manual;
  manual.trigger = storage::SolveTrigger::kManual;
  manual.calibration_json = "{}";
  manual.new_state = storage::SessionState::kSolved;
  ASSERT_TRUE(context_->store->AddSolve(id_, manual).ok());
  EXPECT_EQ(SolveInTheBackground().solve_count, 3);
}

INSTANTIATE_TEST_SUITE_P(Both, BackgroundSolveTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

}  // namespace
}  // namespace handeye::server
