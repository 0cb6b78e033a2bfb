#include "server/solve_scheduler.h"

#include <malloc.h>
#include <spdlog/spdlog.h>

#include <algorithm>

namespace handeye::server {

SolveScheduler::SolveScheduler(int workers, Clock::duration settle, Clock::duration max_delay,
                               SolveFn solve)
    : settle_(settle), max_delay_(std::max(max_delay, settle)), solve_(std::move(solve)) {
  for (int k = 0; k < workers; ++k) workers_.emplace_back([this] { WorkerLoop(); });
}

SolveScheduler::~SolveScheduler() { Stop(); }

SolveScheduler::Clock::time_point SolveScheduler::Due(const Request& request) const {
  return std::min(request.last + settle_, request.first + max_delay_);
}

void SolveScheduler::Schedule(const std::string& session_id) {
  const Clock::time_point now = Clock::now();
  std::lock_guard lock(mutex_);
  if (stopping_) return;
  std::map<std::string, Request>& target = running_.count(session_id) ? again_ : waiting_;
  auto [it, inserted] = target.try_emplace(session_id, Request{now, now});
  if (!inserted) it->second.last = now;
  wake_.notify_all();
}

void SolveScheduler::WaitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return waiting_.empty() && running_.empty(); });
}

void SolveScheduler::Stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    // Waiting solves are dropped, not run: a stop must not wait for a queue of them (1,200 ready
    // sessions took 20 s). Their sessions are not solved on all their pairs, so the catch-up
    // at the next start finds them (DaemonContext::StartCatchUpAfterRestart).
    waiting_.clear();
    again_.clear();
    if (running_.empty()) idle_.notify_all();
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
  workers_.clear();
}

void SolveScheduler::WorkerLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    if (waiting_.empty()) {
      if (stopping_) return;  // and nothing waits: running solves belong to other workers
      wake_.wait(lock);
      continue;
    }
    auto next = std::min_element(
        waiting_.begin(), waiting_.end(),
        [this](const auto& a, const auto& b) { return Due(a.second) < Due(b.second); });
    const Clock::time_point due = Due(next->second);
    if (!stopping_ && Clock::now() < due) {
      wake_.wait_until(lock, due);
      continue;
    }
    const std::string id = next->first;
    waiting_.erase(next);
    running_.insert(id);
    lock.unlock();
    RunGuarded(id);
    lock.lock();
    running_.erase(id);
    if (auto again = again_.find(id); again != again_.end()) {
      waiting_.insert(*again);
      again_.erase(again);
      wake_.notify_all();
    }
    if (waiting_.empty() && running_.empty()) {
      idle_.notify_all();
      lock.unlock();
      ReleaseFreedMemory();
      lock.lock();
    }
  }
}

// A solve that throws is a defect, but one session's: on a worker thread it would end the whole
// daemon (std::terminate). It is logged, and the worker goes on with the other sessions.
void SolveScheduler::RunGuarded(const std::string& session_id) {
  try {
    solve_(session_id);
  } catch (const std::exception& e) {
    spdlog::error("session {}: the background solve stopped: {}", session_id, e.what());
  } catch (...) {
    spdlog::error("session {}: the background solve stopped (not a std::exception)", session_id);
  }
}

void SolveScheduler::ReleaseFreedMemory() {
  // A burst of solves leaves every thread's malloc arena holding the memory it freed: the daemon
  // stayed at 465 MB after the solves of 10,000 sessions (bench/plant_bench.py), 115 MB with two
  // arenas. When the queue empties, glibc returns the free pages of all arenas to the system; at
  // most once a second, so that a steady stream of small solves does not pay for it each time.
  const Clock::time_point now = Clock::now();
  if (now - last_trim_.load() < std::chrono::seconds(1)) return;
  last_trim_.store(now);
  malloc_trim(0);
}

}  // namespace handeye::server
