// SolveAndRecord's failure paths (issue 11 item 5): once a session is marked `solving`, no failure
// leaves it so. A solve that cannot be stored (the database full: HTTP 507) leaves the session
// `failed` with the reason, and the storage failure is returned. Warm starts (issue 18): a solve
// starts from the session's previous one under the same settings, and says so in its diagnostics.
#include "server/session_solver.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "solver/simulation.h"
#include "storage_test_support.h"
#include "test_support.h"

namespace handeye::server {
namespace {

using storage::SessionState;
using storage::testing::MustOpen;
using storage::testing::NewPairs;
using storage::testing::TempDir;

// A session of `stops` simulated stops in a database at `path` (closed again).
std::string FillSession(const std::string& path, int stops) {
  std::unique_ptr<storage::Store> store = MustOpen(path);
  storage::SessionSpec spec;
  spec.name = "full disk";
  spec.solver.refine = false;
  std::string id = store->CreateSession(spec).value().id;
  Rng rng(3);
  const SimulatedRun run =
      SimulateRun(RealisticCellScenario(Configuration::kEyeInHand, stops), rng);
  EXPECT_TRUE(store->AppendPairs(id, NewPairs(run.pairs)).ok());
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

// ---------------------------------------------------------------- warm starts

// X of a stored document (metres: the sessions below are in metres).
Pose DocumentX(const nlohmann::json& document) {
  Pose X = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) X.matrix()(r, c) = document["X"]["matrix"][r][c].get<double>();
  }
  return X;
}

// A refined eye-to-hand session fed 24 stops, then one more.
struct WarmSession {
  TempDir dir;
  std::unique_ptr<storage::Store> store = MustOpen(dir.File("warm.db"));
  std::string id;
  SimulatedRun run;
  WarmSession() {
    storage::SessionSpec spec;
    spec.name = "warm";
    spec.configuration = Configuration::kEyeToHand;
    id = store->CreateSession(spec).value().id;
    Rng rng(19);
    run = SimulateRun(RealisticCellScenario(Configuration::kEyeToHand, 25), rng);
  }
  void Append(std::size_t from, std::size_t to) {
    const std::span<const PosePair> all(run.pairs);
    ASSERT_TRUE(store->AppendPairs(id, NewPairs(all.subspan(from, to - from))).ok());
  }
  SolveOutcome Solve(WarmStarts* warm_starts,
                     const std::optional<storage::SolverSettings>& settings = std::nullopt) {
    auto outcome = SolveAndRecord(*store, id, storage::SolveTrigger::kAuto, settings, warm_starts);
    EXPECT_TRUE(outcome.ok() && outcome->state == SessionState::kSolved);
    return outcome.ok() ? *outcome : SolveOutcome{};
  }
};

TEST(SolveAndRecord, TheNextSolveStartsFromThePreviousAndDescribesTheCurrentPairs) {
  WarmSession session;
  WarmStarts warm_starts;
  session.Append(0, 24);
  const SolveOutcome first = session.Solve(&warm_starts);
  EXPECT_EQ(first.calibration["diagnostics"]["warm_start"], false);  // nothing kept yet
  EXPECT_EQ(warm_starts.size(), 1u);

  session.Append(24, 25);
  const SolveOutcome warm = session.Solve(&warm_starts);
  const SolveOutcome cold = session.Solve(nullptr);
  EXPECT_EQ(warm.calibration["diagnostics"]["warm_start"], true);
  EXPECT_EQ(cold.calibration["diagnostics"]["warm_start"], false);
  EXPECT_EQ(warm.calibration["pose_count"], 25);
  // The same optimum (warm_start_test gives the tolerance), not the previous solve's X.
  EXPECT_TRUE(
      testing::PosesNear(DocumentX(warm.calibration), DocumentX(cold.calibration), 1e-5, 1e-6));
  EXPECT_FALSE(
      testing::PosesNear(DocumentX(warm.calibration), DocumentX(first.calibration), 1e-7, 1e-8));
}

TEST(SolveAndRecord, ASolveUnderOtherSettingsStartsCold) {
  WarmSession session;
  WarmStarts warm_starts;
  session.Append(0, 25);
  session.Solve(&warm_starts);
  storage::SolverSettings other = session.store->GetSession(session.id)->spec.solver;
  other.method = Method::kTsaiLenz;
  EXPECT_EQ(session.Solve(&warm_starts, other).calibration["diagnostics"]["warm_start"], false);
  // ... and leaves its own start, under its own settings: the session's settings start cold too.
  EXPECT_EQ(session.Solve(&warm_starts).calibration["diagnostics"]["warm_start"], false);
  EXPECT_EQ(session.Solve(&warm_starts).calibration["diagnostics"]["warm_start"], true);
}

// Bounded as the status cache: the least recently solved session is dropped first.
TEST(WarmStarts, KeepsAtMostItsCapacityAndOnlyUnderTheSameKey) {
  WarmStarts warm_starts(2);
  const WarmStart start{};
  warm_starts.Put("a", "k", start);
  warm_starts.Put("b", "k", start);
  warm_starts.Put("a", "k", start);  // "a" solved again: "b" is now the oldest
  warm_starts.Put("c", "k", start);
  EXPECT_EQ(warm_starts.size(), 2u);
  EXPECT_TRUE(warm_starts.Get("a", "k").has_value());
  EXPECT_FALSE(warm_starts.Get("b", "k").has_value());
  EXPECT_TRUE(warm_starts.Get("c", "k").has_value());
  EXPECT_FALSE(warm_starts.Get("c", "other settings").has_value());
  warm_starts.Forget("c");
  EXPECT_FALSE(warm_starts.Get("c", "k").has_value());
  EXPECT_EQ(warm_starts.size(), 1u);
}

}  // namespace
}  // namespace handeye::server
