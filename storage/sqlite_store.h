// The SQLite implementation of Store. Internal: callers use OpenSqliteStore (storage/store.h).
//
// Threading: one writer connection, used under `write_mutex_`, runs every write as one
// BEGIN IMMEDIATE transaction; a pool of reader connections (query_only) serves reads, each inside
// a read transaction so a read sees one snapshot. In WAL mode readers never wait for the writer,
// and since this process has a single writer no SQLITE_BUSY arises between its own connections;
// another process's lock is waited for up to `busy_timeout_ms`.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "storage/store.h"

namespace SQLite {
class Database;
}

namespace handeye::storage {

// A fixed set of connections handed out one thread at a time.
class ConnectionPool {
 public:
  // A connection on loan; returned to the pool when the lease ends.
  class Lease {
   public:
    Lease(ConnectionPool* pool, std::unique_ptr<SQLite::Database> db);
    Lease(Lease&&) = default;
    ~Lease();
    SQLite::Database& db() { return *db_; }

   private:
    ConnectionPool* pool_;
    std::unique_ptr<SQLite::Database> db_;
  };

  ConnectionPool();
  ~ConnectionPool();
  void Add(std::unique_ptr<SQLite::Database> db);
  Lease Acquire();  // waits while every connection is on loan

 private:
  std::mutex mutex_;
  std::condition_variable available_;
  std::vector<std::unique_ptr<SQLite::Database>> idle_;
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
  StoreResult<PairRecord> SetExcluded(const std::string& session_id, std::int64_t index,
                                      bool excluded) override;

  StoreResult<SolveRecord> AddSolve(const std::string& session_id, const NewSolve& solve) override;
  StoreResult<SolveRecord> GetSolve(const std::string& session_id, std::int64_t number) override;
  StoreResult<Page<SolveRecord>> ListSolves(const std::string& session_id, int limit,
                                            const std::string& cursor) override;
  StoreResult<std::optional<SolveRecord>> LatestSolve(const std::string& session_id) override;

  Status BackupTo(const std::string& path) override;
  Status Ping() override;

 private:
  std::unique_ptr<SQLite::Database> Connect(bool reader) const;

  // Runs body(db) in one write transaction on the writer connection, committing when it returns an
  // ok result; `what` names the operation in error messages. Defined in sqlite_store_access.h.
  template <typename Body>
  auto Write(std::string_view what, Body&& body);
  // Runs body(db) in one read transaction on a pooled reader connection.
  template <typename Body>
  auto Read(std::string_view what, Body&& body);

  const std::string path_;
  const StoreOptions options_;
  std::mutex write_mutex_;
  std::unique_ptr<SQLite::Database> writer_;  // guarded by write_mutex_
  ConnectionPool readers_;
};

}  // namespace handeye::storage
