#include "server/status_cache.h"

#include "server/session_solver.h"

namespace handeye::server {

storage::StoreResult<SessionStatus> SessionStatusCache::Get(storage::Store& store,
                                                            const storage::Session& session) {
  {
    std::lock_guard lock(mutex_);
    auto it = entries_.find(session.id);
    if (it != entries_.end() && it->second.revision == session.revision) return it->second.status;
  }
  auto pairs = store.GetPairs(session.id);
  if (!pairs) return pairs.status();
  const SolverInput input = ToSolverInput(*pairs);
  SessionStatus status;
  status.pose_count = static_cast<std::int64_t>(pairs->size());
  status.excluded_count = input.excluded;
  status.diagnostics = Readiness(session, input);
  auto latest = store.LatestSolve(session.id);
  if (!latest) return latest.status();
  status.latest_solve = *latest ? SolveSummaryJson(**latest) : nlohmann::json(nullptr);

  std::lock_guard lock(mutex_);
  Entry& entry = entries_[session.id];
  if (session.revision >= entry.revision) entry = {session.revision, status};
  return status;
}

void SessionStatusCache::Forget(const std::string& session_id) {
  std::lock_guard lock(mutex_);
  entries_.erase(session_id);
}

}  // namespace handeye::server
