// What only the PostgreSQL store has to show (the shared contract runs in storage_test and
// storage_streams_test on both engines): several stores on one database, as several daemons would
// hold it, keep indices dense and limits exact; solve claims exclude each other and expire; two
// stores opening a new database migrate it once; an unreachable server is kIo on every call and
// the store reconnects once it is back; backup is refused with a pointer to pg_dump.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "old_database_rows.h"
#include "storage/pg_schema.h"
#include "storage_test_support.h"
#include "test_support.h"

namespace handeye::storage::testing {
namespace {

using handeye::testing::PostgresServer;

class PostgresStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = PostgresServer::Shared();
    if (server_ == nullptr) GTEST_SKIP() << PostgresServer::SkipReason();
    uri_ = server_->Database();
  }
  std::string DatabaseName() const { return uri_.substr(uri_.rfind('/') + 1); }

  PostgresServer* server_ = nullptr;
  std::string uri_;
};

TEST_F(PostgresStoreTest, UrisSelectPostgresAndPasswordsStayOutOfLogs) {
  EXPECT_TRUE(IsPostgresUri("postgresql://u@h:5432/db"));
  EXPECT_TRUE(IsPostgresUri("postgres://u@h/db"));
  EXPECT_FALSE(IsPostgresUri("./data/handeye.db"));
  EXPECT_FALSE(IsPostgresUri("postgresql.db"));
  EXPECT_EQ(DisplayDbName("postgresql://u:secret@h:5432/db"), "postgresql://u:***@h:5432/db");
  EXPECT_EQ(DisplayDbName("postgres://h/db?sslmode=require&password=secret"),
            "postgres://h/db?sslmode=require&password=***");
  EXPECT_EQ(DisplayDbName("./handeye.db"), "./handeye.db");
}

TEST_F(PostgresStoreTest, TwoStoresOpeningANewDatabaseTogetherMigrateItOnce) {
  std::vector<std::thread> openers;
  std::atomic<int> opened{0};
  for (int i = 0; i < 4; ++i) {
    openers.emplace_back([&] {
      if (OpenStore(uri_).ok()) ++opened;
    });
  }
  for (std::thread& t : openers) t.join();
  EXPECT_EQ(opened, 4);
  EXPECT_EQ(server_->Psql(DatabaseName(),
                          "SELECT string_agg(version::text, ',' ORDER BY version) "
                          "FROM schema_version"),
            "1,2,3\n");
  // A database newer than this program is refused, not touched.
  server_->Psql(DatabaseName(), "INSERT INTO schema_version (version) VALUES (99)");
  const Status newer = OpenStore(uri_).status();
  EXPECT_TRUE(newer.IsInvalid()) << newer.ToString();
}

// Version 3 rewrote the rows of version 2 (compressed texts, 96-byte poses; the texts in C++): a
// version-2 database written by hand opens, and every pair, stream sample and verification reads
// back identical.
TEST_F(PostgresStoreTest, FromVersion2EveryRowReadsBackIdentical) {
  server_->Psql(DatabaseName(), std::string(PgMigrationSql(1)) + std::string(PgMigrationSql(2)) +
                                    R"sql(
                CREATE TABLE schema_version (version INTEGER PRIMARY KEY,
                  applied_at TIMESTAMPTZ NOT NULL DEFAULT now());
                INSERT INTO schema_version (version) VALUES (1), (2);)sql" +
                                    OldRowsSql(/*postgres=*/true));
  std::unique_ptr<Store> store = MustOpen(uri_);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(server_->Psql(DatabaseName(), "SELECT max(version) FROM schema_version"), "3\n");
  ExpectOldRowsReadBack(*store);
  EXPECT_EQ(server_->Psql(DatabaseName(),
                          "SELECT DISTINCT pg_typeof(received), length(t_base_flange), "
                          "length(t_cam_target) FROM pairs"),
            "bytea|96|96\n");
  EXPECT_EQ(server_->Psql(DatabaseName(),
                          "SELECT DISTINCT pg_typeof(received), length(pose) FROM stream_samples"),
            "bytea|96\n");
}

