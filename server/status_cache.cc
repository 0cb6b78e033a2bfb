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
    const Entry* entry = entries_.Find(session.id);
    if (entry != nullptr && entry->revision == session.revision) return entry->status;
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
    const Entry* kept = entries_.Find(session.id);
    // A slower computation of an older revision does not replace a newer one.
    if (kept == nullptr || session.revision >= kept->revision) {
      entries_.Put(session.id, {session.revision, *status});
    }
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
  const std::lock_guard lock(mutex_);
  entries_.Erase(session_id);
}

std::size_t SessionStatusCache::size() {
  const std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace handeye::server
