#include "storage/pg_schema.h"

#include <array>
#include <pqxx/connection>
#include <pqxx/result>
#include <pqxx/transaction>
#include <string>
#include <vector>

#include "storage/pg_rows.h"
#include "storage/received_codec.h"
#include "storage/sqlite_error.h"  // CorruptRow

namespace handeye::storage {
namespace {

// Any fixed number: the advisory lock every migrating daemon takes ("handeye" in ASCII).
constexpr long long kMigrationLockKey = 0x68616e64657965;

// Version 1: everything the SQLite schema holds at its version 5 (sessions, pairs, solves,
// verifications, stream samples; stale solves). Poses are 16 little-endian IEEE-754 doubles, the
// 4x4 matrix row by row (128 bytes of bytea), as in SQLite. JSON is kept as text, byte for byte;
// the checks parse it as jsonb (a malformed text fails with SQLSTATE 22P02, i.e. kInvalid).
constexpr std::string_view kV1 = R"sql(
CREATE TABLE sessions (
  seq BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  name TEXT NOT NULL,
  configuration TEXT NOT NULL CHECK (configuration IN ('eye_in_hand', 'eye_to_hand')),
  length_unit TEXT NOT NULL CHECK (length_unit IN ('m', 'mm')),
  angle_unit TEXT NOT NULL CHECK (angle_unit IN ('rad', 'deg')),
  pairing TEXT NOT NULL CHECK (pairing IN ('all', 'consecutive')),
  solver_method TEXT NOT NULL,
  solver_translation_norm TEXT NOT NULL,
  solver_refine BOOLEAN NOT NULL,
  solver_options TEXT NOT NULL DEFAULT '{}'
    CHECK (jsonb_typeof(solver_options::jsonb) = 'object'),
  auto_solve_enabled BOOLEAN NOT NULL,
  auto_solve_min_rotation_deg DOUBLE PRECISION NOT NULL,
  auto_solve_min_axis_angle_deg DOUBLE PRECISION NOT NULL,
  state TEXT NOT NULL,
  state_reason TEXT NOT NULL DEFAULT '',
  pair_count BIGINT NOT NULL DEFAULT 0,
  solve_count BIGINT NOT NULL DEFAULT 0,
  created_at_ms BIGINT NOT NULL,
  updated_at_ms BIGINT NOT NULL,
  revision BIGINT NOT NULL,
  pairs_revision BIGINT NOT NULL DEFAULT 0,
  intake TEXT NOT NULL DEFAULT 'pairs' CHECK (intake IN ('pairs', 'stream')),
  robot_sample_count BIGINT NOT NULL DEFAULT 0,
  camera_sample_count BIGINT NOT NULL DEFAULT 0
);
CREATE TABLE pairs (
  session_seq BIGINT NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  idx BIGINT NOT NULL,
  client_id TEXT,
  received TEXT NOT NULL CHECK (jsonb_typeof(received::jsonb) = 'object'),
  t_base_flange BYTEA NOT NULL CHECK (length(t_base_flange) = 128),
  t_cam_target BYTEA NOT NULL CHECK (length(t_cam_target) = 128),
  excluded BOOLEAN NOT NULL DEFAULT false,
  received_at_ms BIGINT NOT NULL,
  PRIMARY KEY (session_seq, idx)
);
CREATE UNIQUE INDEX pairs_by_client_id ON pairs (session_seq, client_id)
  WHERE client_id IS NOT NULL;
CREATE TABLE solves (
  session_seq BIGINT NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  number BIGINT NOT NULL,
  solve_trigger TEXT NOT NULL CHECK (solve_trigger IN ('auto', 'manual')),
  method TEXT NOT NULL,
  options TEXT NOT NULL CHECK (jsonb_typeof(options::jsonb) IS NOT NULL),
  calibration TEXT NOT NULL CHECK (jsonb_typeof(calibration::jsonb) IS NOT NULL),
  created_at_ms BIGINT NOT NULL,
  read_revision BIGINT NOT NULL DEFAULT 0,
  stale BOOLEAN NOT NULL DEFAULT false,
  PRIMARY KEY (session_seq, number)
);
CREATE TABLE verifications (
  session_seq BIGINT NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  idx BIGINT NOT NULL,
  solve_number BIGINT NOT NULL,
  received TEXT NOT NULL CHECK (jsonb_typeof(received::jsonb) = 'object'),
  result TEXT NOT NULL CHECK (jsonb_typeof(result::jsonb) = 'object'),
  drifted BOOLEAN NOT NULL,
  created_at_ms BIGINT NOT NULL,
  PRIMARY KEY (session_seq, idx)
);
CREATE TABLE stream_samples (
  session_seq BIGINT NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  stream TEXT NOT NULL CHECK (stream IN ('robot', 'camera')),
  idx BIGINT NOT NULL,
  t DOUBLE PRECISION NOT NULL,
  received TEXT NOT NULL CHECK (jsonb_typeof(received::jsonb) = 'object'),
  pose BYTEA NOT NULL CHECK (length(pose) = 128),
  received_at_ms BIGINT NOT NULL,
  PRIMARY KEY (session_seq, stream, idx)
);
CREATE UNIQUE INDEX stream_samples_by_time ON stream_samples (session_seq, stream, t);
)sql";

// Version 2: solve claims (several daemons on one database). A daemon runs a session's background
// solve only while it holds the session's row here; `lease_until` (the server's clock) lets
// another daemon take over the claim of one that was killed. Keyed by the public id, not the
// session's key, so that a claim needs no session lock and outlives nothing it should not.
constexpr std::string_view kV2 = R"sql(
CREATE TABLE solve_claims (
  session_id TEXT PRIMARY KEY,
  daemon TEXT NOT NULL,
  lease_until TIMESTAMPTZ NOT NULL
);
)sql";

