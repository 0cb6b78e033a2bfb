// The daemon's memory: sessions, their pose pairs and their solves, behind a narrow interface so
// that another engine (PostgreSQL, for several daemons) could stand beside the SQLite one.
//
// Contract shared by every method:
// - Thread-safe: any number of threads may call any method at once. Writes are serialised;
//   reads run concurrently with writes and see only committed data.
// - Every write is one transaction: when a write returns ok it is durable (see Durability), and
//   when it returns an error nothing of it is stored and nothing committed before is affected.
// - Failures come back as a Status with a category (storage/status.h); no exception leaves a
//   method.
// - A missing session is kNotFound.
// - Lists take `limit` in [1, kMaxPageSize] (else kInvalid) and a cursor from the previous page
//   (empty for the first page; a malformed cursor is kInvalid).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "storage/records.h"
#include "storage/status.h"

namespace handeye::storage {

inline constexpr int kMaxPageSize = 1000;

class Store {
 public:
  virtual ~Store() = default;
  Store() = default;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  // --- Sessions

  // Creates a session with a fresh id, state kCollecting, revision 1.
  virtual StoreResult<Session> CreateSession(const SessionSpec& spec) = 0;
  virtual StoreResult<Session> GetSession(const std::string& id) = 0;
  // Oldest first.
  virtual StoreResult<Page<Session>> ListSessions(int limit, const std::string& cursor) = 0;
  // Deletes the session with all its pairs and solves.
  virtual Status DeleteSession(const std::string& id) = 0;
  // Sets the state the daemon derived. With `expected_revision`, fails with kConflict unless the
  // session is still at that revision (so a stale solve cannot overwrite a newer state).
  virtual StoreResult<Session> UpdateSessionState(
      const std::string& id, SessionState state, const std::string& reason,
      std::optional<std::int64_t> expected_revision) = 0;

  // --- Pose pairs

  // Stores a batch atomically, in order, with the next dense indices. A pair whose client id the
  // session already holds, or which repeats an id earlier in the batch, with the same content (both
  // canonical poses within kSamePoseTolerance entry by entry, and the stored pair not excluded,
  // since a new pair never is) is reported as a duplicate with the existing index and not stored
  // again. With different content it is a conflict: nothing of the batch is stored and the
  // outcome's `conflict` names the first such pair (the result is still ok: nothing failed).
  // Fails the whole batch with kInvalid (the message names its position) for a pair with a
  // non-finite pose, a client id over kMaxClientIdBytes or a received_json that is not a JSON
  // object, and with kSessionFull when its new (non-duplicate) pairs would take the session past
  // StoreOptions::max_pairs_per_session. The checks and the count are made inside the write
  // transaction, so concurrent batches cannot pass the limit together.
  virtual StoreResult<AppendOutcome> AppendPairs(const std::string& session_id,
                                                 const std::vector<NewPair>& pairs) = 0;
  // In index order.
  virtual StoreResult<Page<PairRecord>> ListPairs(const std::string& session_id, int limit,
                                                  const std::string& cursor) = 0;
  // Every pair, excluded ones included, in index order.
  virtual StoreResult<std::vector<PairRecord>> GetPairs(const std::string& session_id) = 0;
  // The session and every pair in one snapshot: the input of a solve, with the revision it is at.
  virtual StoreResult<SessionPairs> GetSessionPairs(const std::string& session_id) = 0;
  // Marks a pair in or out of solves; the revision grows only when the flag changes.
  virtual StoreResult<PairRecord> SetExcluded(const std::string& session_id, std::int64_t index,
                                              bool excluded) = 0;

  // --- Stream samples (issue 16; sessions whose intake is kStream)

  // Stores a batch of one stream's samples atomically, with the next dense indices of that
  // stream. A sample at a time the stream already holds (or that an earlier sample of the batch
  // has) with the same pose is a duplicate (`items` give the existing index); with another pose a
  // conflict: nothing is stored and `conflict` names it (its `client_id` is the time, as text).
  // kInvalid for a non-finite time or pose or a received_json that is not a JSON object; kConflict
  // when the session takes pairs; kSessionFull when the stream would pass
  // StoreOptions::max_samples_per_stream. A batch with new samples counts as a change of the
  // session's pairs (stale solves).
  virtual StoreResult<AppendOutcome> AppendStreamSamples(
      const std::string& session_id, StreamKind stream,
      const std::vector<NewStreamSample>& samples) = 0;
  // In index (arrival) order.
  virtual StoreResult<Page<StreamSampleRecord>> ListStreamSamples(const std::string& session_id,
                                                                  StreamKind stream, int limit,
                                                                  const std::string& cursor) = 0;
  // The session and both streams in time order, one snapshot: the input of a stream solve.
  virtual StoreResult<SessionStreams> GetSessionStreams(const std::string& session_id) = 0;

  // --- Solves

  // Appends a solve with the next number (and the state change it carries, if any). Stale solves
  // (issue 11): the store keeps, per session, the revision at which its pairs last changed (a batch
  // with new pairs, an exclusion flag changed). A solve whose `read_revision` is older than that is
  // stored with `stale` set, checked in the transaction that stores it: its `new_state` is not
  // applied; instead a session left `solving` goes to `ready` with a reason saying its pairs
  // changed, and any other state is kept. The caller solves again.
  virtual StoreResult<SolveRecord> AddSolve(const std::string& session_id,
                                            const NewSolve& solve) = 0;
  virtual StoreResult<SolveRecord> GetSolve(const std::string& session_id, std::int64_t number) = 0;
  // Newest first, stale ones included.
  virtual StoreResult<Page<SolveRecord>> ListSolves(const std::string& session_id, int limit,
                                                    const std::string& cursor) = 0;
  // The newest solve that is not stale (the latest calibration), or std::nullopt when there is
  // none.
  virtual StoreResult<std::optional<SolveRecord>> LatestSolve(const std::string& session_id) = 0;
  // Replaces a stored solve's calibration document (the daemon's pruning of old documents: a
  // summary in place of the whole); its number, trigger, method, options and revisions stay.
  // kNotFound for an unknown session or solve.
  virtual Status ReplaceSolveDocument(const std::string& session_id, std::int64_t number,
                                      const std::string& calibration_json) = 0;

