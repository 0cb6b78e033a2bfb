// SqliteStore: opening, configuration, the connection pool, sessions, backup and health.
#include "storage/sqlite_store.h"

#include <SQLiteCpp/Backup.h>
#include <SQLiteCpp/Statement.h>
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "storage/connection.h"
#include "storage/content_compare.h"
#include "storage/database_files.h"
#include "storage/rows.h"
#include "storage/schema.h"
#include "storage/sqlite_store_access.h"

namespace handeye::storage {
namespace {

Status NoSession(const std::string& id) { return Status::NotFound("no session '" + id + "'"); }

}  // namespace

// --- ConnectionPool ------------------------------------------------------------------------------

ConnectionPool::ConnectionPool() = default;
ConnectionPool::~ConnectionPool() = default;

ConnectionPool::Lease::Lease(ConnectionPool* pool, std::unique_ptr<Connection> connection)
    : pool_(pool), connection_(std::move(connection)) {}

ConnectionPool::Lease::~Lease() {
  if (connection_ != nullptr) pool_->Add(std::move(connection_));
}

void ConnectionPool::Add(std::unique_ptr<Connection> connection) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    idle_.push_back(std::move(connection));
  }
  available_.notify_one();
}

ConnectionPool::Lease ConnectionPool::Acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  available_.wait(lock, [this] { return !idle_.empty(); });
  std::unique_ptr<Connection> connection = std::move(idle_.back());
  idle_.pop_back();
  return Lease(this, std::move(connection));
}

// --- Opening -------------------------------------------------------------------------------------

SqliteStore::SqliteStore(std::string path, StoreOptions options)
    : path_(std::move(path)),
      options_(options),
      gather_wait_(options_.durability == Durability::kFull
                       ? std::max(0, options_.group_commit_wait_us)
                       : 0) {}

SqliteStore::~SqliteStore() = default;

std::unique_ptr<Connection> SqliteStore::Connect(bool reader) const {
  int flags = SQLite::OPEN_NOMUTEX;  // each connection is used by one thread at a time
  if (options_.read_only) {
    flags |= SQLite::OPEN_READONLY;
  } else {
    flags |= SQLite::OPEN_READWRITE;
    if (options_.create_if_missing && !reader) flags |= SQLite::OPEN_CREATE;
  }
  auto db = std::make_unique<SQLite::Database>(path_, flags, options_.busy_timeout_ms);
  db->exec("PRAGMA foreign_keys = ON");
  db->exec(options_.durability == Durability::kFull ? "PRAGMA synchronous = FULL"
                                                    : "PRAGMA synchronous = NORMAL");
  if (reader) db->exec("PRAGMA query_only = ON");
  return std::make_unique<Connection>(std::move(db));
}

Status SqliteStore::Open() {
  // Before SQLite sees the files: it would discard a -wal beside a missing or empty database.
  if (Status files = CheckWalBesideDatabase(path_); !files.ok()) return files;
  const bool had_wal = HasWal(path_);
  return Guarded("open " + path_, [&]() -> Status {
    writer_ = Connect(/*reader=*/false);
    SQLite::Database& db = writer_->db();
    // The first read of the file: a file that is not a database fails here with SQLITE_NOTADB.
    if (options_.quick_check) {
      const std::string check = db.execAndGet("PRAGMA quick_check(1)").getString();
      if (check != "ok") return Status::Corrupt(path_ + ": quick_check: " + check);
    } else {
      SchemaVersion(db);
    }
    // A log that belonged to a database with a schema, beside one without (its header or the
    // frames holding the schema damaged): starting would create an empty database over it.
    if (had_wal && SchemaVersion(db) == 0 &&
        db.execAndGet("SELECT count(*) FROM sqlite_master").getInt64() == 0) {
      return Status::Corrupt(path_ + " has no schema but " + path_ +
                             "-wal is beside it: the log is damaged or belongs to another "
                             "database; restore " +
                             path_ + " from a backup");
    }
    if (options_.read_only) {
      if (SchemaVersion(db) != kSchemaVersion) {
        return Status::ReadOnly(path_ + ": opened read-only but its schema needs a migration");
      }
    } else {
      if (sqlite3_db_readonly(db.getHandle(), "main") == 1) {
        return Status::ReadOnly(path_ + ": the database file cannot be written");
      }
      const std::string mode = db.execAndGet("PRAGMA journal_mode = WAL").getString();
      if (mode != "wal")
        return Status::Io(path_ + ": cannot use WAL mode (journal mode " + mode + ")");
      if (Status migrated = Migrate(db); !migrated.ok()) return migrated;
      if (options_.max_page_count > 0) {
        db.execAndGet("PRAGMA max_page_count = " + std::to_string(options_.max_page_count));
      }
    }
    for (int i = 0; i < std::max(1, options_.reader_connections); ++i) {
      readers_.Add(Connect(/*reader=*/true));
    }
    return Status::Ok();
  });
}

