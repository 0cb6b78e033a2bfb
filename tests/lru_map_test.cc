// The bounded map under the daemon's caches (server/lru_map.h): what it keeps, in what order it
// drops, and that its cost accounting stays exact through replacements and erasures.
#include "server/lru_map.h"

#include <gtest/gtest.h>

#include <string>

namespace handeye::server {
namespace {

TEST(LruMap, DropsTheLeastRecentlyUsedBeyondACountBudget) {
  LruMap<int> map(3);
  map.Put("a", 1);
  map.Put("b", 2);
  map.Put("c", 3);
  ASSERT_NE(map.Find("a"), nullptr);  // a is now the most recently used: b goes first
  map.Put("d", 4);
  EXPECT_EQ(map.size(), 3u);
  EXPECT_EQ(map.Find("b"), nullptr);
  EXPECT_EQ(*map.Find("a"), 1);
  EXPECT_EQ(*map.Find("c"), 3);
  EXPECT_EQ(*map.Find("d"), 4);
}

TEST(LruMap, ReplacingAValueKeepsOneEntryAndRenewsIt) {
  LruMap<int> map(2);
  map.Put("a", 1);
  map.Put("b", 2);
  map.Put("a", 10);  // renewed: b is the oldest now
  map.Put("c", 3);
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(*map.Find("a"), 10);
  EXPECT_EQ(map.Find("b"), nullptr);
}

TEST(LruMap, ACostBudgetCountsEachEntrysCostExactly) {
  LruMap<std::string> map(10);
  map.Put("a", "aaaa", 4);
  map.Put("b", "bbbb", 4);
  EXPECT_EQ(map.cost(), 8u);
  map.Put("a", "aa", 2);  // replaced: its old cost leaves
  EXPECT_EQ(map.cost(), 6u);
  map.Put("c", "cccccc", 6);  // 12 > 10: the oldest (b) goes
  EXPECT_EQ(map.cost(), 8u);
  EXPECT_EQ(map.Find("b"), nullptr);
  map.Put("huge", "x", 11);  // over the budget alone: not kept, and the rest stays
  EXPECT_EQ(map.Find("huge"), nullptr);
  EXPECT_EQ(map.cost(), 8u);
  map.Put("a", "x", 11);  // the key's old value goes too
  EXPECT_EQ(map.Find("a"), nullptr);
  EXPECT_EQ(map.cost(), 6u);
  map.Erase("c");
  map.Erase("no such key");
  EXPECT_EQ(map.cost(), 0u);
  EXPECT_EQ(map.size(), 0u);
}

TEST(LruMap, ErasePrefixDropsExactlyTheKeysThatStartWithIt) {
  LruMap<int> map(10);
  for (const char* key : {"s1/a", "s1/b", "s10/a", "s2/a"}) map.Put(key, 1);
  map.ErasePrefix("s1/");
  EXPECT_EQ(map.Find("s1/a"), nullptr);
  EXPECT_EQ(map.Find("s1/b"), nullptr);
  EXPECT_NE(map.Find("s10/a"), nullptr);
  EXPECT_NE(map.Find("s2/a"), nullptr);
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(map.cost(), 2u);
}

TEST(LruMap, ABudgetOfZeroKeepsNothing) {
  LruMap<int> map(0);
  map.Put("a", 1);
  EXPECT_EQ(map.size(), 0u);
  EXPECT_EQ(map.Find("a"), nullptr);
}

}  // namespace
}  // namespace handeye::server