  // --- Verifications (issue 15)

  // Stores a verification with the next index; the session's revision grows (its drift state is
  // derived from the verdicts). kInvalid when a JSON text is not an object.
  virtual StoreResult<VerificationRecord> AddVerification(const std::string& session_id,
                                                          const NewVerification& verification) = 0;
  // In index order.
  virtual StoreResult<Page<VerificationRecord>> ListVerifications(const std::string& session_id,
                                                                  int limit,
                                                                  const std::string& cursor) = 0;
  // The verdicts (drifted or not) tested against solve `solve_number`, in index order, with their
  // times: what the drift state is derived from.
  virtual StoreResult<std::vector<Verdict>> VerdictsOfSolve(const std::string& session_id,
                                                            std::int64_t solve_number) = 0;
  // The ids of the sessions holding at least one verification, in creation order: the only ones
  // whose drift state can be other than "none" (the /metrics drift gauge reads no other).
  virtual StoreResult<std::vector<std::string>> SessionsWithVerifications() = 0;

  // --- Operations

  // Writes a consistent copy of the whole database to `path` while writers go on (SQLite's online
  // backup API). The copy appears at `path` atomically (written beside it, then renamed); an
  // existing file there is replaced. A `path` that is (or whose temporary `path.partial` is) the
  // database itself or one of its files (SQLite: -wal, -shm), by name, symlink or hard link, is
  // refused with kInvalid before anything is written.
  virtual Status BackupTo(const std::string& path) = 0;
  // Ok when the database answers a query (for /readyz).
  virtual Status Ping() = 0;
  // The full check of the stored bytes, kCorrupt naming the first damage: SQLite's
  // `PRAGMA quick_check` in a read transaction of its own (writers go on meanwhile; seconds per
  // GB), for a daemon that opened without StoreOptions::quick_check and checks in the background.
  // PostgreSQL checks its own pages: a ping.
  virtual Status CheckIntegrity() = 0;

  // --- Solve claims (issue 17: several daemons on one database)

  // Claims the background solve of `session_id` for `lease`: true when granted, false while
  // another claim on it is live (another daemon, or another thread of this one, is solving it).
  // A claim ends with ReleaseSolve or when its lease has passed (the claim of a killed daemon).
  // kNotFound is not checked: a claim names a session id only.
  virtual StoreResult<bool> ClaimSolve(const std::string& session_id,
                                       std::chrono::seconds lease) = 0;
  // Ends this store's claim on `session_id` (nothing when it holds none).
  virtual Status ReleaseSolve(const std::string& session_id) = 0;
  // True when other processes may write the same database at once (PostgreSQL): the daemon then
  // looks for sessions left unsolved periodically, not only at start.
  virtual bool SharedByProcesses() const = 0;
};

enum class Durability {
  kFull,    // synchronous=FULL: a commit survives a crash of the process and a power cut (default)
  kNormal,  // synchronous=NORMAL: survives a crash of the process, not of the machine or its power
};

struct StoreOptions {
  Durability durability = Durability::kFull;
  bool create_if_missing = true;  // else a missing file is kIo
  // Open without writing anything, migrations included: writes fail with kReadOnly. The schema must
  // already be the current one.
  bool read_only = false;
  int busy_timeout_ms = 5000;  // how long a connection waits for another process's lock
  // Connections serving reads concurrently with the writer: a read waits while all are busy, so
  // give at least as many as threads call the store at once (the daemon's HTTP threads).
  int reader_connections = 8;
  bool quick_check = true;  // run `PRAGMA quick_check` at open; a failure is kCorrupt
  // Group commit (writes arriving together share one transaction and one fsync): with kFull, when
  // the last group showed several writers at once, the next group waits up to this long for as
  // many writes to arrive before it commits, so that writers returning from one commit join the
  // next instead of making a small group of their own. 0 never waits.
  int group_commit_wait_us = 500;
  // Upper bound on the database size in pages (PRAGMA max_page_count); 0 keeps SQLite's. Writes
  // that would pass it fail with kFull, like a full disk.
  std::int64_t max_page_count = 0;
  // Pairs a session may hold (AppendPairs fails with kSessionFull beyond); 0: no limit.
  std::int64_t max_pairs_per_session = 0;
  // Samples one stream of a stream session may hold (kSessionFull beyond); 0: no limit.
  std::int64_t max_samples_per_stream = 0;
};

// Calls `visit` with every session, oldest first, a page of kMaxPageSize at a time, until it
// returns false. The status of the first page that could not be read, else Ok.
Status ForEachSession(Store& store, const std::function<bool(const Session&)>& visit);

// Opens (creating if allowed) the SQLite database at `path`, applies forward schema migrations,
// each in its own transaction, and checks the file's integrity. Errors: kIo (cannot open or write),
// kCorrupt (not a database; fails quick_check; a -wal beside a missing, empty or schema-less
// database, i.e. the log of a lost database, which SQLite would silently discard), kReadOnly
// (cannot be written, or needs a migration while opened read-only), kInvalid (its schema is newer
// than this program knows).
StoreResult<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path,
                                                    const StoreOptions& options = {});

}  // namespace handeye::storage
