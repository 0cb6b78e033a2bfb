// PgStore: opening, sessions, backup, health and solve claims.
#include "storage/pg_store.h"

#include <unistd.h>

#include <pqxx/connection>
#include <pqxx/transaction>
#include <random>

#include "storage/content_compare.h"
#include "storage/pg_rows.h"
#include "storage/pg_schema.h"
#include "storage/pg_statements.h"
#include "storage/pg_store_access.h"
#include "storage/rows.h"
#include "storage/session_rows.h"

namespace handeye::storage {
namespace {

std::string NewDaemonId() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::random_device random;
  return std::string(host) + ":" + std::to_string(getpid()) + ":" + std::to_string(random());
}

PgSessionSettings SettingsFor(const StoreOptions& options) {
  PgSessionSettings settings;
  settings.synchronous_commit = options.durability == Durability::kFull;
  settings.read_only = options.read_only;
  settings.lock_timeout_ms = options.busy_timeout_ms;
  return settings;
}

const std::string& SelectSessionById() {
  static const std::string kSql =
      std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = $1";
  return kSql;
}

}  // namespace

PgStore::PgStore(std::string uri, StoreOptions options)
    : uri_(std::move(uri)),
      options_(options),
      daemon_id_(NewDaemonId()),
      // The HTTP threads' reads and writes share one pool: as many as reader_connections, plus
      // the writer SQLite would have.
      pool_(uri_, SettingsFor(options_), std::max(1, options_.reader_connections) + 1,
            PgPreparedStatements()) {}

PgStore::~PgStore() = default;

Status PgStore::Open() {
  StoreResult<PgConnectionPool::Lease> acquired = pool_.Acquire();
  if (!acquired) return acquired.status();
  PgConnectionPool::Lease lease = std::move(acquired).value();
  try {
    return MigratePg(lease.connection(), options_.read_only);
  } catch (const std::exception& e) {
    if (IsConnectionLost(e)) lease.MarkBroken();
    return StatusFromPgException(e, "open (schema migration)");
  }
}

// --- Sessions ------------------------------------------------------------------------------------

StoreResult<Session> PgStore::CreateSession(const SessionSpec& spec) {
  return Write("create session", [&](pqxx::dbtransaction& tx) -> StoreResult<Session> {
    static const std::string kSql = std::string(R"sql(
        INSERT INTO sessions (id, name, configuration, length_unit, angle_unit, pairing,
          solver_method, solver_translation_norm, solver_refine, solver_options, auto_solve_enabled,
          auto_solve_min_rotation_deg, auto_solve_min_axis_angle_deg, state, created_at_ms,
          updated_at_ms, revision, intake)
        VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11, $12, $13, 'collecting', $14, $14, 1,
          $15)
        ON CONFLICT (id) DO NOTHING RETURNING )sql") +
                                    kSessionColumns;
    const std::int64_t now = NowMs();
    for (;;) {  // a taken id (80 random bits: practically never) is drawn again
      const pqxx::result inserted = tx.exec_params(
          kSql, NewSessionId(), spec.name,
          std::string(kConfigurationNames.Name(spec.configuration)),
          std::string(kLengthUnitNames.Name(spec.length_unit)),
          std::string(kAngleUnitNames.Name(spec.angle_unit)),
          std::string(kPairingNames.Name(spec.pairing)),
          std::string(kMethodNames.Name(spec.solver.method)),
          std::string(kTranslationNormNames.Name(spec.solver.translation_norm)), spec.solver.refine,
          spec.solver.options_json, spec.auto_solve.enabled, spec.auto_solve.min_rotation_deg,
          spec.auto_solve.min_axis_angle_deg, now, std::string(IntakeName(spec.intake)));
      if (!inserted.empty()) return ReadPgSession(inserted[0]);
    }
  });
}

StoreResult<Session> PgStore::GetSession(const std::string& id) {
  return Read("get session", [&](pqxx::dbtransaction& tx) -> StoreResult<Session> {
    const pqxx::result rows = tx.exec_params(SelectSessionById(), id);
    if (rows.empty()) return NoSession(id);
    return ReadPgSession(rows[0]);
  });
}