StoreResult<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path,
                                                    const StoreOptions& options) {
  auto store = std::make_unique<SqliteStore>(path, options);
  if (Status opened = store->Open(); !opened.ok()) return opened;
  return std::unique_ptr<Store>(std::move(store));
}

// --- Group commit --------------------------------------------------------------------------------

void SqliteStore::Commit(PendingWrite& write) {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  queue_.push_back(&write);
  if (leader_gathering_ && queue_.size() >= writers_seen_) gathered_.notify_one();
  while (!write.done) {
    if (committing_) {
      committed_.wait(lock);
      continue;
    }
    // Lead: commit everything queued so far, this write included.
    committing_ = true;
    if (gather_wait_.count() > 0 && queue_.size() < writers_seen_) {
      leader_gathering_ = true;
      gathered_.wait_for(lock, gather_wait_, [&] { return queue_.size() >= writers_seen_; });
      leader_gathering_ = false;
    }
    std::vector<PendingWrite*> group;
    group.swap(queue_);
    lock.unlock();
    try {
      RunGroup(group);
    } catch (const std::exception& e) {  // only std::bad_alloc can come this far
      for (PendingWrite* member : group) {
        if (member->failure.ok()) member->failure = StatusFromException(e, member->what);
      }
    }
    lock.lock();
    committing_ = false;
    writers_seen_ = group.size() + queue_.size();
    stats_.writes += static_cast<std::int64_t>(group.size());
    ++stats_.groups;
    for (PendingWrite* member : group) member->done = true;  // their frames may go once unlocked
    committed_.notify_all();  // the done return; one of the rest leads the next group
  }
}

SqliteStore::GroupCommitStats SqliteStore::group_commit_stats() {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  return stats_;
}

