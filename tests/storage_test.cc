// The store's contract on one thread: sessions, pose pairs, exclusion and solve history, read back
// exactly as written; batches all-or-nothing; duplicate client ids acknowledged, not stored twice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "storage_test_support.h"
#include "tests/full_precision_pair.h"

namespace handeye::storage::testing {
namespace {

// Every test runs on both engines (Sqlite, Postgres).
class StoreTest : public ::testing::TestWithParam<Engine> {
 protected:
  void SetUp() override {
    if (database_.db.empty()) GTEST_SKIP() << database_.skip_reason;
    store_ = MustOpen(database_.db);
    ASSERT_NE(store_, nullptr);
  }
  std::string NewSessionId(const std::string& name = "cell 4") {
    StoreResult<Session> session = store_->CreateSession(SampleSpec(name));
    EXPECT_TRUE(session.ok()) << session.status().ToString();
    return session.ok() ? session->id : std::string();
  }
  Session Get(const std::string& id) { return store_->GetSession(id).value(); }

  TestDatabase database_{GetParam()};
  std::unique_ptr<Store> store_;
};

class Sessions : public StoreTest {};
class Pairs : public StoreTest {};
class Solves : public StoreTest {};
INSTANTIATE_TEST_SUITE_P(Engines, Sessions, kEngines, EngineName());
INSTANTIATE_TEST_SUITE_P(Engines, Pairs, kEngines, EngineName());
INSTANTIATE_TEST_SUITE_P(Engines, Solves, kEngines, EngineName());

// The settings' enums as the store keeps them (text, solver/setting_names.h).
class StoredNames : public StoreTest {
 protected:
  // Writes `value` into `table`.`column` of the rows matching `where`, as a damaged database or a
  // newer version's wider schema could hold it: the column's CHECK of allowed names (where it has
  // one) set aside.
  void WriteRaw(const std::string& table, const std::string& column, const std::string& value,
                const std::string& where) {
    const std::string update =
        "UPDATE " + table + " SET " + column + " = '" + value + "' WHERE " + where + ";";
    database_.RawSql(GetParam() == Engine::kSqlite
                         ? "PRAGMA ignore_check_constraints = ON; " + update
                         : "ALTER TABLE " + table + " DROP CONSTRAINT IF EXISTS " + table + "_" +
                               column + "_check; " + update);
  }
};
INSTANTIATE_TEST_SUITE_P(Engines, StoredNames, kEngines, EngineName());

TEST_P(Sessions, CreateAndRead) {
  SessionSpec spec = SampleSpec("bench cell");
  spec.configuration = Configuration::kEyeToHand;
  spec.length_unit = LengthUnit::kMillimetre;
  spec.angle_unit = AngleUnit::kDegree;
  spec.pairing = Pairing::kConsecutive;
  spec.solver = {Method::kCdq, TranslationNorm::kL2, true, R"({"max_iterations": 20})"};
  spec.auto_solve = {false, 7.5, 12.0};
  const StoreResult<Session> created = store_->CreateSession(spec);
  ASSERT_OK(created);
  EXPECT_EQ(created->id.size(), 16u);
  EXPECT_EQ(created->id.find_first_not_of("abcdefghijklmnopqrstuvwxyz234567"), std::string::npos);
  EXPECT_EQ(created->revision, 1);
  EXPECT_EQ(created->state, SessionState::kCollecting);
  EXPECT_GT(created->created_at_ms, 1'600'000'000'000);
  EXPECT_EQ(created->created_at_ms, created->updated_at_ms);

  const Session read = Get(created->id);
  EXPECT_EQ(read.spec.name, "bench cell");
  EXPECT_EQ(read.spec.configuration, Configuration::kEyeToHand);
  EXPECT_EQ(read.spec.length_unit, LengthUnit::kMillimetre);
  EXPECT_EQ(read.spec.angle_unit, AngleUnit::kDegree);
  EXPECT_EQ(read.spec.pairing, Pairing::kConsecutive);
  EXPECT_EQ(read.spec.solver.method, Method::kCdq);
  EXPECT_EQ(read.spec.solver.translation_norm, TranslationNorm::kL2);
  EXPECT_TRUE(read.spec.solver.refine);
  EXPECT_EQ(read.spec.solver.options_json, R"({"max_iterations": 20})");
  EXPECT_FALSE(read.spec.auto_solve.enabled);
  EXPECT_EQ(read.spec.auto_solve.min_rotation_deg, 7.5);
  EXPECT_EQ(read.spec.auto_solve.min_axis_angle_deg, 12.0);
  EXPECT_EQ(read.pair_count, 0);
  EXPECT_EQ(read.solve_count, 0);
}

TEST_P(Sessions, IdsAreUnique) {
  std::set<std::string> ids;
  for (int i = 0; i < 50; ++i) ids.insert(NewSessionId());
  EXPECT_EQ(ids.size(), 50u);
}

TEST_P(Sessions, InvalidSpecIsRejected) {
  SessionSpec spec = SampleSpec();
  spec.solver.options_json = "[1, 2";
  EXPECT_TRUE(store_->CreateSession(spec).status().IsInvalid());
}

TEST_P(Sessions, ListPagesInCreationOrderWithStableCursors) {
  std::vector<std::string> created;
  for (int i = 0; i < 7; ++i) created.push_back(NewSessionId("s" + std::to_string(i)));
  std::vector<std::string> listed;
  std::string cursor;
  int pages = 0;
  do {
    const StoreResult<Page<Session>> page = store_->ListSessions(3, cursor);
    ASSERT_OK(page);
    for (const Session& s : page->items) listed.push_back(s.id);
    if (pages++ == 0) created.push_back(NewSessionId("late"));  // appears at the end, once
    cursor = page->next_cursor.value_or("");
  } while (!cursor.empty());
  EXPECT_EQ(listed, created);
  EXPECT_EQ(pages, 3);
}

TEST_P(Sessions, DeleteRemovesSessionPairsAndSolves) {
  const std::string doomed = NewSessionId();
  const std::string kept = NewSessionId();
  ASSERT_OK(store_->AppendPairs(doomed, SampleBatch(0, 3, "p")));
  ASSERT_OK(store_->AppendPairs(kept, SampleBatch(0, 2, "p")));
  ASSERT_OK(store_->AddSolve(doomed, {SolveTrigger::kAuto, Method::kIdq, "{}", "{}", {}, "", {}}));
  ASSERT_OK(store_->DeleteSession(doomed));
  EXPECT_TRUE(store_->GetSession(doomed).status().IsNotFound());
  EXPECT_TRUE(store_->GetPairs(doomed).status().IsNotFound());
  EXPECT_TRUE(store_->DeleteSession(doomed).IsNotFound());
  EXPECT_EQ(store_->GetPairs(kept)->size(), 2u);
}

TEST_P(Sessions, StateUpdatesBumpRevisionAndDetectConflicts) {
  const std::string id = NewSessionId();
  const StoreResult<Session> ready =
      store_->UpdateSessionState(id, SessionState::kReady, "enough motions", std::nullopt);
  ASSERT_OK(ready);
  EXPECT_EQ(ready->state, SessionState::kReady);
  EXPECT_EQ(ready->state_reason, "enough motions");
  EXPECT_EQ(ready->revision, 2);
  EXPECT_TRUE(store_->UpdateSessionState(id, SessionState::kSolved, "", 1).status().IsConflict());
  EXPECT_EQ(Get(id).state, SessionState::kReady);
  ASSERT_OK(store_->UpdateSessionState(id, SessionState::kSolved, "", 2));
  EXPECT_EQ(Get(id).revision, 3);
}

TEST_P(Sessions, EveryCallOnAnUnknownSessionIsNotFound) {
  const std::string id = "nosuchsession000";
  EXPECT_TRUE(store_->GetSession(id).status().IsNotFound());
  EXPECT_TRUE(store_->DeleteSession(id).IsNotFound());
  EXPECT_TRUE(store_->UpdateSessionState(id, SessionState::kReady, "", {}).status().IsNotFound());
  EXPECT_TRUE(store_->AppendPairs(id, SampleBatch(0, 1, "")).status().IsNotFound());
  EXPECT_TRUE(store_->ListPairs(id, 10, "").status().IsNotFound());
  EXPECT_TRUE(store_->GetPairs(id).status().IsNotFound());
  EXPECT_TRUE(store_->SetExcluded(id, 0, true).status().IsNotFound());
  EXPECT_TRUE(store_->AddSolve(id, {}).status().IsNotFound());
  EXPECT_TRUE(store_->GetSolve(id, 1).status().IsNotFound());
  EXPECT_TRUE(store_->ListSolves(id, 10, "").status().IsNotFound());
  EXPECT_TRUE(store_->LatestSolve(id).status().IsNotFound());
}

TEST_P(Sessions, BadLimitsAndCursorsAreInvalid) {
  const std::string id = NewSessionId();
  EXPECT_TRUE(store_->ListSessions(0, "").status().IsInvalid());
  EXPECT_TRUE(store_->ListSessions(kMaxPageSize + 1, "").status().IsInvalid());
  EXPECT_TRUE(store_->ListSessions(10, "x1").status().IsInvalid());
  EXPECT_TRUE(store_->ListPairs(id, 10, "-3").status().IsInvalid());
  EXPECT_TRUE(store_->ListSolves(id, 10, "12abc").status().IsInvalid());
}

TEST_P(Pairs, AppendAssignsDenseIndicesAndKeepsEverythingExactly) {
  const std::string id = NewSessionId();
  const StoreResult<AppendOutcome> first = store_->AppendPairs(id, SampleBatch(0, 3, "a"));
  ASSERT_OK(first);
  EXPECT_EQ(first->accepted, 3);
  EXPECT_EQ(first->duplicates, 0);
  const StoreResult<AppendOutcome> second = store_->AppendPairs(id, SampleBatch(3, 2, ""));
  ASSERT_OK(second);
  EXPECT_EQ(second->items[0].index, 3);
  EXPECT_EQ(second->items[1].index, 4);
  EXPECT_EQ(second->revision, 3);

  const std::vector<PairRecord> pairs = store_->GetPairs(id).value();
  ASSERT_EQ(pairs.size(), 5u);
  ExpectDenseIndices(pairs);
  for (int i = 0; i < 5; ++i) {
    const NewPair expected = SamplePair(i);
    const PairRecord& pair = pairs[static_cast<std::size_t>(i)];
    EXPECT_EQ(pair.received_json, expected.received_json);
    EXPECT_EQ(pair.T_base_flange.matrix(), expected.T_base_flange.matrix());  // bit for bit
    EXPECT_EQ(pair.T_cam_target.matrix(), expected.T_cam_target.matrix());
    EXPECT_FALSE(pair.excluded);
    EXPECT_GT(pair.received_at_ms, 0);
  }
  EXPECT_EQ(pairs[1].client_id, "a1");
  EXPECT_EQ(pairs[4].client_id, std::nullopt);
  EXPECT_EQ(Get(id).pair_count, 5);
}

using handeye::test_data::kFullPrecisionPair;

// Schema version 6 (issue 18: the database within 0.5 KB a pair): the received text deflated,
// each pose 12 doubles (the last row of the 4x4 matrix implied), read back exactly all the same.
TEST_P(Pairs, AreStoredCompactlyAndReadBackExactly) {
  const std::string id = NewSessionId();
  NewPair pair = SamplePair(7, "compact");
  pair.received_json = kFullPrecisionPair;
  ASSERT_OK(store_->AppendPairs(id, {pair}));
  const std::string sizes = database_.RawQuery(
      "SELECT length(received), length(t_base_flange), length(t_cam_target) FROM pairs");
  int received = 0, robot = 0, camera = 0;
  ASSERT_EQ(std::sscanf(sizes.c_str(), "%d|%d|%d", &received, &robot, &camera), 3) << sizes;
  EXPECT_LE(received, 245) << "of " << std::string(kFullPrecisionPair).size() << " bytes of text";
  EXPECT_EQ(robot, 96);
  EXPECT_EQ(camera, 96);
  const PairRecord stored = store_->GetPairs(id).value().at(0);
  EXPECT_EQ(stored.received_json, kFullPrecisionPair);
  EXPECT_EQ(stored.T_base_flange.matrix(), pair.T_base_flange.matrix());  // bit for bit
  EXPECT_EQ(stored.T_cam_target.matrix(), pair.T_cam_target.matrix());
}

// A stored text damaged on disk (or by hand) is never read as other text: the read fails with
// kCorrupt naming the column.
TEST_P(Pairs, ADamagedStoredTextReadsAsCorruptNamingTheColumn) {
  const bool sqlite = GetParam() == Engine::kSqlite;
  const std::string id = NewSessionId();
  NewPair pair = SamplePair(7);
  pair.received_json = kFullPrecisionPair;
  ASSERT_OK(store_->AppendPairs(id, {pair}));
  const std::string hex_of = sqlite ? "hex(received)" : "encode(received, 'hex')";
  std::string original = database_.RawQuery("SELECT " + hex_of + " FROM pairs");
  ASSERT_GT(original.size(), 20u);
  original.pop_back();  // the newline
  const auto write = [&](const std::string& hex) {
    database_.RawSql("UPDATE pairs SET received = " +
                     (sqlite ? "x'" + hex + "'" : "'\\x" + hex + "'::bytea") + ";");
  };
  struct Case {
    const char* what;
    std::string hex;
  };
  std::string flipped = original;
  flipped[40] = flipped[40] == '0' ? '1' : '0';  // a bit of the deflate stream
  std::string crc = original;
  crc[3] = crc[3] == '0' ? '1' : '0';  // a bit of the CRC-32
  const Case cases[] = {
      {"a flipped bit", flipped},
      {"a wrong CRC-32", crc},
      {"truncated", original.substr(0, original.size() - 8)},
      {"bytes appended", original + "00"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    write(c.hex);
    const Status status = store_->GetPairs(id).status();
    EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
    EXPECT_NE(status.message().find("pairs.received"), std::string::npos) << status.message();
    EXPECT_TRUE(store_->ListPairs(id, 10, "").status().IsCorrupt());
  }
  write(original);
  EXPECT_EQ(store_->GetPairs(id).value().at(0).received_json, kFullPrecisionPair);
}

// A batch with one bad pair in the middle stores nothing at all.
TEST_P(Pairs, ABadPairRollsBackTheWholeBatch) {
  struct Case {
    const char* what;
    void (*spoil)(NewPair&);
  };
  const Case cases[] = {
      {"NaN in the robot pose", [](NewPair& p) { p.T_base_flange.matrix()(0, 3) = std::nan(""); }},
      {"infinite camera pose",
       [](NewPair& p) { p.T_cam_target.matrix()(1, 1) = std::numeric_limits<double>::infinity(); }},
      {"malformed JSON", [](NewPair& p) { p.received_json = R"({"robot": )"; }},
      {"JSON that is not an object", [](NewPair& p) { p.received_json = "[1, 2, 3]"; }},
  };
  const std::string id = NewSessionId();
  ASSERT_OK(store_->AppendPairs(id, SampleBatch(0, 2, "ok")));
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    std::vector<NewPair> batch = SampleBatch(10, 4, std::string("bad-") + c.what);
    c.spoil(batch[2]);
    const Status status = store_->AppendPairs(id, batch).status();
    EXPECT_TRUE(status.IsInvalid()) << status.ToString();
    EXPECT_NE(status.message().find("pair 2"), std::string::npos) << status.message();
    EXPECT_EQ(Get(id).pair_count, 2);
    EXPECT_EQ(Get(id).revision, 2);
    EXPECT_EQ(store_->GetPairs(id)->size(), 2u);
  }
  // The ids of the failed batches were not kept: the same batch, repaired, is stored whole.
  const StoreResult<AppendOutcome> retry = store_->AppendPairs(id, SampleBatch(10, 4,
                                                                               "bad-"
                                                                               "NaN in the "
                                                                               "robot pose"));
  ASSERT_OK(retry);
  EXPECT_EQ(retry->accepted, 4);
  EXPECT_EQ(retry->items[0].index, 2);
}

TEST_P(Pairs, DuplicateIdsAreAcknowledgedWithTheirIndexAndNotStoredTwice) {
  const std::string id = NewSessionId();
  ASSERT_OK(store_->AppendPairs(id, {SamplePair(0, "stop-0"), SamplePair(1, "stop-1")}));
  // A retry of stop-1, a new stop-2 given twice in one batch, and two pairs without ids.
  const StoreResult<AppendOutcome> outcome =
      store_->AppendPairs(id, {SamplePair(1, "stop-1"), SamplePair(2, "stop-2"),
                               SamplePair(2, "stop-2"), SamplePair(3), SamplePair(3)});
  ASSERT_OK(outcome);
  EXPECT_EQ(outcome->accepted, 3);
  EXPECT_EQ(outcome->duplicates, 2);
  const std::vector<std::pair<std::int64_t, bool>> expected = {
      {1, true}, {2, false}, {2, true}, {3, false}, {4, false}};
  ASSERT_EQ(outcome->items.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(outcome->items[i].index, expected[i].first) << i;
    EXPECT_EQ(outcome->items[i].duplicate, expected[i].second) << i;
  }
  EXPECT_EQ(store_->GetPairs(id)->size(), 5u);
  // Ids are per session: another session may use the same ones.
  const std::string other = NewSessionId();
  EXPECT_EQ(store_->AppendPairs(other, {SamplePair(0, "stop-1")})->accepted, 1);
}

TEST_P(Pairs, AllDuplicateBatchChangesNothing) {
  const std::string id = NewSessionId();
  ASSERT_OK(store_->AppendPairs(id, SampleBatch(0, 3, "p")));
  const Session before = Get(id);
  const StoreResult<AppendOutcome> again = store_->AppendPairs(id, SampleBatch(0, 3, "p"));
  ASSERT_OK(again);
  EXPECT_EQ(again->duplicates, 3);
  EXPECT_EQ(again->revision, before.revision);
  EXPECT_EQ(Get(id).revision, before.revision);
  EXPECT_EQ(Get(id).updated_at_ms, before.updated_at_ms);
}

TEST_P(Pairs, ListPagesInIndexOrder) {
  const std::string id = NewSessionId();
  ASSERT_OK(store_->AppendPairs(id, SampleBatch(0, 10, "")));
  std::vector<std::int64_t> indices;
  std::string cursor;
  do {
    const StoreResult<Page<PairRecord>> page = store_->ListPairs(id, 4, cursor);
    ASSERT_OK(page);
    for (const PairRecord& pair : page->items) indices.push_back(pair.index);
    cursor = page->next_cursor.value_or("");
  } while (!cursor.empty());
  EXPECT_EQ(indices, (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}));
  // An exact multiple of the page size ends without an empty extra page.
  EXPECT_FALSE(store_->ListPairs(id, 10, "")->next_cursor.has_value());
}

TEST_P(Pairs, ExclusionTogglesAndCountsAsAChangeOnlyWhenItIsOne) {
  const std::string id = NewSessionId();
  ASSERT_OK(store_->AppendPairs(id, SampleBatch(0, 3, "")));
  const std::int64_t revision = Get(id).revision;
  const StoreResult<PairRecord> excluded = store_->SetExcluded(id, 1, true);
  ASSERT_OK(excluded);
  EXPECT_TRUE(excluded->excluded);
  EXPECT_EQ(Get(id).revision, revision + 1);
  ASSERT_OK(store_->SetExcluded(id, 1, true));  // no change
  EXPECT_EQ(Get(id).revision, revision + 1);
  const std::vector<PairRecord> pairs = store_->GetPairs(id).value();
  EXPECT_FALSE(pairs[0].excluded);
  EXPECT_TRUE(pairs[1].excluded);
  EXPECT_EQ(pairs.size(), 3u);  // excluded pairs stay, with their index
  ASSERT_OK(store_->SetExcluded(id, 1, false));
  EXPECT_FALSE(store_->GetPairs(id)->at(1).excluded);
  EXPECT_TRUE(store_->SetExcluded(id, 3, true).status().IsNotFound());
}

TEST_P(Solves, HistoryIsNumberedAndListedNewestFirst) {
  const std::string id = NewSessionId();
  EXPECT_EQ(store_->LatestSolve(id).value(), std::nullopt);
  for (int n = 1; n <= 5; ++n) {
    NewSolve solve{n % 2 ? SolveTrigger::kAuto : SolveTrigger::kManual,
                   n < 3 ? Method::kIdq : Method::kCdq,
                   R"({"refine": false})",
                   R"({"pose_count": )" + std::to_string(n) + "}",
                   {},
                   "",
                   {}};
    const StoreResult<SolveRecord> added = store_->AddSolve(id, solve);
    ASSERT_OK(added);
    EXPECT_EQ(added->number, n);
  }
  const SolveRecord second = store_->GetSolve(id, 2).value();
  EXPECT_EQ(second.trigger, SolveTrigger::kManual);
  EXPECT_EQ(second.method, Method::kIdq);
  EXPECT_EQ(second.options_json, R"({"refine": false})");
  EXPECT_EQ(second.calibration_json, R"({"pose_count": 2})");
  EXPECT_TRUE(store_->GetSolve(id, 6).status().IsNotFound());
  EXPECT_EQ(store_->LatestSolve(id).value()->number, 5);
  EXPECT_EQ(Get(id).solve_count, 5);

  std::vector<std::int64_t> numbers;
  std::string cursor;
  do {
    const StoreResult<Page<SolveRecord>> page = store_->ListSolves(id, 2, cursor);
    ASSERT_OK(page);
    for (const SolveRecord& solve : page->items) numbers.push_back(solve.number);
    cursor = page->next_cursor.value_or("");
  } while (!cursor.empty());
  EXPECT_EQ(numbers, (std::vector<std::int64_t>{5, 4, 3, 2, 1}));
}

// Only the sessions holding a verification are drift candidates (the /metrics gauge reads no
// other session's status), in creation order; a deleted one is gone from the list.
TEST_P(Solves, SessionsWithVerificationsAreExactlyThoseHoldingOne) {
  const std::string none = NewSessionId("no verification");
  const std::string one = NewSessionId("one");
  const std::string two = NewSessionId("two");
  for (const std::string& id : {none, one, two}) {
    ASSERT_OK(store_->AddSolve(
        id, NewSolve{SolveTrigger::kAuto, Method::kIdq, "{}", R"({"pose_count": 3})", {}, "", {}}));
  }
  const NewVerification verification{1, R"({"robot": {}})", R"({"verdict": "consistent"})", false};
  ASSERT_OK(store_->AddVerification(one, verification));
  ASSERT_OK(store_->AddVerification(two, verification));
  ASSERT_OK(store_->AddVerification(two, verification));
  const auto position = [](const std::vector<std::string>& ids, const std::string& id) {
    return std::find(ids.begin(), ids.end(), id) - ids.begin();
  };
  const std::vector<std::string> ids = store_->SessionsWithVerifications().value();
  EXPECT_EQ(std::count(ids.begin(), ids.end(), none), 0);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), one), 1);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), two), 1);
  EXPECT_LT(position(ids, one), position(ids, two));
  ASSERT_OK(store_->DeleteSession(two));
  const std::vector<std::string> after = store_->SessionsWithVerifications().value();
  EXPECT_EQ(std::count(after.begin(), after.end(), two), 0);
  EXPECT_EQ(std::count(after.begin(), after.end(), one), 1);
}

