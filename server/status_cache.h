// The live status of sessions (counts, readiness, latest solve), computed once per session
// revision: polling an unchanged session costs one small read, never a re-diagnosis, and pollers
// asking for a revision being computed wait for that computation instead of repeating it. The
// cache holds at most `capacity` sessions, dropping the least recently asked for (a pass over
// thousands of sessions would otherwise keep every status in memory for good).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>

#include "server/lru_map.h"
#include "server/session_json.h"
#include "storage/store.h"

namespace handeye::server {

class SessionStatusCache {
 public:
  // A plant of 16,384 sessions walked page by page (a dashboard listing them all) recomputes only
  // the sessions that changed since its last walk; an entry is a few KB.
  static constexpr std::size_t kDefaultCapacity = 16384;
  explicit SessionStatusCache(std::size_t capacity = kDefaultCapacity) : entries_(capacity) {}

  // The status of `session` at its revision, computing it from the store on a miss.
  storage::StoreResult<SessionStatus> Get(storage::Store& store, const storage::Session& session);
  void Forget(const std::string& session_id);
  std::size_t size();

 private:
  struct Entry {
    std::int64_t revision = 0;
    SessionStatus status;
  };
  storage::StoreResult<SessionStatus> Compute(storage::Store& store,
                                              const storage::Session& session);

  std::mutex mutex_;
  LruMap<Entry> entries_;                          // by session id
  std::map<std::string, std::int64_t> computing_;  // session id -> the revision being computed
  std::condition_variable computed_;
};

}  // namespace handeye::server