TEST_F(PostgresStoreTest, ConcurrentBatchesFromSeveralStoresKeepIndicesDenseAndTheLimitExact) {
  constexpr int kStores = 3, kThreadsPerStore = 3, kBatches = 8, kBatchSize = 5;
  constexpr int kLimit = 100;  // fewer than the 3 * 3 * 8 * 5 = 360 pairs offered
  StoreOptions options;
  options.max_pairs_per_session = kLimit;
  std::vector<std::unique_ptr<Store>> stores;
  for (int i = 0; i < kStores; ++i) stores.push_back(MustOpen(uri_, options));
  ASSERT_NE(stores.back(), nullptr);
  const std::string id = stores[0]->CreateSession(SampleSpec("shared"))->id;
  std::atomic<int> accepted{0}, full{0}, failed{0};
  std::vector<std::thread> writers;
  for (int s = 0; s < kStores; ++s) {
    for (int t = 0; t < kThreadsPerStore; ++t) {
      writers.emplace_back([&, s, t] {
        for (int b = 0; b < kBatches; ++b) {
          const std::string prefix =
              "s" + std::to_string(s) + "t" + std::to_string(t) + "b" + std::to_string(b) + "-";
          const auto outcome = stores[static_cast<std::size_t>(s)]->AppendPairs(
              id, SampleBatch(b * kBatchSize, kBatchSize, prefix));
          if (outcome.ok()) {
            accepted += outcome->accepted;
          } else if (outcome.status().IsSessionFull()) {
            ++full;
          } else {
            ++failed;
          }
        }
      });
    }
  }
  for (std::thread& w : writers) w.join();
  EXPECT_EQ(failed, 0);
  EXPECT_GT(full, 0);
  const std::vector<PairRecord> pairs = stores[1]->GetPairs(id).value();
  ExpectDenseIndices(pairs);
  EXPECT_EQ(static_cast<int>(pairs.size()), accepted.load());
  EXPECT_EQ(pairs.size() % kBatchSize, 0u);  // whole batches only
  EXPECT_LE(pairs.size(), static_cast<std::size_t>(kLimit));
  EXPECT_GT(pairs.size(), static_cast<std::size_t>(kLimit - kBatchSize));
  EXPECT_EQ(stores[2]->GetSession(id)->pair_count, static_cast<std::int64_t>(pairs.size()));
}

TEST_F(PostgresStoreTest, AStaleSolveIsDetectedAcrossStores) {
  const std::unique_ptr<Store> a = MustOpen(uri_), b = MustOpen(uri_);
  const std::string id = a->CreateSession(SampleSpec())->id;
  ASSERT_OK(a->AppendPairs(id, SampleBatch(0, 3, "p")));
  const std::int64_t read_at = a->GetSessionPairs(id)->session.revision;
  ASSERT_OK(b->AppendPairs(id, SampleBatch(3, 1, "q")));  // another daemon, meanwhile
  NewSolve solve{SolveTrigger::kAuto, Method::kIdq, "{}", "{}", SessionState::kSolved, "", read_at};
  const StoreResult<SolveRecord> stored = a->AddSolve(id, solve);
  ASSERT_OK(stored);
  EXPECT_TRUE(stored->stale);
  EXPECT_EQ(b->LatestSolve(id).value(), std::nullopt);
}

TEST_F(PostgresStoreTest, SolveClaimsExcludeEachOtherAndExpireWithTheirLease) {
  const std::unique_ptr<Store> a = MustOpen(uri_), b = MustOpen(uri_);
  EXPECT_TRUE(a->SharedByProcesses());
  EXPECT_TRUE(a->ClaimSolve("session-1", std::chrono::seconds(30)).value());
  EXPECT_FALSE(b->ClaimSolve("session-1", std::chrono::seconds(30)).value());
  EXPECT_FALSE(a->ClaimSolve("session-1", std::chrono::seconds(30)).value());  // not reentrant
  EXPECT_TRUE(b->ClaimSolve("session-2", std::chrono::seconds(30)).value());
  ASSERT_OK(b->ReleaseSolve("session-1"));  // not b's: nothing happens
  EXPECT_FALSE(b->ClaimSolve("session-1", std::chrono::seconds(30)).value());
  ASSERT_OK(a->ReleaseSolve("session-1"));
  EXPECT_TRUE(b->ClaimSolve("session-1", std::chrono::seconds(1)).value());
  // b "is killed": its claim holds until the lease passes, then a takes it over.
  EXPECT_FALSE(a->ClaimSolve("session-1", std::chrono::seconds(30)).value());
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  EXPECT_TRUE(a->ClaimSolve("session-1", std::chrono::seconds(30)).value());
}

TEST_F(PostgresStoreTest, ClaimsAreGrantedOnceAmongManyClaimants) {
  std::vector<std::unique_ptr<Store>> stores;
  for (int i = 0; i < 4; ++i) stores.push_back(MustOpen(uri_));
  std::atomic<int> granted{0};
  std::vector<std::thread> claimants;
  for (int i = 0; i < 16; ++i) {
    claimants.emplace_back([&, i] {
      const StoreResult<bool> claimed =
          stores[static_cast<std::size_t>(i % 4)]->ClaimSolve("s", std::chrono::seconds(30));
      if (claimed.ok() && *claimed) ++granted;
    });
  }
  for (std::thread& c : claimants) c.join();
  EXPECT_EQ(granted, 1);
}

