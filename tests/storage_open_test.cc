// Opening a database: forward migrations from an older schema, the distinct errors for a corrupt,
// unopenable, read-only or full database, online backup, and many threads writing and reading at
// once (group commit: concurrent writes share a transaction, each still atomic on its own).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "old_database_rows.h"
#include "sqlite_pages.h"
#include "storage/schema.h"
#include "storage/sqlite_store.h"
#include "storage_test_support.h"

namespace handeye::storage::testing {
namespace {

int RawUserVersion(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* query = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA user_version", -1, &query, nullptr);
  sqlite3_step(query);
  const int version = sqlite3_column_int(query, 0);
  sqlite3_finalize(query);
  sqlite3_close(db);
  return version;
}

TEST(Migrations, FromVersion1KeepsTheDataAndAddsSolverOptions) {
  TempDir dir;
  const std::string path = dir.File("v1.db");
  RawSqliteExec(path, std::string(MigrationSql(1)) + R"sql(
      PRAGMA user_version = 1;
      INSERT INTO sessions (id, name, configuration, length_unit, angle_unit, pairing,
        solver_method, solver_translation_norm, solver_refine, auto_solve_enabled,
        auto_solve_min_rotation_deg, auto_solve_min_axis_angle_deg, state, created_at_ms,
        updated_at_ms, revision)
      VALUES ('oldsession000001', 'from v1', 'eye_in_hand', 'mm', 'deg', 'all', 'idq', 'linf', 0,
        1, 5, 10, 'collecting', 1000, 1000, 1);)sql");
  ASSERT_EQ(RawUserVersion(path), 1);

  std::unique_ptr<Store> store = MustOpen(path);
  ASSERT_NE(store, nullptr);
  const StoreResult<Session> session = store->GetSession("oldsession000001");
  ASSERT_OK(session);
  EXPECT_EQ(session->spec.name, "from v1");
  EXPECT_EQ(session->spec.length_unit, LengthUnit::kMillimetre);
  EXPECT_EQ(session->spec.solver.options_json, "{}");
  ASSERT_OK(store->AppendPairs("oldsession000001", SampleBatch(0, 2, "p")));
  store.reset();
  EXPECT_EQ(RawUserVersion(path), kSchemaVersion);
  // Opening again migrates nothing and loses nothing.
  store = MustOpen(path);
  EXPECT_EQ(store->GetSession("oldsession000001")->pair_count, 2);
}

// Version 6 rewrote the rows of version 5 (compressed texts, 96-byte poses): a version-5 database
// written by hand opens, and every pair, stream sample and verification reads back identical.
TEST(Migrations, FromVersion5EveryRowReadsBackIdentical) {
  TempDir dir;
  const std::string path = dir.File("v5.db");
  std::string sql;
  for (int v = 1; v <= 5; ++v) sql += std::string(MigrationSql(v));
  RawSqliteExec(path, sql + "PRAGMA user_version = 5;" + OldRowsSql(/*postgres=*/false));
  ASSERT_EQ(RawUserVersion(path), 5);

  std::unique_ptr<Store> store = MustOpen(path);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(RawUserVersion(path), 6);
  ExpectOldRowsReadBack(*store);
  EXPECT_EQ(RawSqliteQuery(path,
                           "SELECT DISTINCT typeof(received), length(t_base_flange), "
                           "length(t_cam_target) FROM pairs"),
            "blob|96|96\n");
  EXPECT_EQ(RawSqliteQuery(path,
                           "SELECT DISTINCT typeof(received), length(pose) FROM "
                           "stream_samples"),
            "blob|96\n");
  EXPECT_EQ(RawSqliteQuery(path, "SELECT DISTINCT typeof(received) FROM verifications"), "blob\n");
  EXPECT_TRUE(store->CheckIntegrity().ok());
}

// The checks that still hold on the stored forms: a blob, with a known form tag; poses of 96 bytes.
TEST(Migrations, TheSchemaRefusesTextOrPosesOfTheOldForm) {
  TempDir dir;
  const std::string path = dir.File("checks.db");
  {
    std::unique_ptr<Store> store = MustOpen(path);
    const std::string id = store->CreateSession(SampleSpec()).value().id;
    ASSERT_OK(store->AppendPairs(id, SampleBatch(0, 1, "")));
  }
  for (const char* update : {"UPDATE pairs SET received = '{\"robot\": 1}'",
                             "UPDATE pairs SET received = x'02000000000000'",
                             "UPDATE pairs SET t_base_flange = zeroblob(128)",
                             "UPDATE pairs SET t_cam_target = zeroblob(95)"}) {
    SCOPED_TRACE(update);
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
    EXPECT_EQ(sqlite3_exec(db, update, nullptr, nullptr, nullptr), SQLITE_CONSTRAINT);
    sqlite3_close(db);
  }
}

TEST(Migrations, ANewerSchemaIsRefused) {
  TempDir dir;
  const std::string path = dir.File("future.db");
  RawSqliteExec(path, "PRAGMA user_version = 99;");
  const Status status = OpenSqliteStore(path).status();
  EXPECT_TRUE(status.IsInvalid()) << status.ToString();
  EXPECT_NE(status.message().find("99"), std::string::npos);
}

TEST(OpenErrors, AFileThatIsNotADatabaseIsCorrupt) {
  TempDir dir;
  const std::string path = dir.File("garbage.db");
  std::ofstream(path) << std::string(8192, 'x');
  const Status status = OpenSqliteStore(path).status();
  EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
}

// A database of 5 sessions of 100 pairs whose pairs b-tree's root page (an interior page: found by
// name, the layout changes with the migrations) is then overwritten: its schema reads, the pairs
// do not.
void WriteDamagedDatabase(const std::string& path) {
  {
    std::unique_ptr<Store> store = MustOpen(path);
    for (int i = 0; i < 5; ++i) {
      const std::string id = store->CreateSession(SampleSpec()).value().id;
      ASSERT_OK(store->AppendPairs(id, SampleBatch(0, 100, "")));
    }
    EXPECT_TRUE(store->CheckIntegrity().ok());
  }  // closing checkpoints the WAL into the main file
  handeye::testing::DamageRootPage(path, "pairs");
}

TEST(OpenErrors, ADamagedPageIsFoundByQuickCheck) {
  TempDir dir;
  const std::string path = dir.File("damaged.db");
  WriteDamagedDatabase(path);
  const Status status = OpenSqliteStore(path).status();
  EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
}

// The daemon's default (issue 18): open on a read of the schema, the full check afterwards.
TEST(OpenErrors, WithoutQuickCheckADamagedPageOpensAndCheckIntegrityFindsIt) {
  TempDir dir;
  const std::string path = dir.File("damaged.db");
  WriteDamagedDatabase(path);
  StoreOptions fast;
  fast.quick_check = false;
  std::unique_ptr<Store> store = MustOpen(path, fast);
  ASSERT_NE(store, nullptr);
  const Status status = store->CheckIntegrity();
  EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
  EXPECT_NE(status.message().find("quick_check"), std::string::npos) << status.ToString();
}

TEST(OpenErrors, AMissingFileOrDirectoryIsIo) {
  TempDir dir;
  StoreOptions no_create;
  no_create.create_if_missing = false;
  EXPECT_TRUE(OpenSqliteStore(dir.File("absent.db"), no_create).status().IsIo());
  EXPECT_TRUE(OpenSqliteStore(dir.File("no/such/dir/x.db")).status().IsIo());
}

TEST(OpenErrors, AReadOnlyStoreReadsButRefusesWrites) {
  TempDir dir;
  const std::string path = dir.File("ro.db");
  std::string id;
  {
    std::unique_ptr<Store> store = MustOpen(path);
    id = store->CreateSession(SampleSpec()).value().id;
  }
  StoreOptions read_only;
  read_only.read_only = true;
  std::unique_ptr<Store> store = MustOpen(path, read_only);
  ASSERT_NE(store, nullptr);
  ASSERT_OK(store->GetSession(id));
  EXPECT_TRUE(store->AppendPairs(id, SampleBatch(0, 1, "")).status().IsReadOnly());
  EXPECT_TRUE(store->CreateSession(SampleSpec()).status().IsReadOnly());
}

TEST(OpenErrors, AFileWithoutWritePermissionIsReadOnly) {
  if (geteuid() == 0) GTEST_SKIP() << "root writes through file permissions";
  TempDir dir;
  const std::string path = dir.File("perm.db");
  MustOpen(path).reset();
  chmod(path.c_str(), 0444);
  EXPECT_TRUE(OpenSqliteStore(path).status().IsReadOnly());
}

TEST(WriteErrors, AFullDatabaseIsFullAndKeepsWhatWasCommitted) {
  TempDir dir;
  StoreOptions quota;
  quota.max_page_count = 24;  // 96 KiB of 4 KiB pages
  std::unique_ptr<Store> store = MustOpen(dir.File("full.db"), quota);
  ASSERT_NE(store, nullptr);
  const std::string id = store->CreateSession(SampleSpec()).value().id;
  ASSERT_OK(store->AppendPairs(id, SampleBatch(0, 10, "kept-")));
  Status status;
  for (int batch = 0; status.ok() && batch < 100; ++batch) {
    status = store->AppendPairs(id, SampleBatch(0, 50, "b" + std::to_string(batch) + "-")).status();
  }
  EXPECT_TRUE(status.IsFull()) << status.ToString();
  const std::vector<PairRecord> pairs = store->GetPairs(id).value();
  ExpectDenseIndices(pairs);
  EXPECT_EQ(static_cast<std::int64_t>(pairs.size()), store->GetSession(id)->pair_count);
  EXPECT_EQ(pairs.size() % 50, 10u);  // whole batches only
}

TEST(Backup, CopiesAConsistentSnapshotWhileWritersGoOn) {
  TempDir dir;
  std::unique_ptr<Store> store = MustOpen(dir.File("live.db"));
  const std::string id = store->CreateSession(SampleSpec()).value().id;
  ASSERT_OK(store->AppendPairs(id, SampleBatch(0, 20, "")));
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    while (!stop) EXPECT_TRUE(store->AppendPairs(id, SampleBatch(0, 5, "")).ok());
  });
  const std::string copy_path = dir.File("copy.db");
  for (int i = 0; i < 3; ++i) ASSERT_OK(store->BackupTo(copy_path));  // replaces the last copy
  stop = true;
  writer.join();
  std::unique_ptr<Store> copy = MustOpen(copy_path);
  ASSERT_NE(copy, nullptr);
  const std::vector<PairRecord> pairs = copy->GetPairs(id).value();
  EXPECT_GE(pairs.size(), 20u);
  EXPECT_EQ(static_cast<std::int64_t>(pairs.size()), copy->GetSession(id)->pair_count);
  ExpectDenseIndices(pairs);
  EXPECT_FALSE(std::filesystem::exists(copy_path + ".partial"));
  EXPECT_TRUE(store->BackupTo(dir.File("no/such/dir/x.db")).IsIo());
}

