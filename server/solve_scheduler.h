// Background solves, coalesced per session. A scheduled session waits until its poses settle:
// it is solved `settle` after the last Schedule() call for it, but no later than `max_delay`
// after the first one, so a stop arriving alone is solved at once and a stream of stops is solved
// every `max_delay` rather than once per pose. Scheduling a session that is waiting only moves its
// time; scheduling one whose solve is running queues exactly one more run after it. A burst of
// 100 poses therefore gives one or two solves, and ingestion never waits for one.
//
// A solve that throws is logged, and its worker goes on.
//
// Thread-safe. Stop() drops what is waiting (the start-up catch-up solves it after a restart),
// lets running solves finish, then joins the workers.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace handeye::server {

class SolveScheduler {
 public:
  using SolveFn = std::function<void(const std::string& session_id)>;
  using Clock = std::chrono::steady_clock;

  SolveScheduler(int workers, Clock::duration settle, Clock::duration max_delay, SolveFn solve);
  ~SolveScheduler();
  SolveScheduler(const SolveScheduler&) = delete;
  SolveScheduler& operator=(const SolveScheduler&) = delete;

  void Schedule(const std::string& session_id);
  // Blocks until no solve is waiting or running (for tests and shutdown).
  void WaitIdle();
  void Stop();

 private:
  struct Request {
    Clock::time_point first;  // first Schedule() since the last run started
    Clock::time_point last;   // latest Schedule()
  };
  Clock::time_point Due(const Request& request) const;
  void WorkerLoop();
  void RunGuarded(const std::string& session_id);
  void ReleaseFreedMemory();

  const Clock::duration settle_;
  const Clock::duration max_delay_;
  SolveFn solve_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::map<std::string, Request> waiting_;  // scheduled, not running
  std::set<std::string> running_;           // being solved now
  std::map<std::string, Request> again_;    // scheduled while running: waits once more afterwards
  bool stopping_ = false;
  std::vector<std::thread> workers_;
  std::atomic<Clock::time_point> last_trim_{};  // of ReleaseFreedMemory
};

}  // namespace handeye::server
