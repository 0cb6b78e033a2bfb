// `handeye backup DB OUT` in-process: a closed database, one a daemon holds open, and a missing
// one.
#include <gtest/gtest.h>

#include <sstream>

#include "storage_test_support.h"
#include "tools/backup_command.h"

namespace handeye::storage::testing {
namespace {

std::string FillSession(Store& store, int pairs) {
  const std::string id = store.CreateSession(SampleSpec("to back up")).value().id;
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

}  // namespace
}  // namespace handeye::storage::testing
