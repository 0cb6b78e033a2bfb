#include "server/daemon.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "server/session_solver.h"
#include "server/solve_pruning.h"
#include "storage/open_store.h"

namespace handeye::server {

using storage::SessionState;

DaemonContext::DaemonContext(ServerConfig config_in, std::unique_ptr<storage::Store> store_in)
    : config(std::move(config_in)),
      store(std::move(store_in)),
      scheduler(SolverWorkers(config), std::chrono::milliseconds(config.solve_settle_ms),
                std::chrono::milliseconds(config.solve_max_delay_ms),
                [this](const std::string& id) { BackgroundSolve(id); }) {}

DaemonContext::~DaemonContext() {
  {
    std::lock_guard lock(stop_mutex_);
    stopping_ = true;
  }
  stop_requested_.notify_all();
  if (catch_up_.joinable()) catch_up_.join();
  if (integrity_.joinable()) integrity_.join();
}

void DaemonContext::StartIntegrityCheck() {
  integrity_ = std::thread([this] {
    const auto start = std::chrono::steady_clock::now();
    const storage::Status status = store->CheckIntegrity();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (status.ok()) {
      spdlog::info("database integrity check: ok ({:.2f} s)", seconds);
      return;
    }
    spdlog::critical(
        "database integrity check failed ({:.2f} s): {}; /readyz answers 503: stop "
        "the daemon and restore the database from a backup",
        seconds, status.ToString());
    std::lock_guard lock(integrity_mutex_);
    integrity_failure_ = status.ToString();
  });
}

std::string DaemonContext::IntegrityFailure() {
  std::lock_guard lock(integrity_mutex_);
  return integrity_failure_;
}

void DaemonContext::OnPairsChanged(const std::string& session_id) {
  auto session = store->GetSession(session_id);
  if (!session || !session->spec.auto_solve.enabled) return;
  // Readiness is evaluated on a solver worker, never on the request thread.
  scheduler.Schedule(session_id);
}

void DaemonContext::BackgroundSolve(const std::string& session_id) {
  const auto claimed =
      store->ClaimSolve(session_id, std::chrono::seconds(config.solve_claim_lease_s));
  if (!claimed) {  // the database is unreachable: the catch-up comes back to the session
    spdlog::warn("session {}: cannot claim its solve: {}", session_id, claimed.status().ToString());
    return;
  }
  if (!*claimed) {
    // Another daemon solves it. Should that solve have read the pairs before ours, it is stale
    // and that daemon solves again; looking once more a moment later covers the rest.
    spdlog::debug("session {}: solved by another daemon: looking again later", session_id);
    scheduler.Schedule(session_id);
    return;
  }
  EvaluateAndSolve(session_id);
  if (auto released = store->ReleaseSolve(session_id); !released.ok()) {
    spdlog::warn("session {}: claim not released (it expires with its lease): {}", session_id,
                 released.ToString());
  }
}

void DaemonContext::EvaluateAndSolve(const std::string& session_id) {
  auto session = store->GetSession(session_id);
  if (!session) return;  // deleted meanwhile
  auto status = status_cache.Get(*store, *session);
  if (!status) {
    spdlog::warn("session {}: cannot read pairs: {}", session_id, status.status().ToString());
    return;
  }
  if (UnchangedSinceItsAutoSolve(*session, *status)) {
    spdlog::debug("session {}: unchanged since its last auto solve: not solved again", session_id);
    return;
  }
  if (!status->diagnostics.ready) {
    // Not ready yet: say why, without bumping the revision when nothing changed. Under 3 stops
    // the session is simply collecting; from 3 on, the motions so far cannot fix X.
    // Streams that do not overlap yet are still being collected.
    const bool collecting = session->spec.intake == storage::Intake::kStream ||
                            status->pose_count - status->excluded_count < 3;
    const SessionState state = collecting ? SessionState::kCollecting : SessionState::kDegenerate;
    if (session->state != state || session->state_reason != status->diagnostics.reason) {
      store->UpdateSessionState(session_id, state, status->diagnostics.reason, session->revision);
    }
    return;
  }
  if (!session->spec.auto_solve.enabled) {
    if (session->state == SessionState::kCollecting) {
      store->UpdateSessionState(session_id, SessionState::kReady, "", session->revision);
    }
    return;
  }
  auto outcome = [&] {
    const CalibrationBodyCache::Change change(calibration_cache, session_id);
    return SolveAndRecord(*store, session_id, storage::SolveTrigger::kAuto, std::nullopt,
                          &warm_starts);
  }();
  if (!outcome) {
    spdlog::error("session {}: background solve not recorded: {}", session_id,
                  outcome.status().ToString());
    metrics.RecordSolve("auto", "error", 0.0);
    return;
  }
  metrics.RecordSolve("auto", std::string(storage::SessionStateName(outcome->state)),
                      outcome->seconds);
  PruneAfterSolve(*store, session_id, *outcome, config.keep_solve_documents);
  if (outcome->stale) {  // the pairs changed while it ran: once more, on the current ones
    spdlog::info("session {}: pairs changed during the solve: solving again", session_id);
    scheduler.Schedule(session_id);
  }
  spdlog::info("session {}: auto solve {} in {:.1f} ms", session_id,
               storage::SessionStateName(outcome->state), outcome->seconds * 1e3);
}

// A request that comes in while the session's solve runs (samples stored in the same batches
// the solve had already read, a look again after another daemon's solve) must not solve the same
// data twice. The latest auto solve read revision R, and storing it made the session R + 1:
// nothing has changed since if the session is still there, solved, and that solve is its latest.
bool DaemonContext::UnchangedSinceItsAutoSolve(const storage::Session& session,
                                               const SessionStatus& status) {
  const nlohmann::json& latest = status.latest_solve;
  if (session.state != SessionState::kSolved || !latest.is_object()) return false;
  return latest.value("number", std::int64_t{-1}) == session.solve_count &&
         latest.value("trigger", "") == storage::SolveTriggerName(storage::SolveTrigger::kAuto) &&
         latest.value("read_revision", std::int64_t{-1}) + 1 == session.revision;
}

bool DaemonContext::SolvedOnAllIncludedPairs(const storage::Session& session) {
  if (session.state != SessionState::kSolved) return false;
  auto status = status_cache.Get(*store, session);
  if (!status || !status->latest_solve.is_object()) return false;
  const std::int64_t used = status->latest_solve.value("pose_count", std::int64_t{-1});
  return used == status->pose_count - status->excluded_count;
}

bool DaemonContext::HasNoPairs(const storage::Session& session) {
  auto status = status_cache.Get(*store, session);
  return status && status->pose_count == 0;
}

void DaemonContext::StartCatchUpAfterRestart() {
  catch_up_ = std::thread([this] {
    LogDatabaseContents();
    CatchUpAfterRestart();
    if (!store->SharedByProcesses()) return;
    const auto interval = std::chrono::seconds(config.catch_up_interval_s);
    std::unique_lock lock(stop_mutex_);
    while (!stop_requested_.wait_for(lock, interval, [this] { return stopping_.load(); })) {
      lock.unlock();
      CatchUpAfterRestart(/*at_start=*/false);
      lock.lock();
    }
  });
}

// Every start says what it found (one read of the session rows, no pairs), so that an operator
// sees a database that came up short; on the catch-up's thread, not before the daemon listens.
void DaemonContext::LogDatabaseContents() {
  std::int64_t sessions = 0, pairs = 0;
  // A page that cannot be read ends the count: the log says what was found.
  storage::ForEachSession(*store, [&](const storage::Session& session) {
    ++sessions;
    pairs += session.pair_count;
    return true;
  });
  spdlog::info("start: database {} holds {} sessions and {} pose pairs",
               storage::DisplayDbName(config.db_path), sessions, pairs);
}

void DaemonContext::CatchUpAfterRestart(bool at_start) {
  int scheduled = 0;
  const storage::Status listed =
      storage::ForEachSession(*store, [&](const storage::Session& session) {
        if (stopping_) return false;
        if (session.state == SessionState::kSolving) {
          // Solving under a live claim: another daemon (or a worker here) is at it.
          const auto claimed =
              store->ClaimSolve(session.id, std::chrono::seconds(config.solve_claim_lease_s));
          if (!claimed || !*claimed) return true;
          // At the revision listed: a solve that ended since is kept (kConflict), not undone.
          if (store->UpdateSessionState(session.id, SessionState::kReady,
                                        "interrupted by a restart", session.revision)) {
            spdlog::warn("session {} was left solving by a restart: solving again", session.id);
          }
          store->ReleaseSolve(session.id);
        } else if (SolvedOnAllIncludedPairs(session) || HasNoPairs(session)) {
          return true;  // nothing to evaluate: re-evaluating would only rewrite its reason
        }
        scheduler.Schedule(session.id);
        ++scheduled;
        return true;
      });
  if (!listed.ok()) {
    spdlog::error("cannot list sessions {}: {}", at_start ? "at start" : "to catch up",
                  listed.ToString());
    return;
  }
  if (stopping_) return;  // the walk ended early, or the daemon stops anyway: no count to log
  if (scheduled > 0) {
    spdlog::log(at_start ? spdlog::level::info : spdlog::level::debug,
                "{}: {} sessions to evaluate again", at_start ? "start" : "catch-up", scheduled);
  }
}

}  // namespace handeye::server
