// The SQLite implementation of Store. Internal: callers use OpenSqliteStore (storage/store.h).
//
// Threading: one writer connection, used under `write_mutex_`; a pool of reader connections
// (query_only) serves reads, each inside a read transaction so a read sees one snapshot. In WAL
// mode readers never wait for the writer, and since this process has a single writer no SQLITE_BUSY
// arises between its own connections; another process's lock is waited for up to
// `busy_timeout_ms`. Every connection keeps its prepared statements (storage/connection.h).
//
// Group commit: a commit in synchronous=FULL costs an fsync (milliseconds), so writes arriving
// together share one. Each write joins `queue_`; when no group is being committed its caller
// becomes the leader, takes the whole queue and, under `write_mutex_`, opens one BEGIN IMMEDIATE
// transaction, runs each write inside its own SAVEPOINT (a write that fails is rolled back alone; a
// later write sees the earlier ones, so duplicate client ids are found across the group), commits
// once and hands every write its result; the others wait on `committed_`, not on the write mutex,
// and one of those queued meanwhile leads the next group. In synchronous=FULL a leader first waits
// a moment (StoreOptions::group_commit_wait_us) for as many writers as the last group showed, so
// that those returning from the last commit join this group rather than the one after. No write
// returns before the COMMIT that holds it has returned; if the transaction fails, every write of
// the group whose own part had succeeded fails with that error and nothing of the group is stored.
// Should SQLite roll the whole transaction back by itself after one write's error (SQLITE_FULL,
// SQLITE_IOERR), that write fails and the group's other writes are run again in a fresh
// transaction.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "storage/store.h"

namespace SQLite {
class Database;
}

namespace handeye::storage {

class Connection;

// A fixed set of connections handed out one thread at a time.
class ConnectionPool {
 public:
  // A connection on loan; returned to the pool when the lease ends.
  class Lease {
   public:
    Lease(ConnectionPool* pool, std::unique_ptr<Connection> connection);
    Lease(Lease&&) = default;
    ~Lease();
    Connection& connection() { return *connection_; }

   private:
    ConnectionPool* pool_;
    std::unique_ptr<Connection> connection_;
  };

  ConnectionPool();
  ~ConnectionPool();
  void Add(std::unique_ptr<Connection> connection);
  Lease Acquire();  // waits while every connection is on loan

 private:
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<std::unique_ptr<Connection>> idle_;
};

class SqliteStore final : public Store {
 public:
  SqliteStore(std::string path, StoreOptions options);
  ~SqliteStore() override;

  // Opens the connections, migrates and checks the file. Called once, before any other method.
  Status Open();

  StoreResult<Session> CreateSession(const SessionSpec& spec) override;
  StoreResult<Session> GetSession(const std::string& id) override;
  StoreResult<Page<Session>> ListSessions(int limit, const std::string& cursor) override;
  Status DeleteSession(const std::string& id) override;
  StoreResult<Session> UpdateSessionState(const std::string& id, SessionState state,
                                          const std::string& reason,
                                          std::optional<std::int64_t> expected_revision) override;

  StoreResult<AppendOutcome> AppendPairs(const std::string& session_id,
                                         const std::vector<NewPair>& pairs) override;
  StoreResult<Page<PairRecord>> ListPairs(const std::string& session_id, int limit,
                                          const std::string& cursor) override;
  StoreResult<std::vector<PairRecord>> GetPairs(const std::string& session_id) override;
  StoreResult<SessionPairs> GetSessionPairs(const std::string& session_id) override;
  StoreResult<PairRecord> SetExcluded(const std::string& session_id, std::int64_t index,
                                      bool excluded) override;

  StoreResult<AppendOutcome> AppendStreamSamples(
      const std::string& session_id, StreamKind stream,
      const std::vector<NewStreamSample>& samples) override;
  StoreResult<Page<StreamSampleRecord>> ListStreamSamples(const std::string& session_id,
                                                          StreamKind stream, int limit,
                                                          const std::string& cursor) override;
  StoreResult<SessionStreams> GetSessionStreams(const std::string& session_id) override;

