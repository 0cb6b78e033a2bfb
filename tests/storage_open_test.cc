// Opening a database: forward migrations from an older schema, the distinct errors for a corrupt,
// unopenable, read-only or full database, online backup, and many threads writing and reading at
// once.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <atomic>
#include <fstream>
#include <thread>

#include "storage/schema.h"
#include "storage_test_support.h"

namespace handeye::storage::testing {
namespace {

// Runs SQL on a raw sqlite3 connection, outside the store.
void RawExec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
}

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
  RawExec(path, std::string(MigrationSql(1)) + R"sql(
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
  EXPECT_EQ(session->spec.length_unit, "mm");
  EXPECT_EQ(session->spec.solver.options_json, "{}");
  ASSERT_OK(store->AppendPairs("oldsession000001", SampleBatch(0, 2, "p")));
  store.reset();
  EXPECT_EQ(RawUserVersion(path), kSchemaVersion);
  // Opening again migrates nothing and loses nothing.
  store = MustOpen(path);
  EXPECT_EQ(store->GetSession("oldsession000001")->pair_count, 2);
}

TEST(Migrations, ANewerSchemaIsRefused) {
  TempDir dir;
  const std::string path = dir.File("future.db");
  RawExec(path, "PRAGMA user_version = 99;");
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

TEST(OpenErrors, ADamagedPageIsFoundByQuickCheck) {
  TempDir dir;
  const std::string path = dir.File("damaged.db");
  {
    std::unique_ptr<Store> store = MustOpen(path);
    for (int i = 0; i < 5; ++i) {
      const std::string id = store->CreateSession(SampleSpec()).value().id;
      ASSERT_OK(store->AppendPairs(id, SampleBatch(0, 100, "")));
    }
  }  // closing checkpoints the WAL into the main file
  {
    std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(3 * 4096 + 16);  // inside a b-tree page, past page 1's header
    file << std::string(2000, '\xA5');
  }
  const Status status = OpenSqliteStore(path).status();
  EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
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

}  // namespace
}  // namespace handeye::storage::testing