// Version 3: compact rows, as SQLite's version 6 (storage/schema.cc): `received` in the stored form
// of storage/received_codec.h (bytea), poses as 12 doubles (96 bytes: the top three rows of the
// 4x4 matrix row by row; the last row, 0 0 0 1, is implied). The SQL opens each table to the
// rewrite (RecodeReceived, in C++: the codec) and kV3Finish closes it.
constexpr std::string_view kV3 = R"sql(
ALTER TABLE pairs DROP CONSTRAINT pairs_received_check,
  DROP CONSTRAINT pairs_t_base_flange_check, DROP CONSTRAINT pairs_t_cam_target_check,
  ADD COLUMN received_stored BYTEA;
ALTER TABLE stream_samples DROP CONSTRAINT stream_samples_received_check,
  DROP CONSTRAINT stream_samples_pose_check, ADD COLUMN received_stored BYTEA;
ALTER TABLE verifications DROP CONSTRAINT verifications_received_check,
  ADD COLUMN received_stored BYTEA;
)sql";

// The checks of the stored forms: a known form tag, and the blob lengths.
constexpr std::string_view kV3Finish = R"sql(
ALTER TABLE pairs DROP COLUMN received;
ALTER TABLE pairs RENAME COLUMN received_stored TO received;
ALTER TABLE pairs ALTER COLUMN received SET NOT NULL,
  ADD CONSTRAINT pairs_received_check
    CHECK (length(received) > 5 AND get_byte(received, 0) IN (0, 1)),
  ADD CONSTRAINT pairs_t_base_flange_check CHECK (length(t_base_flange) = 96),
  ADD CONSTRAINT pairs_t_cam_target_check CHECK (length(t_cam_target) = 96);
ALTER TABLE stream_samples DROP COLUMN received;
ALTER TABLE stream_samples RENAME COLUMN received_stored TO received;
ALTER TABLE stream_samples ALTER COLUMN received SET NOT NULL,
  ADD CONSTRAINT stream_samples_received_check
    CHECK (length(received) > 5 AND get_byte(received, 0) IN (0, 1)),
  ADD CONSTRAINT stream_samples_pose_check CHECK (length(pose) = 96);
ALTER TABLE verifications DROP COLUMN received;
ALTER TABLE verifications RENAME COLUMN received_stored TO received;
ALTER TABLE verifications ALTER COLUMN received SET NOT NULL,
  ADD CONSTRAINT verifications_received_check
    CHECK (length(received) > 5 AND get_byte(received, 0) IN (0, 1));
)sql";

constexpr std::array<std::string_view, kPgSchemaVersion> kMigrations = {kV1, kV2, kV3};

