#include "server/status_cache.h"

#include "server/session_solver.h"
#include "server/solved_model.h"
#include "server/stored_repairs.h"
#include "server/stream_solver.h"
#include "server/suggestions.h"

namespace handeye::server {

storage::StoreResult<SessionStatus> SessionStatusCache::Get(storage::Store& store,
                                                            const storage::Session& session) {
  std::unique_lock lock(mutex_);
  for (;;) {
    auto it = entries_.find(session.id);
    if (it != entries_.end() && it->second.revision == session.revision) {
      Touch(it);
      return it->second.status;
    }
    auto running = computing_.find(session.id);
    if (running == computing_.end() || running->second != session.revision) break;
    computed_.wait(lock);
  }
  computing_[session.id] = session.revision;
  lock.unlock();
  auto status = Compute(store, session);
  lock.lock();
  if (auto running = computing_.find(session.id);
      running != computing_.end() && running->second == session.revision) {
    computing_.erase(running);
  }
  if (status) {
    auto [it, fresh] = entries_.try_emplace(session.id);
    if (fresh) it->second.recency = recency_.insert(recency_.begin(), session.id);
    if (session.revision >= it->second.revision) {
      it->second.revision = session.revision;
      it->second.status = *status;
    }
    Touch(it);
  }
  computed_.notify_all();
  return status;
}

storage::StoreResult<SessionStatus> SessionStatusCache::Compute(storage::Store& store,
                                                                const storage::Session& session) {
  SessionStatus status;
  if (session.spec.intake == storage::Intake::kStream) {
    auto streams = store.GetSessionStreams(session.id);
    if (!streams) return streams.status();
    status.pose_count = static_cast<std::int64_t>(streams->camera.size());
    status.diagnostics = StreamReadiness(*streams);
  } else {
    auto pairs = store.GetPairs(session.id);
    if (!pairs) return pairs.status();
    const SolverInput input = ToSolverInput(*pairs);
    status.pose_count = static_cast<std::int64_t>(pairs->size());
    status.excluded_count = input.excluded;
    status.diagnostics = Readiness(session, input);
    status.repairs = StoredPoseRepairs(*pairs, SessionUnits(session));
  }
  auto latest = store.LatestSolve(session.id);
  if (!latest) return latest.status();
  status.latest_solve = *latest ? SolveSummaryJson(**latest) : nlohmann::json(nullptr);
  if (*latest) {
    auto verdicts = store.VerdictsOfSolve(session.id, (*latest)->number);
    if (!verdicts) return verdicts.status();
    status.drift = DeriveDrift(*verdicts);
    if (GuidanceFromOptions(session.spec.solver.options_json, SessionUnits(session).length)
            .target) {
      auto model = LoadSolvedModel(store, session);
      if (!model) return model.status();
      const GuidanceProgress progress = ComputeProgress(session, *model);
      status.converged = progress.converged;
      status.solve_stops = progress.solve_stops;
      status.more_stops = progress.more_stops;
    }
  }
  return status;
}

void SessionStatusCache::Forget(const std::string& session_id) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(session_id);
  if (it == entries_.end()) return;
  recency_.erase(it->second.recency);
  entries_.erase(it);
}

std::size_t SessionStatusCache::size() {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

void SessionStatusCache::Touch(std::map<std::string, Entry>::iterator it) {
  recency_.splice(recency_.begin(), recency_, it->second.recency);
  while (entries_.size() > capacity_ && capacity_ > 0) {
    const std::string oldest = recency_.back();
    recency_.pop_back();
    entries_.erase(oldest);
  }
}

}  // namespace handeye::server
