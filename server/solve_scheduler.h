// Background solves, coalesced per session: scheduling a session that is already queued does
// nothing, and scheduling one whose solve is running queues exactly one more run after it. A burst
// of 100 poses therefore gives one or two solves, and ingestion never waits for one.
//
// Thread-safe. Stop() lets running and queued solves finish, then joins the workers.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace handeye::server {

class SolveScheduler {
 public:
  using SolveFn = std::function<void(const std::string& session_id)>;

  SolveScheduler(int workers, SolveFn solve);
  ~SolveScheduler();
  SolveScheduler(const SolveScheduler&) = delete;
  SolveScheduler& operator=(const SolveScheduler&) = delete;

  void Schedule(const std::string& session_id);
  // Blocks until no solve is queued or running (for tests and shutdown).
  void WaitIdle();
  void Stop();

 private:
  void WorkerLoop();

  SolveFn solve_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::deque<std::string> queue_;
  std::set<std::string> queued_;   // in queue_
  std::set<std::string> running_;  // being solved now
  std::set<std::string> again_;    // scheduled while running: run once more afterwards
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace handeye::server
