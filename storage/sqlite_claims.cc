// SqliteStore: solve claims. A SQLite file has one daemon, so a claim only keeps two threads of
// that daemon off the same session; a killed daemon takes its claims with it, and the lease has
// nothing to expire.
#include "storage/sqlite_store.h"

namespace handeye::storage {

StoreResult<bool> SqliteStore::ClaimSolve(const std::string& session_id,
                                          std::chrono::seconds /*lease*/) {
  std::lock_guard<std::mutex> lock(claims_mutex_);
  return claims_.insert(session_id).second;
}

Status SqliteStore::ReleaseSolve(const std::string& session_id) {
  std::lock_guard<std::mutex> lock(claims_mutex_);
  claims_.erase(session_id);
  return Status::Ok();
}

}  // namespace handeye::storage
