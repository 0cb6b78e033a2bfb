#include "storage/pg_schema.h"

#include <array>
#include <pqxx/connection>
#include <pqxx/transaction>
#include <string>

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

constexpr std::array<std::string_view, kPgSchemaVersion> kMigrations = {kV1, kV2};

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
    tx.exec_params("INSERT INTO schema_version (version) VALUES ($1)", version + 1);
    tx.commit();
  }
}

}  // namespace handeye::storage
