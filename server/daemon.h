// What every route handler shares, and the route table (all routes are registered in
// server/routes.cc, one readable list).
#pragma once

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "server/calibration_cache.h"
#include "server/config.h"
#include "server/httplib_include.h"
#include "server/metrics.h"
#include "server/solve_scheduler.h"
#include "server/status_cache.h"
#include "server/warm_starts.h"
#include "storage/store.h"

namespace handeye::server {

struct DaemonContext {
  DaemonContext(ServerConfig config, std::unique_ptr<storage::Store> store);
  ~DaemonContext();
  DaemonContext(const DaemonContext&) = delete;
  DaemonContext& operator=(const DaemonContext&) = delete;

  ServerConfig config;
  std::unique_ptr<storage::Store> store;
  Metrics metrics;
  SessionStatusCache status_cache;
  CalibrationBodyCache calibration_cache;  // rendered GET .../calibration bodies
  WarmStarts warm_starts;    // each session's previous solve, the start of its next one
  SolveScheduler scheduler;  // after the members its workers use

  // After pairs were stored: moves a collecting session to ready when it becomes so, and schedules
  // a background solve when auto-solve is on and the session is ready.
  void OnPairsChanged(const std::string& session_id);
  // At start: a crash may have come between storing pairs and solving them (a session left
  // `solving`, pairs stored after its last solve or readiness check). Every session that is not
  // solved on all its included pairs is evaluated again, found by a thread of its own so that
  // the daemon listens at once whatever the size of the database. First logs how many sessions and
  // pairs the database holds. On a database shared with other daemons (PostgreSQL) the look is
  // repeated every config.catch_up_interval_s, since a daemon killed elsewhere leaves sessions
  // unsolved that no restart here would find.
  void StartCatchUpAfterRestart();
  // config.integrity_check == "background": Store::CheckIntegrity on a thread of its own.
  void StartIntegrityCheck();
  // Why the database failed its integrity check; empty while it has not (running, ok or off).
  std::string IntegrityFailure();

 private:
  void CatchUpAfterRestart(bool at_start = true);
  void LogDatabaseContents();
  // Evaluates the session and solves it when ready; BackgroundSolve runs it under the session's
  // solve claim (Store::ClaimSolve), so that of several daemons one solves a session at a time.
  void EvaluateAndSolve(const std::string& session_id);
  bool UnchangedSinceItsAutoSolve(const storage::Session& session, const SessionStatus& status);
  bool SolvedOnAllIncludedPairs(const storage::Session& session);
  bool HasNoPairs(const storage::Session& session);

  std::atomic<bool> stopping_{false};
  std::mutex stop_mutex_;
  std::condition_variable stop_requested_;  // wakes the periodic catch-up at shutdown
  std::thread catch_up_;
  std::mutex integrity_mutex_;
  std::string integrity_failure_;
  std::thread integrity_;
  void BackgroundSolve(const std::string& session_id);
};

// Registers every route, the auth and method checks, problem+json error pages, the access log and
// the metrics hooks.
void RegisterRoutes(httplib::Server& server, DaemonContext& context);

}  // namespace handeye::server
