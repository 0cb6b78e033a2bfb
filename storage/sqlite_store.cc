// SqliteStore: opening, configuration, the connection pool, sessions, backup and health.
#include "storage/sqlite_store.h"

#include <SQLiteCpp/Backup.h>
#include <SQLiteCpp/Statement.h>
#include <sqlite3.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "storage/rows.h"
#include "storage/schema.h"
#include "storage/sqlite_store_access.h"

namespace handeye::storage {
namespace {

// 16 characters of lower-case RFC 4648 base32: 80 random bits, URL-safe.
std::string NewSessionId() {
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz234567";
  std::random_device random;
  std::string id(16, 'a');
  for (char& c : id) c = kAlphabet[random() % 32];
  return id;
}

std::optional<Session> LoadSession(SQLite::Database& db, const std::string& id) {
  SQLite::Statement query(db,
                          std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = ?");
  query.bind(1, id);
  if (!query.executeStep()) return std::nullopt;
  return ReadSession(query);
}

Status NoSession(const std::string& id) { return Status::NotFound("no session '" + id + "'"); }

}  // namespace

// --- ConnectionPool ------------------------------------------------------------------------------

ConnectionPool::ConnectionPool() = default;
ConnectionPool::~ConnectionPool() = default;

ConnectionPool::Lease::Lease(ConnectionPool* pool, std::unique_ptr<SQLite::Database> db)
    : pool_(pool), db_(std::move(db)) {}

ConnectionPool::Lease::~Lease() {
  if (db_ != nullptr) pool_->Add(std::move(db_));
}

void ConnectionPool::Add(std::unique_ptr<SQLite::Database> db) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    idle_.push_back(std::move(db));
  }
  available_.notify_one();
}

ConnectionPool::Lease ConnectionPool::Acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  available_.wait(lock, [this] { return !idle_.empty(); });
  std::unique_ptr<SQLite::Database> db = std::move(idle_.back());
  idle_.pop_back();
  return Lease(this, std::move(db));
}

// --- Opening -------------------------------------------------------------------------------------

SqliteStore::SqliteStore(std::string path, StoreOptions options)
    : path_(std::move(path)), options_(options) {}

SqliteStore::~SqliteStore() = default;

std::unique_ptr<SQLite::Database> SqliteStore::Connect(bool reader) const {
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
  return db;
}