TEST_P(Solves, ASolveCarriesItsStateChangeInTheSameTransaction) {
  const std::string id = NewSessionId();
  NewSolve solve{SolveTrigger::kAuto,   Method::kIdq,  "{}", "{}",
                 SessionState::kSolved, "rms 0.1 deg", {}};
  ASSERT_OK(store_->AddSolve(id, solve));
  const Session session = Get(id);
  EXPECT_EQ(session.state, SessionState::kSolved);
  EXPECT_EQ(session.state_reason, "rms 0.1 deg");
  EXPECT_EQ(session.revision, 2);
  // A calibration that is not JSON is refused, and takes the state change down with it.
  solve = {SolveTrigger::kAuto, Method::kIdq, "{}", "{not json", SessionState::kFailed, "x", {}};
  EXPECT_TRUE(store_->AddSolve(id, solve).status().IsInvalid());
  EXPECT_EQ(Get(id).state, SessionState::kSolved);
  EXPECT_EQ(Get(id).solve_count, 1);
}

TEST_P(StoredNames, EverySettingComesBackAsItself) {
  int i = 0;
  for (Method method : {Method::kIdq, Method::kCdq, Method::kTsaiLenz, Method::kParkMartin}) {
    for (TranslationNorm norm : {TranslationNorm::kLinf, TranslationNorm::kL2}) {
      for (LengthUnit length : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
        for (AngleUnit angle : {AngleUnit::kRadian, AngleUnit::kDegree}) {
          SessionSpec spec = SampleSpec("settings " + std::to_string(i));
          spec.configuration = i % 2 ? Configuration::kEyeToHand : Configuration::kEyeInHand;
          spec.pairing = i / 2 % 2 ? Pairing::kConsecutive : Pairing::kAll;
          spec.intake = i / 4 % 2 ? Intake::kStream : Intake::kPairs;
          spec.solver.method = method;
          spec.solver.translation_norm = norm;
          spec.length_unit = length;
          spec.angle_unit = angle;
          const StoreResult<Session> created = store_->CreateSession(spec);
          ASSERT_OK(created);
          const Session read = Get(created->id);
          SCOPED_TRACE(spec.name);
          EXPECT_EQ(read.spec.solver.method, method);
          EXPECT_EQ(read.spec.solver.translation_norm, norm);
          EXPECT_EQ(read.spec.length_unit, length);
          EXPECT_EQ(read.spec.angle_unit, angle);
          EXPECT_EQ(read.spec.configuration, spec.configuration);
          EXPECT_EQ(read.spec.pairing, spec.pairing);
          EXPECT_EQ(read.spec.intake, spec.intake);
          ++i;
        }
      }
    }
    const std::string id = NewSessionId();
    ASSERT_OK(store_->AddSolve(id, {SolveTrigger::kManual, method, "{}", "{}", {}, "", {}}));
    EXPECT_EQ(store_->LatestSolve(id).value()->method, method);
  }
}