// A table migration 3 rewrites: its `received` text into `received_stored`, and `poses` (SET
// clauses) cut to their top three rows.
struct RecodedTable {
  const char* name;
  const char* poses;
};
constexpr std::array<RecodedTable, 3> kRecodedTables = {{
    {"pairs",
     ", t_base_flange = substring(t_base_flange FROM 1 FOR 96), "
     "t_cam_target = substring(t_cam_target FROM 1 FOR 96)"},
    {"stream_samples", ", pose = substring(pose FROM 1 FOR 96)"},
    {"verifications", ""},
}};

// Migration 3's rewrite, one session's rows of one table at a time (one read and one write each:
// memory stays bounded by the largest session).
void RecodeReceived(pqxx::transaction_base& tx) {
  const pqxx::result sessions = tx.exec("SELECT seq FROM sessions ORDER BY seq");
  for (const RecodedTable& table : kRecodedTables) {
    const std::string name(table.name);
    for (const pqxx::row& session : sessions) {
      const auto seq = session[0].as<std::int64_t>();
      const pqxx::result rows = tx.exec_params(
          "SELECT ctid::text, received FROM " + name + " WHERE session_seq = $1", seq);
      if (rows.empty()) continue;
      std::vector<std::string> ids, stored;
      for (const pqxx::row& row : rows) {
        StoreResult<std::string> encoded =
            EncodeReceived(row[1].as<std::string>(), name + " row " + row[0].as<std::string>());
        if (!encoded.ok()) throw CorruptRow(encoded.status().message());  // broke version 2's check
        ids.push_back(row[0].as<std::string>());
        stored.push_back(PgByteaText(*encoded));
      }
      tx.exec_params("UPDATE " + name + " AS r SET received_stored = u.stored" + table.poses +
                         " FROM unnest($1::tid[], $2::bytea[]) AS u (id, stored) "
                         "WHERE r.session_seq = $3 AND r.ctid = u.id",
                     PgTextArray(ids), PgTextArray(stored), seq);
    }
  }
}

constexpr std::string_view kVersionTable = R"sql(
CREATE TABLE IF NOT EXISTS schema_version (
  version INTEGER PRIMARY KEY,
  applied_at TIMESTAMPTZ NOT NULL DEFAULT now()
))sql";

int ReadVersion(pqxx::transaction_base& tx) {
  const pqxx::row exists = tx.exec1("SELECT to_regclass('schema_version') IS NOT NULL");
  if (!exists[0].as<bool>()) return 0;
  return tx.exec1("SELECT COALESCE(max(version), 0) FROM schema_version")[0].as<int>();
}

Status NewerThanThisProgram(int version) {
  return Status::Invalid("database schema version " + std::to_string(version) +
                         " is newer than this program's " + std::to_string(kPgSchemaVersion));
}

}  // namespace

std::string_view PgMigrationSql(int to) {
  return to >= 1 && to <= kPgSchemaVersion ? kMigrations[static_cast<std::size_t>(to - 1)]
                                           : std::string_view();
}

int PgSchemaVersion(pqxx::connection& connection) {
  pqxx::read_transaction tx(connection);
  return ReadVersion(tx);
}

Status MigratePg(pqxx::connection& connection, bool read_only) {
  if (read_only) {
    const int version = PgSchemaVersion(connection);
    if (version > kPgSchemaVersion) return NewerThanThisProgram(version);
    if (version != kPgSchemaVersion) {
      return Status::ReadOnly("opened read-only but the database's schema (version " +
                              std::to_string(version) + ") needs a migration");
    }
    return Status::Ok();
  }
  for (;;) {
    pqxx::work tx(connection);
    // Released at the end of the transaction: one daemon at a time migrates or checks.
    tx.exec_params("SELECT pg_advisory_xact_lock($1)", kMigrationLockKey);
    tx.exec(std::string(kVersionTable));
    const int version = ReadVersion(tx);
    if (version > kPgSchemaVersion) return NewerThanThisProgram(version);
    if (version == kPgSchemaVersion) {
      tx.commit();  // the version table, when this created it
      return Status::Ok();
    }
    tx.exec(std::string(PgMigrationSql(version + 1)));
    if (version + 1 == 3) {
      RecodeReceived(tx);
      tx.exec(std::string(kV3Finish));
    }
    tx.exec_params("INSERT INTO schema_version (version) VALUES ($1)", version + 1);
    tx.commit();
  }
}

}  // namespace handeye::storage