// Writer threads on two stores over one file (as two daemons would be), readers checking invariants
// meanwhile: every call succeeds (no "database is locked"), and the result is what was written.
TEST(Concurrency, WritersAndReadersOnManyThreads) {
  TempDir dir;
  const std::string path = dir.File("busy.db");
  std::unique_ptr<Store> stores[2] = {MustOpen(path), MustOpen(path)};
  const std::string shared = stores[0]->CreateSession(SampleSpec("shared")).value().id;
  constexpr int kWriters = 4, kBatches = 40, kBatchSize = 5;
  std::atomic<int> failures{0};
  std::atomic<bool> writing{true};
  std::vector<std::thread> threads;
  for (int w = 0; w < kWriters; ++w) {
    threads.emplace_back([&, w] {
      Store& store = *stores[w % 2];
      for (int b = 0; b < kBatches; ++b) {
        // Each writer sends every batch twice, as a controller retrying after a timeout would.
        const auto batch =
            SampleBatch(b, kBatchSize, "w" + std::to_string(w) + "b" + std::to_string(b) + "-");
        for (int copy = 0; copy < 2; ++copy) {
          if (!store.AppendPairs(shared, batch).ok()) ++failures;
        }
        if (b % 10 == 0 && !store.CreateSession(SampleSpec()).ok()) ++failures;
      }
    });
  }
  for (int r = 0; r < 4; ++r) {
    threads.emplace_back([&, r] {
      Store& store = *stores[r % 2];
      std::int64_t last_count = 0;
      while (writing) {
        const StoreResult<std::vector<PairRecord>> pairs = store.GetPairs(shared);
        const StoreResult<Session> session = store.GetSession(shared);
        if (!pairs.ok() || !session.ok() || !store.ListSessions(100, "").ok()) {
          ++failures;
          continue;
        }
        for (std::size_t i = 0; i < pairs->size(); ++i) {
          if ((*pairs)[i].index != static_cast<std::int64_t>(i)) ++failures;
        }
        if (pairs->size() % kBatchSize != 0 || session->pair_count < last_count) ++failures;
        last_count = session->pair_count;
      }
    });
  }
  for (int w = 0; w < kWriters; ++w) threads[static_cast<std::size_t>(w)].join();
  writing = false;
  for (std::size_t t = kWriters; t < threads.size(); ++t) threads[t].join();
  EXPECT_EQ(failures, 0);
  const std::vector<PairRecord> pairs = stores[1]->GetPairs(shared).value();
  EXPECT_EQ(pairs.size(), static_cast<std::size_t>(kWriters * kBatches * kBatchSize));
  ExpectDenseIndices(pairs);
  EXPECT_EQ(stores[0]->ListSessions(1000, "")->items.size(), 1u + kWriters * kBatches / 10);
  ASSERT_OK(stores[0]->Ping());
}

