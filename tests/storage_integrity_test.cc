// What the store guarantees about the integrity of a session's data (issue 11): a client id taken
// by a pair of different content is a conflict that stores nothing, ids are bounded, a session
// holds at most max_pairs_per_session pairs whoever writes at once, and a solve that read pairs
// which changed before it was stored is kept as stale and never becomes the latest calibration.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "storage_test_support.h"

namespace handeye::storage::testing {
namespace {

class IntegrityTest : public ::testing::Test {
 protected:
  void Open(StoreOptions options = {}) {
    store_ = MustOpen(dir_.File("handeye.db"), options);
    ASSERT_NE(store_, nullptr);
    id_ = store_->CreateSession(SampleSpec()).value().id;
  }
  Session Get() { return store_->GetSession(id_).value(); }

  TempDir dir_;
  std::unique_ptr<Store> store_;
  std::string id_;
};

using PairConflicts = IntegrityTest;
using SessionLimit = IntegrityTest;
using StaleSolves = IntegrityTest;

TEST_F(PairConflicts, SameIdWithOtherPosesStoresNothingAndNamesThePair) {
  Open();
  ASSERT_OK(store_->AppendPairs(id_, {SamplePair(0, "stop-0"), SamplePair(1, "stop-1")}));
  const Session before = Get();
  // A controller whose counter restarted: stop-1 again, but another stop's poses.
  const StoreResult<AppendOutcome> outcome =
      store_->AppendPairs(id_, {SamplePair(5, "new-5"), SamplePair(6, "stop-1")});
  ASSERT_OK(outcome);
  ASSERT_TRUE(outcome->conflict.has_value());
  EXPECT_EQ(outcome->conflict->position, 1u);
  EXPECT_EQ(outcome->conflict->client_id, "stop-1");
  EXPECT_EQ(outcome->conflict->index, 1);
  EXPECT_NE(outcome->conflict->reason.find("different pose"), std::string::npos);
  EXPECT_EQ(outcome->accepted, 0);
  EXPECT_TRUE(outcome->items.empty());
  EXPECT_EQ(store_->GetPairs(id_)->size(), 2u);  // new-5 was not stored either
  EXPECT_EQ(Get().revision, before.revision);
}

TEST_F(PairConflicts, SameIdWithinOneBatchWithOtherPosesIsAConflict) {
  Open();
  const StoreResult<AppendOutcome> outcome = store_->AppendPairs(
      id_, {SamplePair(0, "a"), SamplePair(1, "b"), SamplePair(2, "c"), SamplePair(3, "b")});
  ASSERT_OK(outcome);
  ASSERT_TRUE(outcome->conflict.has_value());
  EXPECT_EQ(outcome->conflict->position, 3u);
  EXPECT_EQ(outcome->conflict->index, -1);
  EXPECT_EQ(outcome->conflict->earlier_position, 1u);
  EXPECT_EQ(store_->GetPairs(id_)->size(), 0u);
}

// Same content: the canonical matrices within 1e-12 (a resend through another pose form).
TEST_F(PairConflicts, SameIdWithTheSamePosesWithin1e12IsADuplicate) {
  Open();
  ASSERT_OK(store_->AppendPairs(id_, {SamplePair(4, "stop-4")}));
  NewPair resent = SamplePair(4, "stop-4");
  resent.T_base_flange.matrix()(0, 3) += 5e-13;
  resent.received_json = R"({"resent": true})";
  const StoreResult<AppendOutcome> again = store_->AppendPairs(id_, {resent, resent});
  ASSERT_OK(again);
  EXPECT_FALSE(again->conflict.has_value());
  EXPECT_EQ(again->duplicates, 2);
  EXPECT_EQ(again->items[0].index, 0);
  // 1e-9 apart is another pose.
  resent.T_base_flange.matrix()(0, 3) += 1e-9;
  EXPECT_TRUE(store_->AppendPairs(id_, {resent})->conflict.has_value());
  resent = SamplePair(4, "stop-4");
  resent.T_cam_target.matrix()(1, 1) += 1e-9;
  EXPECT_TRUE(store_->AppendPairs(id_, {resent})->conflict.has_value());
}

// The stored pair was excluded: the resent one (never excluded) is not the same content.
TEST_F(PairConflicts, AnExcludedPairIsNotTheSameContent) {
  Open();
  ASSERT_OK(store_->AppendPairs(id_, {SamplePair(0, "s0")}));
  ASSERT_OK(store_->SetExcluded(id_, 0, true));
  const StoreResult<AppendOutcome> again = store_->AppendPairs(id_, {SamplePair(0, "s0")});
  ASSERT_OK(again);
  ASSERT_TRUE(again->conflict.has_value());
  EXPECT_NE(again->conflict->reason.find("excluded"), std::string::npos);
  ASSERT_OK(store_->SetExcluded(id_, 0, false));
  EXPECT_EQ(store_->AppendPairs(id_, {SamplePair(0, "s0")})->duplicates, 1);
}

TEST_F(PairConflicts, IdsOver256BytesAreInvalid) {
  Open();
  ASSERT_OK(store_->AppendPairs(id_, {SamplePair(0, std::string(kMaxClientIdBytes, 'x'))}));
  const Status status =
      store_->AppendPairs(id_, {SamplePair(1), SamplePair(2, std::string(257, 'y'))}).status();
  EXPECT_TRUE(status.IsInvalid()) << status.ToString();
  EXPECT_NE(status.message().find("pair 1"), std::string::npos) << status.message();
  EXPECT_EQ(store_->GetPairs(id_)->size(), 1u);
}

TEST_F(SessionLimit, ABatchBeyondTheLimitStoresNothingDuplicatesDoNotCount) {
  StoreOptions options;
  options.max_pairs_per_session = 10;
  Open(options);
  ASSERT_OK(store_->AppendPairs(id_, SampleBatch(0, 8, "p")));
  const Status full = store_->AppendPairs(id_, SampleBatch(8, 3, "q")).status();
  EXPECT_TRUE(full.IsSessionFull()) << full.ToString();
  EXPECT_NE(full.message().find("10"), std::string::npos) << full.message();
  EXPECT_EQ(store_->GetPairs(id_)->size(), 8u);
  // Eight duplicates and two new pairs reach the limit exactly.
  std::vector<NewPair> batch = SampleBatch(0, 8, "p");
  for (NewPair& pair : SampleBatch(8, 2, "q")) batch.push_back(std::move(pair));
  ASSERT_OK(store_->AppendPairs(id_, batch));
  EXPECT_EQ(Get().pair_count, 10);
  EXPECT_TRUE(store_->AppendPairs(id_, {SamplePair(99)}).status().IsSessionFull());
  EXPECT_EQ(store_->AppendPairs(id_, SampleBatch(0, 3, "p"))->duplicates, 3);  // retries still ok
  // Other sessions have their own count.
  const std::string other = store_->CreateSession(SampleSpec()).value().id;
  EXPECT_EQ(store_->AppendPairs(other, SampleBatch(0, 10, ""))->accepted, 10);
}

TEST_F(SessionLimit, ConcurrentWritersNeverPassTheLimit) {
  StoreOptions options;
  options.max_pairs_per_session = 100;
  Open(options);
  std::atomic<int> stored{0}, refused{0}, failed{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < 8; ++w) {
    writers.emplace_back([&, w] {
      for (int b = 0; b < 10; ++b) {
        const StoreResult<AppendOutcome> outcome = store_->AppendPairs(
            id_, SampleBatch(0, 3, "w" + std::to_string(w) + "b" + std::to_string(b) + "-"));
        if (outcome.ok()) {
          stored += outcome->accepted;
        } else if (outcome.status().IsSessionFull()) {
          ++refused;
        } else {
          ++failed;
        }
      }
    });
  }
  for (std::thread& writer : writers) writer.join();
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(stored, 99);  // 33 whole batches of 3; the 34th would pass 100
  EXPECT_EQ(refused, 80 - 33);
  const std::vector<PairRecord> pairs = store_->GetPairs(id_).value();
  EXPECT_EQ(pairs.size(), 99u);
  ExpectDenseIndices(pairs);
}

// A solve records the revision it read; pairs changed since make it stale.
NewSolve SolveAt(std::int64_t read_revision, const std::string& calibration) {
  NewSolve solve;
  solve.method = Method::kIdq;
  solve.calibration_json = calibration;
  solve.new_state = SessionState::kSolved;
  solve.read_revision = read_revision;
  return solve;
}

TEST_F(StaleSolves, ASolveOnPairsThatChangedIsKeptButNeverTheLatest) {
  Open();
  ASSERT_OK(store_->AppendPairs(id_, SampleBatch(0, 5, "p")));
  const SessionPairs first = store_->GetSessionPairs(id_).value();
  EXPECT_EQ(first.pairs.size(), 5u);
  ASSERT_OK(store_->AddSolve(id_, SolveAt(first.session.revision, R"({"pose_count": 5})")));
  EXPECT_FALSE(store_->LatestSolve(id_).value()->stale);

  // A slow solve reads revision R; meanwhile stop 0 is excluded; it is stored after.
  ASSERT_OK(store_->UpdateSessionState(id_, SessionState::kSolving, "", std::nullopt));
  const SessionPairs read = store_->GetSessionPairs(id_).value();
  ASSERT_OK(store_->SetExcluded(id_, 0, true));
  const StoreResult<SolveRecord> late =
      store_->AddSolve(id_, SolveAt(read.session.revision, R"({"pose_count": 5, "late": 1})"));
  ASSERT_OK(late);
  EXPECT_TRUE(late->stale);
  EXPECT_EQ(late->read_revision, read.session.revision);
  EXPECT_EQ(store_->GetSolve(id_, late->number)->stale, true);  // in the history
  EXPECT_EQ(store_->ListSolves(id_, 10, "")->items.front().number, late->number);
  EXPECT_EQ(store_->LatestSolve(id_).value()->number, 1);  // not the latest calibration
  const Session session = Get();
  EXPECT_EQ(session.state, SessionState::kReady);  // not solved, and not left solving
  EXPECT_NE(session.state_reason.find("changed"), std::string::npos) << session.state_reason;

  // New pairs make a solve stale too; a solve on the current revision is not.
  const SessionPairs again = store_->GetSessionPairs(id_).value();
  ASSERT_OK(store_->AppendPairs(id_, SampleBatch(5, 1, "p5-")));
  EXPECT_TRUE(store_->AddSolve(id_, SolveAt(again.session.revision, "{}"))->stale);
  const SessionPairs current = store_->GetSessionPairs(id_).value();
  ASSERT_OK(store_->UpdateSessionState(id_, SessionState::kSolving, "", std::nullopt));
  const StoreResult<SolveRecord> fresh =
      store_->AddSolve(id_, SolveAt(current.session.revision, R"({"pose_count": 5})"));
  EXPECT_FALSE(fresh->stale);
  EXPECT_EQ(store_->LatestSolve(id_).value()->number, fresh->number);
  EXPECT_EQ(Get().state, SessionState::kSolved);
}

// Revisions that change no pair (state updates, other solves, duplicate-only batches, an
// exclusion set to what it was) do not make a solve stale.
TEST_F(StaleSolves, ChangesThatLeaveThePairsAloneDoNotMakeItStale) {
  Open();
  ASSERT_OK(store_->AppendPairs(id_, SampleBatch(0, 4, "p")));
  const SessionPairs read = store_->GetSessionPairs(id_).value();
  ASSERT_OK(store_->UpdateSessionState(id_, SessionState::kSolving, "", std::nullopt));
  ASSERT_OK(store_->AddSolve(id_, SolveAt(read.session.revision, "{}")));
  ASSERT_OK(store_->AppendPairs(id_, SampleBatch(0, 4, "p")));
  ASSERT_OK(store_->SetExcluded(id_, 1, false));
  const StoreResult<SolveRecord> second =
      store_->AddSolve(id_, SolveAt(read.session.revision, "{}"));
  EXPECT_FALSE(second->stale);
  EXPECT_EQ(store_->LatestSolve(id_).value()->number, 2);
}

}  // namespace
}  // namespace handeye::storage::testing
