// SolveAndRecord's failure paths (issue 11 item 5): once a session is marked `solving`, no failure
// leaves it so. A solve that cannot be stored (the database full: HTTP 507) leaves the session
// `failed` with the reason, and the storage failure is returned.
#include "server/session_solver.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "solver/simulation.h"
#include "storage_test_support.h"

namespace handeye::server {
namespace {

using storage::SessionState;
using storage::testing::MustOpen;
using storage::testing::TempDir;

// A session of `stops` simulated stops in a database at `path` (closed again).
std::string FillSession(const std::string& path, int stops) {
  std::unique_ptr<storage::Store> store = MustOpen(path);
  storage::SessionSpec spec;
  spec.name = "full disk";
  spec.solver.refine = false;
  std::string id = store->CreateSession(spec).value().id;
  Rng rng(3);
  std::vector<storage::NewPair> pairs;
  for (const PosePair& pair :
       SimulateRun(RealisticCellScenario(Configuration::kEyeInHand, stops), rng).pairs) {
    pairs.push_back({std::nullopt, "{}", pair.T_base_flange, pair.T_cam_target});
  }
  EXPECT_TRUE(store->AppendPairs(id, pairs).ok());
  return id;
}

TEST(SolveAndRecord, ASolveThatCannotBeStoredLeavesTheSessionFailedWithTheReason) {
  TempDir dir;
  const std::string path = dir.File("quota.db");
  const std::string id = FillSession(path, 25);
  // Reopened with no page to spare: state updates rewrite their page in place, the calibration
  // document (tens of kB) needs new ones.
  storage::StoreOptions options;
  options.max_page_count = static_cast<std::int64_t>(std::filesystem::file_size(path) / 4096);
  std::unique_ptr<storage::Store> store = MustOpen(path, options);
  ASSERT_NE(store, nullptr);

  const auto outcome = SolveAndRecord(*store, id, storage::SolveTrigger::kManual, std::nullopt);
  ASSERT_FALSE(outcome.ok());
  EXPECT_TRUE(outcome.status().IsFull()) << outcome.status().ToString();
  const storage::Session session = store->GetSession(id).value();
  EXPECT_EQ(session.state, SessionState::kFailed);
  EXPECT_NE(session.state_reason.find("could not be stored"), std::string::npos)
      << session.state_reason;
  EXPECT_NE(session.state_reason.find("full"), std::string::npos) << session.state_reason;
  EXPECT_EQ(store->LatestSolve(id).value(), std::nullopt);
}

// Issue 19 item 3: a stored setting the program does not know (a damaged or newer database) fails
// the solve with the store's kCorrupt naming it, never a solve with a default in its place (it
// used to be IDQ).
TEST(SolveAndRecord, AnUnknownStoredMethodFailsNamingIt) {
  TempDir dir;
  const std::string path = dir.File("unknown.db");
  const std::string id = FillSession(path, 8);
  storage::testing::RawSqliteExec(path, "UPDATE sessions SET solver_method = 'newton'");
  std::unique_ptr<storage::Store> store = MustOpen(path);
  const auto outcome = SolveAndRecord(*store, id, storage::SolveTrigger::kManual, std::nullopt);
  ASSERT_FALSE(outcome.ok());
  EXPECT_TRUE(outcome.status().IsCorrupt()) << outcome.status().ToString();
  EXPECT_NE(outcome.status().message().find("column solver_method holds unknown value 'newton'"),
            std::string::npos)
      << outcome.status().ToString();
  EXPECT_EQ(store->LatestSolve(id).value(), std::nullopt);
}

TEST(SolveAndRecord, ASolveOnCurrentPairsIsStoredAsTheLatest) {
  TempDir dir;
  const std::string path = dir.File("ok.db");
  const std::string id = FillSession(path, 12);
  std::unique_ptr<storage::Store> store = MustOpen(path);
  const auto outcome = SolveAndRecord(*store, id, storage::SolveTrigger::kAuto, std::nullopt);
  ASSERT_TRUE(outcome.ok()) << outcome.status().ToString();
  EXPECT_EQ(outcome->state, SessionState::kSolved);
  EXPECT_FALSE(outcome->stale);
  const storage::SolveRecord latest = store->LatestSolve(id).value().value();
  EXPECT_EQ(latest.read_revision, store->GetSession(id)->revision - 1);  // the solve's own bump
  EXPECT_EQ(store->GetSession(id)->state, SessionState::kSolved);
}

}  // namespace
}  // namespace handeye::server
