// What every route handler shares, and the route table (all routes are registered in
// server/routes.cc, one readable list).
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "server/config.h"
#include "server/httplib_include.h"
#include "server/metrics.h"
#include "server/solve_scheduler.h"
#include "server/status_cache.h"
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
  SolveScheduler scheduler;  // after the members its workers use

  // After pairs were stored: moves a collecting session to ready when it becomes so, and schedules
  // a background solve when auto-solve is on and the session is ready.
  void OnPairsChanged(const std::string& session_id);
  // At start: a crash may have come between storing pairs and solving them (a session left
  // `solving`, pairs stored after its last solve or readiness check). Every session that is not
  // solved on all its included pairs is evaluated again, found by a thread of its own so that
  // the daemon listens at once whatever the size of the database. First logs how many sessions and
  // pairs the database holds.
  void StartCatchUpAfterRestart();

 private:
  void CatchUpAfterRestart();
  bool SolvedOnAllIncludedPairs(const storage::Session& session);
  bool HasNoPairs(const storage::Session& session);

  std::atomic<bool> stopping_{false};
  std::thread catch_up_;
  void BackgroundSolve(const std::string& session_id);
};

// Registers every route, the auth and method checks, problem+json error pages, the access log and
// the metrics hooks.
void RegisterRoutes(httplib::Server& server, DaemonContext& context);

}  // namespace handeye::server