// Sixteen threads append single pairs at once, so their writes are committed in shared groups: some
// pairs are retries of the thread's own earlier ones, some ids every thread sends (one of them
// stores it), and one thread sends a batch whose second pair is malformed JSON, after its first
// pair was inserted. Every acknowledged pair is stored exactly once, under the index it was given,
// indices stay dense, and the bad batch is refused alone: nothing of it is stored, and the writes
// grouped with it are.
TEST(Concurrency, GroupedSinglePairAppendsStayAtomicAndExactlyOnce) {
  TempDir dir;
  std::unique_ptr<Store> store = MustOpen(dir.File("group.db"));
  ASSERT_NE(store, nullptr);
  auto* sqlite = dynamic_cast<SqliteStore*>(store.get());
  ASSERT_NE(sqlite, nullptr);
  const std::string id = store->CreateSession(SampleSpec("group")).value().id;
  constexpr int kThreads = 16, kCalls = 30, kShared = 8;
  std::mutex mutex;
  std::map<std::string, std::set<std::int64_t>> acknowledged;    // client id -> indices given
  std::map<std::string, int> stored_by;                          // id -> calls that stored it
  std::map<std::int64_t, std::pair<std::string, int>> by_index;  // index -> (id, stop) stored
  int storing_calls = 0;
  std::atomic<int> failures{0};
  std::atomic<int> rejected{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < kCalls; ++k) {
        std::string client_id = "t" + std::to_string(t) + "-" + std::to_string(k);
        int stop = 1000 * t + k;
        if (k % 6 == 5) {  // a retry of this thread's call before last
          client_id = "t" + std::to_string(t) + "-" + std::to_string(k - 2);
          stop = 1000 * t + k - 2;
        } else if (k % 4 == 3) {  // an id every thread sends, with the same data
          const int shared = (k / 4) % kShared;
          client_id = "shared-" + std::to_string(shared);
          stop = 500 + shared;
        }
        if (t == 7 && k == kCalls / 2) {
          std::vector<NewPair> bad = {SamplePair(900, "bad-0"), SamplePair(901, "bad-1")};
          bad[1].received_json = R"({"robot": )";
          const Status status = store->AppendPairs(id, bad).status();
          if (status.IsInvalid() && status.message().find("pair 1") != std::string::npos) {
            ++rejected;
          } else {
            ++failures;
          }
          NewPair nan = SamplePair(902, "bad-2");
          nan.T_cam_target.matrix()(2, 2) = std::nan("");
          if (store->AppendPairs(id, {nan}).status().IsInvalid()) ++rejected;
        }
        const StoreResult<AppendOutcome> outcome =
            store->AppendPairs(id, {SamplePair(stop, client_id)});
        if (!outcome.ok() || outcome->items.size() != 1) {
          ++failures;
          continue;
        }
        const AppendOutcome::Item item = outcome->items[0];
        std::lock_guard<std::mutex> lock(mutex);
        acknowledged[client_id].insert(item.index);
        if (!item.duplicate) {
          ++stored_by[client_id];
          ++storing_calls;
          by_index[item.index] = {client_id, stop};
        }
        if (outcome->accepted != (item.duplicate ? 0 : 1)) ++failures;
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(rejected, 2);

  const std::vector<PairRecord> pairs = store->GetPairs(id).value();
  ExpectDenseIndices(pairs);
  const Session session = store->GetSession(id).value();
  EXPECT_EQ(static_cast<std::int64_t>(pairs.size()), session.pair_count);
  EXPECT_EQ(session.revision, 1 + storing_calls);  // one revision per call that stored a pair
  // Exactly the acknowledged ids are stored, each once, where its acknowledgement said.
  EXPECT_EQ(pairs.size(), acknowledged.size());
  EXPECT_EQ(by_index.size(), pairs.size());
  for (const auto& [client_id, indices] : acknowledged) {
    EXPECT_EQ(indices.size(), 1u) << client_id << " was given several indices";
    EXPECT_EQ(stored_by[client_id], 1) << client_id;
  }
  for (const PairRecord& pair : pairs) {
    ASSERT_TRUE(pair.client_id.has_value());
    const auto [client_id, stop] = by_index.at(pair.index);
    EXPECT_EQ(*pair.client_id, client_id);
    EXPECT_EQ(acknowledged.at(client_id), std::set<std::int64_t>{pair.index});
    const NewPair sent = SamplePair(stop);
    EXPECT_EQ(pair.received_json, sent.received_json) << client_id;
    EXPECT_EQ(pair.T_base_flange.matrix(), sent.T_base_flange.matrix()) << client_id;
    EXPECT_EQ(pair.client_id->rfind("bad-", 0), std::string::npos) << "a refused pair is stored";
  }
  int shared_ids = 0;  // sent by every thread, stored by one (checked above)
  for (const auto& entry : acknowledged) shared_ids += entry.first.rfind("shared-", 0) == 0;
  EXPECT_EQ(shared_ids, 5);
  // The refused ids were not kept: they can be stored now.
  EXPECT_EQ(store->AppendPairs(id, {SamplePair(900, "bad-0")})->accepted, 1);

  const SqliteStore::GroupCommitStats stats = sqlite->group_commit_stats();
  // The NaN pair's write failed in its group; the malformed JSON was refused before it joined one
  // (texts are encoded before the write: storage/received_codec.h EncodeBatch).
  EXPECT_EQ(stats.writes, 1 + kThreads * kCalls + 1 + 1);
  EXPECT_LT(stats.groups, stats.writes) << "no two writes ever shared a transaction";
  std::printf("%lld writes in %lld groups\n", static_cast<long long>(stats.writes),
              static_cast<long long>(stats.groups));
}

// Writers on many threads fill a database with a page quota: the batches that are refused as full
// (inside a group, beside batches that fit) store nothing, every acknowledged one is there whole.
TEST(Concurrency, GroupedWritesIntoAFullDatabaseKeepEveryAcknowledgedBatchWhole) {
  TempDir dir;
  StoreOptions quota;
  quota.max_page_count = 40;
  std::unique_ptr<Store> store = MustOpen(dir.File("fullgroup.db"), quota);
  ASSERT_NE(store, nullptr);
  const std::string id = store->CreateSession(SampleSpec()).value().id;
  constexpr int kThreads = 8, kBatchSize = 7;
  std::mutex mutex;
  std::set<std::string> acknowledged;  // batch prefixes
  std::atomic<int> unexpected{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      int refused = 0;
      for (int b = 0; b < 200 && refused < 3; ++b) {
        const std::string prefix = "t" + std::to_string(t) + "b" + std::to_string(b) + "-";
        const Status status = store->AppendPairs(id, SampleBatch(b, kBatchSize, prefix)).status();
        if (status.ok()) {
          std::lock_guard<std::mutex> lock(mutex);
          acknowledged.insert(prefix);
        } else if (status.IsFull()) {
          ++refused;
        } else {
          ++unexpected;
          ADD_FAILURE() << status.ToString();
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(unexpected, 0);
  const std::vector<PairRecord> pairs = store->GetPairs(id).value();
  ExpectDenseIndices(pairs);
  EXPECT_EQ(static_cast<std::int64_t>(pairs.size()), store->GetSession(id)->pair_count);
  std::map<std::string, int> stored;  // prefix -> pairs
  for (const PairRecord& pair : pairs) {
    const std::string& client_id = pair.client_id.value();
    ++stored[client_id.substr(0, client_id.find('-') + 1)];
  }
  EXPECT_GT(stored.size(), 0u);
  for (const auto& [prefix, count] : stored) {
    EXPECT_EQ(count, kBatchSize) << prefix << " is partial";
    EXPECT_TRUE(acknowledged.count(prefix)) << prefix << " is stored but was refused";
  }
  EXPECT_EQ(stored.size(), acknowledged.size());
}

}  // namespace
}  // namespace handeye::storage::testing
