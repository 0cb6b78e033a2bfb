// The session status cache (issue 18 item 5): one computation per session revision, and bounded -
// beyond its capacity the least recently asked-for session is dropped and computed again when
// asked for, with the same answer.
#include "server/status_cache.h"

#include <gtest/gtest.h>

#include "storage_test_support.h"

namespace handeye::server {
namespace {

using storage::testing::MustOpen;
using storage::testing::SampleBatch;
using storage::testing::SampleSpec;
using storage::testing::TempDir;

TEST(SessionStatusCache, HoldsAtMostItsCapacityAndRecomputesWhatItDropped) {
  TempDir dir;
  std::unique_ptr<storage::Store> store = MustOpen(dir.File("handeye.db"));
  ASSERT_NE(store, nullptr);
  std::vector<storage::Session> sessions;
  for (int k = 0; k < 5; ++k) {
    const std::string id = store->CreateSession(SampleSpec("cache " + std::to_string(k)))->id;
    ASSERT_TRUE(store->AppendPairs(id, SampleBatch(0, 3 + k, "s" + std::to_string(k))).ok());
    sessions.push_back(*store->GetSession(id));
  }
  SessionStatusCache cache(3);
  for (const storage::Session& session : sessions) {
    ASSERT_TRUE(cache.Get(*store, session).ok());
  }
  EXPECT_EQ(cache.size(), 3u);
  // Asking for session 2 keeps it; session 0, dropped, is computed again with its own counts.
  ASSERT_TRUE(cache.Get(*store, sessions[2]).ok());
  const auto again = cache.Get(*store, sessions[0]);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->pose_count, 3);
  EXPECT_EQ(cache.size(), 3u);
  const auto kept = cache.Get(*store, sessions[2]);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->pose_count, 5);
  cache.Forget(sessions[2].id);
  EXPECT_EQ(cache.size(), 2u);
}

}  // namespace
}  // namespace handeye::server
