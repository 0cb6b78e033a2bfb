// `handeye backup DB OUT` in-process: a closed database, one a daemon holds open, a missing one,
// and an OUT that is the database itself or one of its files (refused, issue 11 item 1).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "storage_test_support.h"
#include "tools/backup_command.h"

namespace handeye::storage::testing {
namespace {

std::string FillSession(Store& store, int pairs) {
  std::string id = store.CreateSession(SampleSpec("to back up")).value().id;
  EXPECT_TRUE(store.AppendPairs(id, SampleBatch(0, pairs, "p")).ok());
  return id;
}

void ExpectCopyHolds(const std::string& copy, const std::string& id, std::size_t pairs) {
  std::unique_ptr<Store> store = MustOpen(copy);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->GetPairs(id)->size(), pairs);
}

TEST(BackupCommand, CopiesAClosedDatabaseWithoutChangingIt) {
  TempDir dir;
  std::string id;
  { id = FillSession(*MustOpen(dir.File("a.db")), 7); }
  std::ostringstream err;
  EXPECT_EQ(RunBackupCommand(dir.File("a.db"), dir.File("a.copy.db"), err), 0) << err.str();
  ExpectCopyHolds(dir.File("a.copy.db"), id, 7);
}

TEST(BackupCommand, CopiesADatabaseADaemonHoldsOpen) {
  TempDir dir;
  std::unique_ptr<Store> daemon = MustOpen(dir.File("b.db"));
  const std::string id = FillSession(*daemon, 12);
  std::ostringstream err;
  EXPECT_EQ(RunBackupCommand(dir.File("b.db"), dir.File("b.copy.db"), err), 0) << err.str();
  ExpectCopyHolds(dir.File("b.copy.db"), id, 12);
  EXPECT_TRUE(daemon->AppendPairs(id, SampleBatch(20, 1, "")).ok());  // the daemon goes on
}

TEST(BackupCommand, AMissingDatabaseIsAnErrorAndIsNotCreated) {
  TempDir dir;
  std::ostringstream err;
  EXPECT_EQ(RunBackupCommand(dir.File("absent.db"), dir.File("out.db"), err), 1);
  EXPECT_NE(err.str().find("absent.db"), std::string::npos) << err.str();
  EXPECT_FALSE(std::filesystem::exists(dir.File("absent.db")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("out.db")));
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Every spelling of the database or its -wal / -shm as OUT exits 2 with a reason and writes
// nothing: the database, its log and the daemon's data stay as they were.
TEST(BackupCommand, RefusesAnOutputThatIsTheDatabaseOrOneOfItsFiles) {
  TempDir dir;
  const std::string db = dir.File("live.db");
  std::unique_ptr<Store> daemon = MustOpen(db);  // holds -wal and -shm open, as handeyed does
  const std::string id = FillSession(*daemon, 9);
  std::filesystem::create_directories(dir.File("sub"));
  std::filesystem::create_symlink(db, dir.File("link.db"));
  std::filesystem::create_symlink(db + "-wal", dir.File("link-to-wal"));
  std::filesystem::create_hard_link(db, dir.File("hard.db"));
  const std::string relative_db =
      std::filesystem::relative(db, std::filesystem::current_path()).string();
  const std::vector<std::string> targets = {
      db,          dir.File("./live.db"), dir.File("sub/../live.db"),
      relative_db, dir.File("link.db"),   dir.File("hard.db"),
      db + "-wal", db + "-shm",           dir.File("link-to-wal"),
  };
  const std::string before = Bytes(db);
  const std::string wal_before = Bytes(db + "-wal");
  for (const std::string& out : targets) {
    std::ostringstream err;
    EXPECT_EQ(RunBackupCommand(db, out, err), 2) << out;
    EXPECT_NE(err.str().find("refusing"), std::string::npos) << out << ": " << err.str();
    EXPECT_FALSE(std::filesystem::exists(out + ".partial")) << out;
  }
  // Through a symlinked DB as well: OUT is the file the link points to.
  std::ostringstream err;
  EXPECT_EQ(RunBackupCommand(dir.File("link.db"), db, err), 2) << err.str();
  EXPECT_EQ(RunBackupCommand(dir.File("link.db"), db + "-wal", err), 2) << err.str();

  EXPECT_EQ(Bytes(db), before);
  EXPECT_EQ(Bytes(db + "-wal"), wal_before);
  EXPECT_TRUE(std::filesystem::is_symlink(dir.File("link.db")));
  EXPECT_TRUE(daemon->AppendPairs(id, SampleBatch(30, 1, "")).ok());
  EXPECT_EQ(daemon->GetPairs(id)->size(), 10u);
  daemon.reset();
  ExpectCopyHolds(db, id, 10);
}

// The store refuses as well, whoever calls it.
TEST(BackupCommand, TheStoreRefusesToBackUpOverItsOwnFiles) {
  TempDir dir;
  std::unique_ptr<Store> store = MustOpen(dir.File("s.db"));
  FillSession(*store, 3);
  EXPECT_TRUE(store->BackupTo(dir.File("s.db")).IsInvalid());
  EXPECT_TRUE(store->BackupTo(dir.File("s.db-wal")).IsInvalid());
  EXPECT_TRUE(store->BackupTo(dir.File("./s.db-shm")).IsInvalid());
  EXPECT_TRUE(store->BackupTo(dir.File("s.db.copy")).ok());  // a name beside it is fine
}

}  // namespace
}  // namespace handeye::storage::testing
