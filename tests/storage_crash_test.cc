// Crash safety: a child process appends batches and acknowledges each committed one through a pipe;
// the parent kills it with SIGKILL at a random moment, again and again, and after every kill
// reopens the database and checks that every acknowledged batch is there whole and no batch is
// there in part.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "storage_test_support.h"

namespace handeye::storage::testing {
namespace {

constexpr int kKills = 60;
const char* const kChild = HANDEYE_BINARY_DIR "/tests/storage_crash_child";

using BatchKey = std::pair<int, int>;  // (run, batch)

// Starts the child on `db`; returns its pid and the read end of its stdout.
std::pair<pid_t, int> StartChild(const std::string& db, const std::string& session, int run,
                                 const char* durability) {
  int fds[2];
  if (pipe(fds) != 0) return {-1, -1};
  const std::string run_text = std::to_string(run);
  const pid_t pid = fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    execl(kChild, kChild, db.c_str(), session.c_str(), run_text.c_str(), durability,
          static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  return {pid, fds[0]};
}

// Reads the child's output into `text` until it holds a whole line, EOF, or `timeout_ms` passes.
void AwaitFirstAcknowledgement(int fd, std::string* text, int timeout_ms) {
  char buffer[4096];
  while (text->find('\n') == std::string::npos) {
    pollfd ready{fd, POLLIN, 0};
    if (poll(&ready, 1, timeout_ms) <= 0) return;
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n <= 0) return;
    text->append(buffer, static_cast<std::size_t>(n));
  }
}

// Everything the child wrote before it died (`text` holds what was read already): the acknowledged
// batches and their sizes.
std::map<BatchKey, int> ReadAcknowledged(int fd, std::string text) {
  char buffer[4096];
  for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) {
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(fd);
  std::map<BatchKey, int> acknowledged;
  std::istringstream lines(text);
  int run = 0, batch = 0, size = 0;
  while (lines >> run >> batch >> size) acknowledged[{run, batch}] = size;
  return acknowledged;
}

// Groups the stored pairs by batch (from their client ids "r<r>-b<k>-<j>/<size>") and checks each
// pair's data against what the child sent.
std::map<BatchKey, std::set<int>> StoredBatches(const std::vector<PairRecord>& pairs,
                                                std::map<BatchKey, int>* sizes) {
  std::map<BatchKey, std::set<int>> batches;
  for (const PairRecord& pair : pairs) {
    int run = 0, batch = 0, j = 0, size = 0;
    EXPECT_TRUE(pair.client_id.has_value());
    EXPECT_EQ(
        std::sscanf(pair.client_id.value_or("").c_str(), "r%d-b%d-%d/%d", &run, &batch, &j, &size),
        4);
    const NewPair sent = SamplePair(batch * 100 + j);
    EXPECT_EQ(pair.received_json, sent.received_json) << *pair.client_id;
    EXPECT_EQ(pair.T_base_flange.matrix(), sent.T_base_flange.matrix()) << *pair.client_id;
    batches[{run, batch}].insert(j);
    (*sizes)[{run, batch}] = size;
  }
  return batches;
}

TEST(Crash, KilledWritersNeverLoseAnAcknowledgedBatchNorLeaveAPartialOne) {
  TempDir dir;
  const std::string db = dir.File("crash.db");
  std::string session;
  {
    std::unique_ptr<Store> store = MustOpen(db);
    ASSERT_NE(store, nullptr);
    session = store->CreateSession(SampleSpec("crash")).value().id;
  }
  const unsigned seed = std::random_device()();
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> delay_ms(0, 40);
  std::map<BatchKey, int> acknowledged;
  int acknowledged_at_kill = 0;
  for (int run = 0; run < kKills; ++run) {
    const char* durability = run % 2 ? "normal" : "full";
    const auto [pid, fd] = StartChild(db, session, run, durability);
    ASSERT_GT(pid, 0);
    // Most kills land while batches are being written; every fifth during start-up (open, WAL
    // recovery, the first batch).
    std::string text;
    if (run % 5 != 4) AwaitFirstAcknowledgement(fd, &text, 10000);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(random)));
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int wait_status = 0;
    ASSERT_EQ(waitpid(pid, &wait_status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(wait_status)) << "the child exited by itself, status " << wait_status;
    const std::map<BatchKey, int> this_run = ReadAcknowledged(fd, std::move(text));
    acknowledged.insert(this_run.begin(), this_run.end());
    acknowledged_at_kill += this_run.empty() ? 0 : 1;

    std::unique_ptr<Store> store = MustOpen(db);
    ASSERT_NE(store, nullptr) << "run " << run;
    const std::vector<PairRecord> pairs = store->GetPairs(session).value();
    ASSERT_EQ(static_cast<std::int64_t>(pairs.size()), store->GetSession(session)->pair_count);
    ExpectDenseIndices(pairs);
    std::map<BatchKey, int> sizes;
    const std::map<BatchKey, std::set<int>> stored = StoredBatches(pairs, &sizes);
    for (const auto& [key, members] : stored) {  // no partial batch
      ASSERT_EQ(static_cast<int>(members.size()), sizes[key])
          << "run " << key.first << " batch " << key.second << " is partial";
    }
    for (const auto& [key, size] : acknowledged) {  // no lost batch
      ASSERT_TRUE(stored.count(key))
          << "acknowledged run " << key.first << " batch " << key.second << " is missing";
      ASSERT_EQ(sizes.at(key), size);
    }
  }
  // The kills must have landed while batches were being written, not only during start-up.
  EXPECT_GE(acknowledged_at_kill, kKills * 3 / 4);
  RecordProperty("acknowledged_batches", static_cast<int>(acknowledged.size()));
  std::printf("%d kills, %zu acknowledged batches, all intact\n", kKills, acknowledged.size());
}

}  // namespace
}  // namespace handeye::storage::testing
