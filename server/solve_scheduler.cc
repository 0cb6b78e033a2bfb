#include "server/solve_scheduler.h"

namespace handeye::server {

SolveScheduler::SolveScheduler(int workers, SolveFn solve) : solve_(std::move(solve)) {
  for (int k = 0; k < workers; ++k) workers_.emplace_back([this] { WorkerLoop(); });
}

SolveScheduler::~SolveScheduler() { Stop(); }

void SolveScheduler::Schedule(const std::string& session_id) {
  std::lock_guard lock(mutex_);
  if (stopping_) return;
  if (running_.count(session_id)) {
    again_.insert(session_id);
    return;
  }
  if (queued_.insert(session_id).second) {
    queue_.push_back(session_id);
    wake_.notify_one();
  }
}

void SolveScheduler::WaitIdle() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [this] { return queue_.empty() && running_.empty(); });
}

void SolveScheduler::Stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
  workers_.clear();
}

void SolveScheduler::WorkerLoop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and the queue is drained
    std::string id = std::move(queue_.front());
    queue_.pop_front();
    queued_.erase(id);
    running_.insert(id);
    lock.unlock();
    solve_(id);
    lock.lock();
    running_.erase(id);
    if (again_.erase(id) && !stopping_ && queued_.insert(id).second) queue_.push_back(id);
    if (queue_.empty() && running_.empty()) idle_.notify_all();
    if (!queue_.empty()) wake_.notify_one();
  }
}

}  // namespace handeye::server
