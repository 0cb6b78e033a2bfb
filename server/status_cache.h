// The live status of sessions (counts, readiness, latest solve), computed once per session
// revision: polling an unchanged session costs one small read, never a re-diagnosis.
#pragma once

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
  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace handeye::server