  StoreResult<SolveRecord> AddSolve(const std::string& session_id, const NewSolve& solve) override;
  StoreResult<SolveRecord> GetSolve(const std::string& session_id, std::int64_t number) override;
  Status ReplaceSolveDocument(const std::string& session_id, std::int64_t number,
                              const std::string& calibration_json) override;
  StoreResult<Page<SolveRecord>> ListSolves(const std::string& session_id, int limit,
                                            const std::string& cursor) override;
  StoreResult<std::optional<SolveRecord>> LatestSolve(const std::string& session_id) override;

  StoreResult<VerificationRecord> AddVerification(const std::string& session_id,
                                                  const NewVerification& verification) override;
  StoreResult<Page<VerificationRecord>> ListVerifications(const std::string& session_id, int limit,
                                                          const std::string& cursor) override;
  StoreResult<std::vector<Verdict>> VerdictsOfSolve(const std::string& session_id,
                                                    std::int64_t solve_number) override;
  StoreResult<std::vector<std::string>> SessionsWithVerifications() override;

  Status BackupTo(const std::string& path) override;
  Status Ping() override;
  Status CheckIntegrity() override;

  // One daemon per file: claims live in this process (storage/sqlite_claims.cc).
  StoreResult<bool> ClaimSolve(const std::string& session_id, std::chrono::seconds lease) override;
  Status ReleaseSolve(const std::string& session_id) override;
  bool SharedByProcesses() const override { return false; }

  // How many writes have been committed in how many groups (transactions), for tests and metrics.
  struct GroupCommitStats {
    std::int64_t writes = 0;
    std::int64_t groups = 0;
  };
  GroupCommitStats group_commit_stats();

 private:
  // One write waiting in (or for) a group commit. `run` executes the write's body on the writer
  // connection and keeps its result in the caller's frame; it returns whether that result is ok.
  struct PendingWrite {
    std::string_view what;
    bool (*run)(void* body, Connection& writer);
    void* body;
    bool ran = false;     // in the current attempt: run already,
    bool ran_ok = false;  // with an ok result
    Status failure;       // set when the transaction failed: the write's result instead of its own
    bool done = false;    // guarded by queue_mutex_
  };

  std::unique_ptr<Connection> Connect(bool reader) const;

  // Runs body(connection) on the writer connection in a transaction shared with the writes queued
  // beside it (see Group commit above); its part is kept when it returns an ok result and rolled
  // back otherwise. Returns once that is durable. `what` names the operation in error messages.
  // Defined in sqlite_store_access.h.
  template <typename Body>
  auto Write(std::string_view what, Body&& body);
  // Runs body(connection) in one read transaction on a pooled reader connection.
  template <typename Body>
  auto Read(std::string_view what, Body&& body);

  // Queues `write` and returns when a group holding it has been committed (or has failed).
  void Commit(PendingWrite& write);
  // The leader's part: runs `group` in one transaction on the writer connection.
  void RunGroup(const std::vector<PendingWrite*>& group);

  const std::string path_;
  const StoreOptions options_;
  const std::chrono::microseconds gather_wait_;  // 0 in synchronous=NORMAL: commits are cheap
  std::mutex write_mutex_;
  std::unique_ptr<Connection> writer_;  // guarded by write_mutex_

  std::mutex queue_mutex_;
  std::condition_variable committed_;  // a group has been committed: some waiters are done
  std::vector<PendingWrite*> queue_;   // guarded by queue_mutex_: the writes of the next group
  bool committing_ = false;            // guarded by queue_mutex_: a leader is at work
  GroupCommitStats stats_;             // guarded by queue_mutex_
  // Guarded by queue_mutex_: how many writers the last group showed (its writes and those queued
  // when it ended), and whether a leader waits on `gathered_` for that many to be queued.
  std::size_t writers_seen_ = 1;
  bool leader_gathering_ = false;
  std::condition_variable gathered_;

  ConnectionPool readers_;

  std::mutex claims_mutex_;
  std::set<std::string> claims_;  // guarded by claims_mutex_: sessions being solved
};

}  // namespace handeye::storage
