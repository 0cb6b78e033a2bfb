// The PostgreSQL implementation of Store, for several daemons on one database. Internal: callers
// use OpenStore or OpenPostgresStore (storage/open_store.h).
//
// Same contract as the SQLite store (storage/store.h), with these differences of means:
// - Every write is one transaction on a pooled connection (READ COMMITTED). A write to a session
//   first locks the session's row (SELECT ... FOR UPDATE), so writes to one session, from any
//   daemon, run one after another: indices stay dense and limits exact, and each sees the rows the
//   one before committed. Writes to different sessions run in parallel; there is no group commit.
// - Every read runs in one REPEATABLE READ, READ ONLY transaction: one snapshot.
// - Durability kFull is `synchronous_commit = on` (a commit returns once the server has flushed
//   its WAL), kNormal `off` (a crash of the server, not of a daemon, may lose the last commits).
// - A lost connection is replaced on a later call (storage/pg_connections.h); a write whose
//   connection was lost before its COMMIT, or that lost a serialization race, runs again (up to 3
//   times in all). Until the server answers, calls fail with kIo.
// - BackupTo is refused (kInvalid): use pg_dump. Claims live in table solve_claims.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <string_view>

#include "storage/pg_connections.h"
#include "storage/store.h"

namespace handeye::storage {

class PgStore final : public Store {
 public:
  PgStore(std::string uri, StoreOptions options);
  ~PgStore() override;

  // Connects, migrates (storage/pg_schema.h). Called once, before any other method.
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

  StoreResult<bool> ClaimSolve(const std::string& session_id, std::chrono::seconds lease) override;
  Status ReleaseSolve(const std::string& session_id) override;
  bool SharedByProcesses() const override { return true; }

  // This store's name in solve_claims: host, process and a random part.
  const std::string& daemon_id() const { return daemon_id_; }

 private:
  // Runs body(transaction) in a read-write transaction, committed when it returns an ok result
  // and rolled back otherwise; runs it again on a lost connection or a serialization failure.
  // `what` names the operation in error messages. Defined in pg_store_access.h.
  template <typename Body>
  auto Write(std::string_view what, Body&& body);
  // Runs body(transaction) in one REPEATABLE READ, READ ONLY transaction.
  template <typename Body>
  auto Read(std::string_view what, Body&& body);

  const std::string uri_;
  const StoreOptions options_;
  const std::string daemon_id_;
  PgConnectionPool pool_;
};

}  // namespace handeye::storage
