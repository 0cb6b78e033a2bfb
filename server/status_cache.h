// The live status of sessions (counts, readiness, latest solve), computed once per session
// revision: polling an unchanged session costs one small read, never a re-diagnosis, and pollers
// asking for a revision being computed wait for that computation instead of repeating it.
#pragma once

#include <condition_variable>
#include <map>
#include <mutex>
#include <string>

#include "server/session_json.h"
#include "storage/store.h"

namespace handeye::server {

class SessionStatusCache {
 public:
  // The status of `session` at its revision, computing it from the store on a miss.
  storage::StoreResult<SessionStatus> Get(storage::Store& store, const storage::Session& session);
  void Forget(const std::string& session_id);

 private:
  struct Entry {
    std::int64_t revision = 0;
    SessionStatus status;
  };
  storage::StoreResult<SessionStatus> Compute(storage::Store& store,
                                              const storage::Session& session);

  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::map<std::string, std::int64_t> computing_;  // session id -> the revision being computed
  std::condition_variable computed_;
};

}  // namespace handeye::server