void SqliteStore::RunGroup(const std::vector<PendingWrite*>& group) {
  static constexpr std::string_view kBegin = "BEGIN IMMEDIATE";
  static constexpr std::string_view kSavepoint = "SAVEPOINT handeye_write";
  static constexpr std::string_view kRelease = "RELEASE handeye_write";
  static constexpr std::string_view kRollbackTo = "ROLLBACK TO handeye_write";
  static constexpr std::string_view kCommit = "COMMIT";
  static constexpr std::string_view kRollback = "ROLLBACK";

  std::lock_guard<std::mutex> lock(write_mutex_);
  Connection& writer = *writer_;
  std::vector<PendingWrite*> pending = group;
  while (!pending.empty()) {
    // One attempt: a transaction over `pending`. A write alone needs no savepoint: its failure
    // rolls back the transaction.
    const bool alone = pending.size() == 1;
    for (PendingWrite* write : pending) write->ran = write->ran_ok = false;
    std::size_t lost = pending.size();  // a write whose failure took the transaction down
    try {
      writer.Exec(kBegin);
      for (std::size_t i = 0; i < pending.size(); ++i) {
        PendingWrite& write = *pending[i];
        if (!alone) writer.Exec(kSavepoint);
        write.ran_ok = write.run(write.body, writer);
        write.ran = true;
        if (writer.Autocommit()) {  // SQLite rolled the whole transaction back after an error
          if (write.ran_ok) {
            write.failure = Status::Io(std::string(write.what) + ": transaction rolled back");
          }
          lost = i;
          break;
        }
        if (alone) break;
        if (!write.ran_ok) writer.Exec(kRollbackTo);
        writer.Exec(kRelease);
      }
      if (lost == pending.size()) {
        writer.Exec(alone && !pending.front()->ran_ok ? kRollback : kCommit);
        return;  // every write has its result
      }
    } catch (const std::exception& e) {
      // BEGIN, a savepoint or COMMIT failed: nothing of the group is stored. A write that had
      // failed by itself keeps its own error; every other gets this one.
      if (!writer.Autocommit()) {
        try {
          writer.Exec(kRollback);
        } catch (...) {  // SQLite ends the transaction itself when it cannot roll back
        }
      }
      for (PendingWrite* write : pending) {
        if (!write->ran || write->ran_ok) {
          write->failure = StatusFromException(e, write->what);
        }
      }
      return;
    }
    // The transaction is gone with every write of this attempt: run the others again, without the
    // one that failed (it keeps its error), so the loop ends.
    pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(lost));
  }
}

// --- Sessions ------------------------------------------------------------------------------------

StoreResult<Session> SqliteStore::CreateSession(const SessionSpec& spec) {
  return Write("create session", [&](Connection& db) -> StoreResult<Session> {
    std::string id = NewSessionId();
    while (FindSessionSeq(db, id)) id = NewSessionId();  // 80 random bits: practically never loops
    const std::int64_t now = NowMs();
    CachedStatement insert = db.Prepare(R"sql(
        INSERT INTO sessions (id, name, configuration, length_unit, angle_unit, pairing,
          solver_method, solver_translation_norm, solver_refine, solver_options, auto_solve_enabled,
          auto_solve_min_rotation_deg, auto_solve_min_axis_angle_deg, state, created_at_ms,
          updated_at_ms, revision, intake)
        VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'collecting', ?, ?, 1, ?))sql");
    int column = 0;
    insert->bind(++column, id);
    insert->bind(++column, spec.name);
    insert->bind(++column, std::string(kConfigurationNames.Name(spec.configuration)));
    insert->bind(++column, std::string(kLengthUnitNames.Name(spec.length_unit)));
    insert->bind(++column, std::string(kAngleUnitNames.Name(spec.angle_unit)));
    insert->bind(++column, std::string(kPairingNames.Name(spec.pairing)));
    insert->bind(++column, std::string(kMethodNames.Name(spec.solver.method)));
    insert->bind(++column, std::string(kTranslationNormNames.Name(spec.solver.translation_norm)));
    insert->bind(++column, spec.solver.refine ? 1 : 0);
    insert->bind(++column, spec.solver.options_json);
    insert->bind(++column, spec.auto_solve.enabled ? 1 : 0);
    insert->bind(++column, spec.auto_solve.min_rotation_deg);
    insert->bind(++column, spec.auto_solve.min_axis_angle_deg);
    insert->bind(++column, now);
    insert->bind(++column, now);
    insert->bind(++column, std::string(IntakeName(spec.intake)));
    insert->exec();
    return *LoadSession(db, id);
  });
}

StoreResult<Session> SqliteStore::GetSession(const std::string& id) {
  return Read("get session", [&](Connection& db) -> StoreResult<Session> {
    std::optional<Session> session = LoadSession(db, id);
    if (!session) return NoSession(id);
    return std::move(*session);
  });
}

