// The files of a database at open (issue 11 item 3): a -wal beside a missing, empty (0-byte) or
// schema-less database is the log of a lost database. SQLite would discard it and start afresh;
// the store refuses to open, naming both files, and creates nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "storage_test_support.h"

namespace handeye::storage::testing {
namespace {

namespace fs = std::filesystem;

// A database with 20 stored pairs whose files are copied while the store still has it open (as
// after a crash): `dir/name` and `dir/name-wal`. Returns the session id.
std::string CrashCopy(const TempDir& dir, const std::string& name) {
  std::unique_ptr<Store> store = MustOpen(dir.File("live.db"));
  std::string id = store->CreateSession(SampleSpec()).value().id;
  EXPECT_TRUE(store->AppendPairs(id, SampleBatch(0, 20, "p")).ok());
  fs::copy_file(dir.File("live.db"), dir.File(name));
  fs::copy_file(dir.File("live.db-wal"), dir.File(name + "-wal"));
  return id;
}

void ExpectRefusedNamingBoth(const std::string& db) {
  const Status status = OpenSqliteStore(db).status();
  EXPECT_TRUE(status.IsCorrupt()) << status.ToString();
  EXPECT_NE(status.message().find(db + "-wal"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find(db + " "), std::string::npos) << status.message();
}

TEST(DatabaseFiles, ACrashCopyWithItsWalOpensWithEveryPair) {
  TempDir dir;
  const std::string id = CrashCopy(dir, "copy.db");
  std::unique_ptr<Store> store = MustOpen(dir.File("copy.db"));
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->GetPairs(id)->size(), 20u);
}

TEST(DatabaseFiles, AWalBesideAMissingDatabaseIsRefused) {
  TempDir dir;
  CrashCopy(dir, "copy.db");
  fs::remove(dir.File("copy.db"));
  ExpectRefusedNamingBoth(dir.File("copy.db"));
  EXPECT_FALSE(fs::exists(dir.File("copy.db")));  // not created either
  EXPECT_GT(fs::file_size(dir.File("copy.db-wal")), 0u);
}

TEST(DatabaseFiles, AWalBesideAnEmptyDatabaseIsRefused) {
  TempDir dir;
  CrashCopy(dir, "copy.db");
  fs::resize_file(dir.File("copy.db"), 0);
  const std::uintmax_t wal_size = fs::file_size(dir.File("copy.db-wal"));
  ExpectRefusedNamingBoth(dir.File("copy.db"));
  EXPECT_EQ(fs::file_size(dir.File("copy.db-wal")), wal_size);  // the log is left alone
}

// The log's header damaged: SQLite ignores the whole log, and the main file (never checkpointed)
// has no schema.
TEST(DatabaseFiles, AWalBesideASchemaLessDatabaseIsRefused) {
  TempDir dir;
  CrashCopy(dir, "copy.db");
  {
    std::fstream wal(dir.File("copy.db-wal"), std::ios::in | std::ios::out | std::ios::binary);
    wal.seekp(0);
    wal << "XXXX";  // the magic number
  }
  ExpectRefusedNamingBoth(dir.File("copy.db"));
}

// A database closed cleanly has no -wal; a fresh one neither: both open.
TEST(DatabaseFiles, NoWalIsFine) {
  TempDir dir;
  { MustOpen(dir.File("a.db")); }
  EXPECT_FALSE(fs::exists(dir.File("a.db-wal")));
  EXPECT_NE(MustOpen(dir.File("a.db")), nullptr);
}

}  // namespace
}  // namespace handeye::storage::testing