// Large batches are stored by one statement; a bad pair in one is still named by its position.
TEST_F(PostgresStoreTest, LargeBatchesAreStoredWholeAndABadPairInOneIsNamed) {
  const std::unique_ptr<Store> store = MustOpen(uri_);
  const std::string id = store->CreateSession(SampleSpec())->id;
  std::vector<NewPair> batch = SampleBatch(0, 40, "big-");
  batch[5].client_id.reset();  // NULL ids among the rest
  batch[23].received_json = "[1]";
  const Status bad = store->AppendPairs(id, batch).status();
  EXPECT_TRUE(bad.IsInvalid()) << bad.ToString();
  EXPECT_NE(bad.message().find("pair 23"), std::string::npos) << bad.message();
  EXPECT_EQ(store->GetSession(id)->pair_count, 0);
  batch[23] = SamplePair(23, "big-23");
  ASSERT_OK(store->AppendPairs(id, {SamplePair(100, "first")}));
  const StoreResult<AppendOutcome> stored = store->AppendPairs(id, batch);
  ASSERT_OK(stored);
  EXPECT_EQ(stored->accepted, 40);
  EXPECT_EQ(stored->items[39].index, 40);
  const std::vector<PairRecord> pairs = store->GetPairs(id).value();
  ASSERT_EQ(pairs.size(), 41u);
  ExpectDenseIndices(pairs);
  for (int i = 0; i < 40; ++i) {
    const PairRecord& pair = pairs[static_cast<std::size_t>(i) + 1];
    EXPECT_EQ(pair.T_base_flange.matrix(),
              batch[static_cast<std::size_t>(i)].T_base_flange.matrix());
    EXPECT_EQ(pair.T_cam_target.matrix(), batch[static_cast<std::size_t>(i)].T_cam_target.matrix());
    EXPECT_EQ(pair.received_json, batch[static_cast<std::size_t>(i)].received_json);
    EXPECT_EQ(pair.client_id, batch[static_cast<std::size_t>(i)].client_id);
  }
  EXPECT_EQ(store->AppendPairs(id, batch)->duplicates, 39);  // resent: all but the one without id
}

TEST_F(PostgresStoreTest, BackupIsRefusedWithAPointerToPgDump) {
  const std::unique_ptr<Store> store = MustOpen(uri_);
  const Status status = store->BackupTo("/tmp/never-written.db");
  EXPECT_TRUE(status.IsInvalid());
  EXPECT_NE(status.message().find("pg_dump"), std::string::npos) << status.message();
}

TEST_F(PostgresStoreTest, ReadOnlyStoresRefuseWrites) {
  ASSERT_NE(MustOpen(uri_), nullptr);  // migrated
  StoreOptions options;
  options.read_only = true;
  const std::unique_ptr<Store> store = MustOpen(uri_, options);
  ASSERT_NE(store, nullptr);
  EXPECT_TRUE(store->CreateSession(SampleSpec()).status().IsReadOnly());
  ASSERT_OK(store->ListSessions(10, ""));
}

TEST_F(PostgresStoreTest, AnUnreachableServerIsIoOnEveryCallAndTheStoreReconnects) {
  const std::unique_ptr<Store> store = MustOpen(uri_);
  const std::string id = store->CreateSession(SampleSpec())->id;
  ASSERT_OK(store->AppendPairs(id, SampleBatch(0, 2, "p")));
  server_->Stop();
  const Status ping = store->Ping();
  EXPECT_TRUE(ping.IsIo()) << ping.ToString();
  EXPECT_NE(ping.message().find("PostgreSQL unreachable"), std::string::npos) << ping.message();
  EXPECT_TRUE(store->GetSession(id).status().IsIo());
  EXPECT_TRUE(store->AppendPairs(id, SampleBatch(2, 1, "p")).status().IsIo());
  // A store cannot open while the server is down: kIo with libpq's reason.
  const Status open = OpenStore(uri_).status();
  EXPECT_TRUE(open.IsIo()) << open.ToString();
  ASSERT_TRUE(server_->Restart());
  // Back: the next calls (after the reconnect backoff, 5 s at most) succeed on new connections.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
  while (!store->Ping().ok() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_OK(store->Ping());
  const StoreResult<AppendOutcome> after = store->AppendPairs(id, SampleBatch(0, 3, "p"));
  ASSERT_OK(after);
  EXPECT_EQ(after->duplicates, 2);  // acknowledged before the outage, kept
  EXPECT_EQ(store->GetPairs(id)->size(), 3u);
}

}  // namespace
}  // namespace handeye::storage::testing
