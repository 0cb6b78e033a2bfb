#include "server/daemon.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "server/session_solver.h"

namespace handeye::server {

using storage::SessionState;

DaemonContext::DaemonContext(ServerConfig config_in, std::unique_ptr<storage::Store> store_in)
    : config(std::move(config_in)),
      store(std::move(store_in)),
      scheduler(config.solver_threads, std::chrono::milliseconds(config.solve_settle_ms),
                std::chrono::milliseconds(config.solve_max_delay_ms),
                [this](const std::string& id) { BackgroundSolve(id); }) {}

DaemonContext::~DaemonContext() {
  stopping_ = true;
  if (catch_up_.joinable()) catch_up_.join();
}

void DaemonContext::OnPairsChanged(const std::string& session_id) {
  auto session = store->GetSession(session_id);
  if (!session || !session->spec.auto_solve.enabled) return;
  // Readiness is evaluated on a solver worker, never on the request thread.
  scheduler.Schedule(session_id);
}

void DaemonContext::BackgroundSolve(const std::string& session_id) {
  auto session = store->GetSession(session_id);
  if (!session) return;  // deleted meanwhile
  auto status = status_cache.Get(*store, *session);
  if (!status) {
    spdlog::warn("session {}: cannot read pairs: {}", session_id, status.status().ToString());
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
  auto outcome = SolveAndRecord(*store, session_id, storage::SolveTrigger::kAuto, std::nullopt);
  if (!outcome) {
    spdlog::error("session {}: background solve not recorded: {}", session_id,
                  outcome.status().ToString());
    metrics.RecordSolve("auto", "error", 0.0);
    return;
  }
  metrics.RecordSolve("auto", std::string(storage::SessionStateName(outcome->state)),
                      outcome->seconds);
  if (outcome->stale) {  // the pairs changed while it ran: once more, on the current ones
    spdlog::info("session {}: pairs changed during the solve: solving again", session_id);
    scheduler.Schedule(session_id);
  }
  spdlog::info("session {}: auto solve {} in {:.1f} ms", session_id,
               storage::SessionStateName(outcome->state), outcome->seconds * 1e3);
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
  // Every start says what it found (one read of the session rows, no pairs), so that an operator
  // sees a database that came up short.
  std::int64_t sessions = 0, pairs = 0;
  std::string cursor;
  for (;;) {
    auto page = store->ListSessions(storage::kMaxPageSize, cursor);
    if (!page) break;
    for (const storage::Session& session : page->items) {
      ++sessions;
      pairs += session.pair_count;
    }
    if (!page->next_cursor) break;
    cursor = *page->next_cursor;
  }
  spdlog::info("start: database {} holds {} sessions and {} pose pairs", config.db_path, sessions,
               pairs);
  catch_up_ = std::thread([this] { CatchUpAfterRestart(); });
}

void DaemonContext::CatchUpAfterRestart() {
  std::string cursor;
  int scheduled = 0;
  for (;;) {
    auto page = store->ListSessions(storage::kMaxPageSize, cursor);
    if (!page) {
      spdlog::error("cannot list sessions at start: {}", page.status().ToString());
      return;
    }
    for (const storage::Session& session : page->items) {
      if (stopping_) return;
      if (session.state == SessionState::kSolving) {
        spdlog::warn("session {} was left solving by a restart: solving again", session.id);
        store->UpdateSessionState(session.id, SessionState::kReady, "interrupted by a restart",
                                  std::nullopt);
      } else if (SolvedOnAllIncludedPairs(session) || HasNoPairs(session)) {
        continue;  // nothing to evaluate: re-evaluating would only rewrite its reason
      }
      scheduler.Schedule(session.id);
      ++scheduled;
    }
    if (!page->next_cursor) break;
    cursor = *page->next_cursor;
  }
  if (scheduled > 0) spdlog::info("start: {} sessions to evaluate again", scheduled);
}

}  // namespace handeye::server