StoreResult<Page<Session>> SqliteStore::ListSessions(int limit, const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, 0);
  if (!after) return Status::Invalid("malformed cursor '" + cursor + "'");
  if (limit < 1 || limit > kMaxPageSize) return Status::Invalid("limit out of [1, 1000]");
  return Read("list sessions", [&](Connection& db) -> StoreResult<Page<Session>> {
    static const std::string kSql = std::string("SELECT ") + kSessionColumns +
                                    ", seq FROM sessions WHERE seq > ? ORDER BY seq LIMIT ?";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *after);
    query->bind(2, limit + 1);
    Page<Session> page;
    std::int64_t last_seq = 0;
    while (query->executeStep()) {
      if (static_cast<int>(page.items.size()) == limit) {
        page.next_cursor = MakeCursor(last_seq);
        break;
      }
      page.items.push_back(ReadSession(*query));
      last_seq = query->getColumn(kSessionColumnCount).getInt64();  // the seq after them
    }
    return page;
  });
}

Status SqliteStore::DeleteSession(const std::string& id) {
  return Write("delete session", [&](Connection& db) -> Status {
    CachedStatement erase =
        db.Prepare("DELETE FROM sessions WHERE id = ?");  // pairs, solves go too
    erase->bind(1, id);
    return erase->exec() == 0 ? NoSession(id) : Status::Ok();
  });
}

StoreResult<Session> SqliteStore::UpdateSessionState(
    const std::string& id, SessionState state, const std::string& reason,
    std::optional<std::int64_t> expected_revision) {
  return Write("update session state", [&](Connection& db) -> StoreResult<Session> {
    const std::optional<Session> before = LoadSession(db, id);
    if (!before) return NoSession(id);
    if (expected_revision && before->revision != *expected_revision) {
      return Status::Conflict("session '" + id + "' is at revision " +
                              std::to_string(before->revision) + ", not " +
                              std::to_string(*expected_revision));
    }
    CachedStatement update = db.Prepare(R"sql(
        UPDATE sessions SET state = ?, state_reason = ?, revision = revision + 1,
          updated_at_ms = ? WHERE id = ?)sql");
    update->bind(1, std::string(SessionStateName(state)));
    update->bind(2, reason);
    update->bind(3, NowMs());
    update->bind(4, id);
    update->exec();
    return *LoadSession(db, id);
  });
}

// --- Operations ----------------------------------------------------------------------------------

Status SqliteStore::BackupTo(const std::string& path) {
  if (Status target = CheckBackupTarget(path_, path); !target.ok()) return target;
  const std::string partial = path + ".partial";
  Status status = Guarded("backup to " + path, [&]() -> Status {
    std::filesystem::remove(partial);
    {
      SQLite::Database copy(partial, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
      ConnectionPool::Lease source = readers_.Acquire();
      SQLite::Backup backup(copy, source.connection().db());
      // One step copies every page under one read transaction: a consistent snapshot. BUSY or
      // LOCKED means another process holds a lock; wait a little and go on.
      const auto deadline =
          std::chrono::steady_clock::now() + std::chrono::milliseconds(options_.busy_timeout_ms);
      for (int rc = backup.executeStep(-1); rc != SQLITE_DONE; rc = backup.executeStep(-1)) {
        if (std::chrono::steady_clock::now() > deadline) {
          return Status::Io("backup to " + path + ": source stayed locked");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    std::filesystem::rename(partial, path);
    return Status::Ok();
  });
  if (!status.ok()) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
  }
  return status;
}

Status SqliteStore::CheckIntegrity() {
  return Read("quick_check", [&](Connection& db) -> Status {
    const std::string check = db.db().execAndGet("PRAGMA quick_check(1)").getString();
    if (check != "ok") return Status::Corrupt(path_ + ": quick_check: " + check);
    return Status::Ok();
  });
}

Status SqliteStore::Ping() {
  return Read("ping", [&](Connection& db) -> Status {
    CachedStatement query = db.Prepare("SELECT seq FROM sessions LIMIT 1");
    query->executeStep();
    return Status::Ok();
  });
}

}  // namespace handeye::storage
