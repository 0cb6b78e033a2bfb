// What every route handler shares, and the route table (all routes are registered in
// server/routes.cc, one readable list).
#pragma once

#include "server/httplib_include.h"

#include <memory>

#include "server/config.h"
#include "server/metrics.h"
#include "server/solve_scheduler.h"
#include "server/status_cache.h"
#include "storage/store.h"

namespace handeye::server {

struct DaemonContext {
  DaemonContext(ServerConfig config, std::unique_ptr<storage::Store> store);

  ServerConfig config;
  std::unique_ptr<storage::Store> store;
  Metrics metrics;
  SessionStatusCache status_cache;
  SolveScheduler scheduler;  // last: its workers use the members above

  // After pairs were stored: moves a collecting session to ready when it becomes so, and schedules
  // a background solve when auto-solve is on and the session is ready.
  void OnPairsChanged(const std::string& session_id);
  // At start: sessions left in `solving` by a crash are solved again.
  void ResumeInterruptedSolves();

 private:
  void BackgroundSolve(const std::string& session_id);
};

// Registers every route, the auth and method checks, problem+json error pages, the access log and
// the metrics hooks.
void RegisterRoutes(httplib::Server& server, DaemonContext& context);

}  // namespace handeye::server