// Issue 19 item 3: a stored name the program does not know (a damaged database, or one a newer
// version wrote) fails the read with kCorrupt naming the column and the value; never a default
// in its place (an unknown method used to be read as it was, and solved as IDQ).
TEST_P(StoredNames, AnUnknownStoredNameFailsTheReadNamingTheColumnAndTheValue) {
  struct Case {
    const char* column;
    const char* value;
  };
  for (const Case& c : {Case{"solver_method", "newton"}, Case{"solver_translation_norm", "l1"},
                        Case{"length_unit", "furlong"}, Case{"angle_unit", "grad"},
                        Case{"configuration", "eye_on_hand"}, Case{"pairing", "random"},
                        Case{"intake", "trickle"}, Case{"state", "asleep"}}) {
    SCOPED_TRACE(c.column);
    const std::string id = NewSessionId();
    WriteRaw("sessions", c.column, c.value, "id = '" + id + "'");
    const Status status = store_->GetSession(id).status();
    EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
    EXPECT_NE(status.message().find(std::string("column ") + c.column), std::string::npos)
        << status.ToString();
    EXPECT_NE(status.message().find(std::string("'") + c.value + "'"), std::string::npos)
        << status.ToString();
    EXPECT_TRUE(store_->GetSessionPairs(id).status().IsCorrupt());
  }
}

TEST_P(StoredNames, AnUnknownStoredSolveMethodFailsTheRead) {
  const std::string id = NewSessionId();
  ASSERT_OK(store_->AddSolve(id, {SolveTrigger::kAuto, Method::kCdq, "{}", "{}", {}, "", {}}));
  WriteRaw("solves", "method", "newton", "number = 1");
  const Status status = store_->LatestSolve(id).status();
  EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
  EXPECT_NE(status.message().find("column method holds unknown value 'newton'"), std::string::npos)
      << status.ToString();
}

TEST(Names, RoundTrip) {
  for (SessionState s : {SessionState::kCollecting, SessionState::kReady, SessionState::kSolving,
                         SessionState::kSolved, SessionState::kDegenerate, SessionState::kFailed}) {
    EXPECT_EQ(ParseSessionState(SessionStateName(s)), s);
  }
  EXPECT_EQ(SessionStateName(SessionState::kDegenerate), "degenerate");
  EXPECT_EQ(ParseSolveTrigger("auto"), SolveTrigger::kAuto);
  EXPECT_EQ(ParseSessionState("done"), std::nullopt);
  EXPECT_EQ(std::string(StorageErrorName(StorageError::kFull)), "full");
}

}  // namespace
}  // namespace handeye::storage::testing