Status SqliteStore::Open() {
  return Guarded("open " + path_, [&]() -> Status {
    writer_ = Connect(/*reader=*/false);
    SQLite::Database& db = *writer_;
    // The first read of the file: a file that is not a database fails here with SQLITE_NOTADB.
    if (options_.quick_check) {
      const std::string check = db.execAndGet("PRAGMA quick_check(1)").getString();
      if (check != "ok") return Status::Corrupt(path_ + ": quick_check: " + check);
    } else {
      SchemaVersion(db);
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

// --- Sessions ------------------------------------------------------------------------------------

StoreResult<Session> SqliteStore::CreateSession(const SessionSpec& spec) {
  return Write("create session", [&](SQLite::Database& db) -> StoreResult<Session> {
    std::string id = NewSessionId();
    while (FindSessionSeq(db, id)) id = NewSessionId();  // 80 random bits: practically never loops
    const std::int64_t now = NowMs();
    SQLite::Statement insert(db, R"sql(
        INSERT INTO sessions (id, name, configuration, length_unit, angle_unit, pairing,
          solver_method, solver_translation_norm, solver_refine, solver_options, auto_solve_enabled,
          auto_solve_min_rotation_deg, auto_solve_min_axis_angle_deg, state, created_at_ms,
          updated_at_ms, revision)
        VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'collecting', ?, ?, 1))sql");
    int column = 0;
    insert.bind(++column, id);
    insert.bind(++column, spec.name);
    insert.bind(++column, std::string(ConfigurationName(spec.configuration)));
    insert.bind(++column, spec.length_unit);
    insert.bind(++column, spec.angle_unit);
    insert.bind(++column, std::string(PairingName(spec.pairing)));
    insert.bind(++column, spec.solver.method);
    insert.bind(++column, spec.solver.translation_norm);
    insert.bind(++column, spec.solver.refine ? 1 : 0);
    insert.bind(++column, spec.solver.options_json);
    insert.bind(++column, spec.auto_solve.enabled ? 1 : 0);
    insert.bind(++column, spec.auto_solve.min_rotation_deg);
    insert.bind(++column, spec.auto_solve.min_axis_angle_deg);
    insert.bind(++column, now);
    insert.bind(++column, now);
    insert.exec();
    return *LoadSession(db, id);
  });
}

StoreResult<Session> SqliteStore::GetSession(const std::string& id) {
  return Read("get session", [&](SQLite::Database& db) -> StoreResult<Session> {
    std::optional<Session> session = LoadSession(db, id);
    if (!session) return NoSession(id);
    return std::move(*session);
  });
}

StoreResult<Page<Session>> SqliteStore::ListSessions(int limit, const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, 0);
  if (!after) return Status::Invalid("malformed cursor '" + cursor + "'");
  if (limit < 1 || limit > kMaxPageSize) return Status::Invalid("limit out of [1, 1000]");
  return Read("list sessions", [&](SQLite::Database& db) -> StoreResult<Page<Session>> {
    SQLite::Statement query(db, std::string("SELECT ") + kSessionColumns +
                                    ", seq FROM sessions WHERE seq > ? ORDER BY seq LIMIT ?");
    query.bind(1, *after);
    query.bind(2, limit + 1);
    Page<Session> page;
    std::int64_t last_seq = 0;
    while (query.executeStep()) {
      if (static_cast<int>(page.items.size()) == limit) {
        page.next_cursor = MakeCursor(last_seq);
        break;
      }
      page.items.push_back(ReadSession(query));
      last_seq = query.getColumn(20).getInt64();
    }
    return page;
  });
}

Status SqliteStore::DeleteSession(const std::string& id) {
  return Write("delete session", [&](SQLite::Database& db) -> Status {
    SQLite::Statement erase(db, "DELETE FROM sessions WHERE id = ?");  // pairs, solves cascade
    erase.bind(1, id);
    return erase.exec() == 0 ? NoSession(id) : Status::Ok();
  });
}

StoreResult<Session> SqliteStore::UpdateSessionState(
    const std::string& id, SessionState state, const std::string& reason,
    std::optional<std::int64_t> expected_revision) {
  return Write("update session state", [&](SQLite::Database& db) -> StoreResult<Session> {
    const std::optional<Session> before = LoadSession(db, id);
    if (!before) return NoSession(id);
    if (expected_revision && before->revision != *expected_revision) {
      return Status::Conflict("session '" + id + "' is at revision " +
                              std::to_string(before->revision) + ", not " +
                              std::to_string(*expected_revision));
    }
    SQLite::Statement update(db, R"sql(
        UPDATE sessions SET state = ?, state_reason = ?, revision = revision + 1,
          updated_at_ms = ? WHERE id = ?)sql");
    update.bind(1, std::string(SessionStateName(state)));
    update.bind(2, reason);
    update.bind(3, NowMs());
    update.bind(4, id);
    update.exec();
    return *LoadSession(db, id);
  });
}

// --- Operations ----------------------------------------------------------------------------------

Status SqliteStore::BackupTo(const std::string& path) {
  const std::string partial = path + ".partial";
  Status status = Guarded("backup to " + path, [&]() -> Status {
    std::filesystem::remove(partial);
    {
      SQLite::Database copy(partial, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
      ConnectionPool::Lease source = readers_.Acquire();
      SQLite::Backup backup(copy, source.db());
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

Status SqliteStore::Ping() {
  return Read("ping", [&](SQLite::Database& db) -> Status {
    SQLite::Statement query(db, "SELECT seq FROM sessions LIMIT 1");
    query.executeStep();
    return Status::Ok();
  });
}

}  // namespace handeye::storage