StoreResult<Page<Session>> PgStore::ListSessions(int limit, const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, 0);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read("list sessions", [&](pqxx::dbtransaction& tx) -> StoreResult<Page<Session>> {
    static const std::string kSql = std::string("SELECT ") + kSessionColumns +
                                    ", seq FROM sessions WHERE seq > $1 ORDER BY seq LIMIT $2";
    const pqxx::result rows = tx.exec_params(kSql, *after, limit + 1);
    return CollectPgPage<Session>(rows, limit, &ReadPgSession, 23);
  });
}

Status PgStore::DeleteSession(const std::string& id) {
  return Write("delete session", [&](pqxx::dbtransaction& tx) -> Status {
    // Pairs, samples, solves and verifications go with it (ON DELETE CASCADE).
    const pqxx::result erased = tx.exec_params("DELETE FROM sessions WHERE id = $1", id);
    return erased.affected_rows() == 0 ? NoSession(id) : Status::Ok();
  });
}

StoreResult<Session> PgStore::UpdateSessionState(const std::string& id, SessionState state,
                                                 const std::string& reason,
                                                 std::optional<std::int64_t> expected_revision) {
  return Write("update session state", [&](pqxx::dbtransaction& tx) -> StoreResult<Session> {
    const std::optional<LockedSession> before = LockSession(tx, id);
    if (!before) return NoSession(id);
    if (expected_revision && before->revision != *expected_revision) {
      return Status::Conflict("session '" + id + "' is at revision " +
                              std::to_string(before->revision) + ", not " +
                              std::to_string(*expected_revision));
    }
    static const std::string kSql = std::string(R"sql(
        UPDATE sessions SET state = $1, state_reason = $2, revision = revision + 1,
          updated_at_ms = $3 WHERE seq = $4 RETURNING )sql") +
                                    kSessionColumns;
    return ReadPgSession(
        tx.exec_params1(kSql, std::string(SessionStateName(state)), reason, NowMs(), before->seq));
  });
}

// --- Operations ----------------------------------------------------------------------------------

Status PgStore::BackupTo(const std::string& /*path*/) {
  return Status::Invalid(
      "a PostgreSQL database is backed up with PostgreSQL's own tools, not handeye backup: "
      "pg_dump --format=custom --file=handeye.dump '<the --db URI>' (pg_restore reads it back)");
}

Status PgStore::CheckIntegrity() { return Ping(); }

Status PgStore::Ping() {
  return Read("ping", [&](pqxx::dbtransaction& tx) -> Status {
    tx.exec("SELECT seq FROM sessions LIMIT 1");
    return Status::Ok();
  });
}

// --- Solve claims --------------------------------------------------------------------------------

StoreResult<bool> PgStore::ClaimSolve(const std::string& session_id, std::chrono::seconds lease) {
  return Write("claim solve", [&](pqxx::dbtransaction& tx) -> StoreResult<bool> {
    // One statement, atomic: a new claim, or the takeover of one whose lease has passed (the
    // server's clock decides, the same for every daemon).
    const pqxx::result granted =
        tx.exec_params(R"sql(
        INSERT INTO solve_claims (session_id, daemon, lease_until)
        VALUES ($1, $2, now() + make_interval(secs => $3))
        ON CONFLICT (session_id) DO UPDATE
          SET daemon = EXCLUDED.daemon, lease_until = EXCLUDED.lease_until
          WHERE solve_claims.lease_until < now()
        RETURNING daemon)sql",
                       session_id, daemon_id_, static_cast<double>(lease.count()));
    return !granted.empty();
  });
}

Status PgStore::ReleaseSolve(const std::string& session_id) {
  return Write("release solve", [&](pqxx::dbtransaction& tx) -> Status {
    tx.exec_params("DELETE FROM solve_claims WHERE session_id = $1 AND daemon = $2", session_id,
                   daemon_id_);
    return Status::Ok();
  });
}

}  // namespace handeye::storage
