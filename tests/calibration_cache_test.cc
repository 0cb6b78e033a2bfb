// The rendered-calibration cache (server/calibration_cache.h, issue 18): a session's bodies are
// neither served nor kept while a Change of it lives (a solve being stored, a deletion) and are
// dropped by it, a render that started before a Change is not kept, a body can be asked for at the
// revision it was rendered at only (a store other processes write), a Change drops exactly one
// session's bodies, and the bytes held stay within the bound.
#include "server/calibration_cache.h"

#include <gtest/gtest.h>

namespace handeye::server {
namespace {

using Body = CalibrationBodyCache::Body;
using Change = CalibrationBodyCache::Change;

Body JsonBody(std::string text) { return {std::move(text), "application/json", "\"1\""}; }

std::size_t SizeOf(const Body& body) {
  return body.text.size() + body.content_type.size() + body.etag.size();
}

TEST(CalibrationBodyCache, ABodyIsServedUntilAChangeOfItsSession) {
  CalibrationBodyCache cache;
  cache.Keep("s1", "json", cache.Start(), 7, {"solve 1", "application/json", "\"7\""});
  ASSERT_TRUE(cache.Find("s1", "json").has_value());
  EXPECT_EQ(cache.Find("s1", "json")->text, "solve 1");
  EXPECT_EQ(cache.Find("s1", "json")->content_type, "application/json");
  EXPECT_EQ(cache.Find("s1", "json")->etag, "\"7\"");
  EXPECT_FALSE(cache.Find("s1", "motions/json").has_value());  // another view
  { const Change solve_stored(cache, "s1"); }
  EXPECT_FALSE(cache.Find("s1", "json").has_value());
}

// While a solve is being stored nothing of the session is served or kept: a reader that saw the
// solve stored (the session's latest_solve) must not get the body from before it.
TEST(CalibrationBodyCache, NothingIsServedOrKeptDuringAChange) {
  CalibrationBodyCache cache;
  cache.Keep("s1", "json", cache.Start(), 7, JsonBody("solve 1"));
  cache.Keep("s2", "json", cache.Start(), 3, JsonBody("other"));
  {
    const Change solving(cache, "s1");
    EXPECT_FALSE(cache.Find("s1", "json").has_value());
    cache.Keep("s1", "json", cache.Start(), 8, JsonBody("read meanwhile"));
    EXPECT_FALSE(cache.Find("s1", "json").has_value());
    EXPECT_EQ(cache.Find("s2", "json")->text, "other");
  }
  EXPECT_FALSE(cache.Find("s1", "json").has_value());
  cache.Keep("s1", "json", cache.Start(), 9, JsonBody("solve 2"));
  EXPECT_EQ(cache.Find("s1", "json")->text, "solve 2");
}

// A GET read the store, then a solve was stored, then the GET's render finished: that body may be
// of the solve before, and is not kept.
TEST(CalibrationBodyCache, ARenderStartedBeforeAChangeIsNotKept) {
  CalibrationBodyCache cache;
  const CalibrationBodyCache::Ticket before = cache.Start();
  { const Change solve_stored(cache, "s1"); }
  cache.Keep("s1", "json", before, 7, JsonBody("solve 1"));
  EXPECT_FALSE(cache.Find("s1", "json").has_value());
  cache.Keep("s1", "json", cache.Start(), 8, JsonBody("solve 2"));
  EXPECT_EQ(cache.Find("s1", "json")->text, "solve 2");
}

TEST(CalibrationBodyCache, AskedAtARevisionItServesOnlyABodyRenderedAtIt) {
  CalibrationBodyCache cache;
  cache.Keep("s1", "json", cache.Start(), 9, JsonBody("new"));
  EXPECT_EQ(cache.Find("s1", "json", 9)->text, "new");
  EXPECT_FALSE(cache.Find("s1", "json", 10).has_value());  // another daemon changed the session
  cache.Keep("s1", "json", cache.Start(), 8, JsonBody("old"));  // a late render of revision 8
  EXPECT_EQ(cache.Find("s1", "json", 9)->text, "new");
  EXPECT_FALSE(cache.Find("s1", "json", 8).has_value());
}

TEST(CalibrationBodyCache, AChangeDropsOneSessionsBodies) {
  CalibrationBodyCache cache;
  cache.Keep("abc", "json", cache.Start(), 1, JsonBody("a"));
  cache.Keep("abc", "opencv", cache.Start(), 1, {"b", "application/yaml", "\"1\""});
  cache.Keep("abcd", "json", cache.Start(), 1, JsonBody("c"));  // an id with the same beginning
  { const Change deleted(cache, "abc"); }
  EXPECT_FALSE(cache.Find("abc", "json").has_value());
  EXPECT_FALSE(cache.Find("abc", "opencv").has_value());
  EXPECT_EQ(cache.Find("abcd", "json")->text, "c");
  EXPECT_EQ(cache.bytes(), SizeOf(JsonBody("c")));
}

TEST(CalibrationBodyCache, HoldsAtMostItsBytesDroppingTheLeastRecentlyUsed) {
  const std::size_t entry = SizeOf(JsonBody(std::string(100, 'x')));
  CalibrationBodyCache cache(16 * entry);  // 16 entries; a body up to one entry is kept
  for (int k = 0; k < 16; ++k) {
    cache.Keep("s" + std::to_string(k), "json", cache.Start(), 1, JsonBody(std::string(100, 'x')));
  }
  EXPECT_EQ(cache.bytes(), 16 * entry);
  ASSERT_TRUE(cache.Find("s0", "json").has_value());  // s0 used: s1 is now the least recent
  cache.Keep("s16", "json", cache.Start(), 1, JsonBody(std::string(100, 'y')));
  EXPECT_EQ(cache.bytes(), 16 * entry);
  EXPECT_TRUE(cache.Find("s0", "json").has_value());
  EXPECT_FALSE(cache.Find("s1", "json").has_value());
  EXPECT_TRUE(cache.Find("s16", "json").has_value());
  cache.Keep("big", "json", cache.Start(), 1, JsonBody(std::string(101, 'z')));  // over 1/16
  EXPECT_FALSE(cache.Find("big", "json").has_value());
  EXPECT_EQ(cache.bytes(), 16 * entry);
}

}  // namespace
}  // namespace handeye::server
