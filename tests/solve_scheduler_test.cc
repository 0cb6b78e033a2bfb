// The background solve scheduler (server/solve_scheduler.h): coalescing per session, and a solve
// that throws ends neither its worker nor the daemon.
#include "server/solve_scheduler.h"

#include <gtest/gtest.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace handeye::server {
namespace {

using namespace std::chrono_literals;

class Solves {
 public:
  void Run(const std::string& id) {
    {
      std::lock_guard lock(mutex_);
      ++runs_[id];
    }
    if (id.rfind("throws", 0) == 0) throw std::runtime_error("a defect in the solve of " + id);
  }
  int Runs(const std::string& id) {
    std::lock_guard lock(mutex_);
    return runs_[id];
  }

 private:
  std::mutex mutex_;
  std::map<std::string, int> runs_;
};

TEST(SolveScheduler, ASolveThatThrowsLeavesTheWorkersSolving) {
  Solves solves;
  SolveScheduler scheduler(1, 1ms, 5ms, [&](const std::string& id) { solves.Run(id); });
  scheduler.Schedule("throws-a");
  scheduler.WaitIdle();
  EXPECT_EQ(solves.Runs("throws-a"), 1);
  // The one worker is still there: the next sessions, and the same one again, are solved.
  scheduler.Schedule("good");
  scheduler.Schedule("throws-a");
  scheduler.WaitIdle();
  EXPECT_EQ(solves.Runs("good"), 1);
  EXPECT_EQ(solves.Runs("throws-a"), 2);
}

TEST(SolveScheduler, ASessionScheduledWhileWaitingIsSolvedOnce) {
  Solves solves;
  SolveScheduler scheduler(2, 500ms, 5s, [&](const std::string& id) { solves.Run(id); });
  for (int k = 0; k < 20; ++k) scheduler.Schedule("burst");
  scheduler.WaitIdle();
  EXPECT_EQ(solves.Runs("burst"), 1);
}

}  // namespace
}  // namespace handeye::server
