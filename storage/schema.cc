#include "storage/schema.h"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Transaction.h>
#include <sqlite3.h>

#include <array>
#include <string>

#include "storage/received_codec.h"

namespace handeye::storage {
namespace {

// Version 1: sessions, pairs and solves. Pairs and solves belong to a session by its integer key
// and go with it. Poses are 16 little-endian IEEE-754 doubles, the 4x4 matrix row by row (128
// bytes). JSON columns must hold well-formed JSON; `received` must be an object.
constexpr std::string_view kV1 = R"sql(
CREATE TABLE sessions (
  seq INTEGER PRIMARY KEY,
  id TEXT NOT NULL UNIQUE,
  name TEXT NOT NULL,
  configuration TEXT NOT NULL CHECK (configuration IN ('eye_in_hand', 'eye_to_hand')),
  length_unit TEXT NOT NULL CHECK (length_unit IN ('m', 'mm')),
  angle_unit TEXT NOT NULL CHECK (angle_unit IN ('rad', 'deg')),
  pairing TEXT NOT NULL CHECK (pairing IN ('all', 'consecutive')),
  solver_method TEXT NOT NULL,
  solver_translation_norm TEXT NOT NULL,
  solver_refine INTEGER NOT NULL,
  auto_solve_enabled INTEGER NOT NULL,
  auto_solve_min_rotation_deg REAL NOT NULL,
  auto_solve_min_axis_angle_deg REAL NOT NULL,
  state TEXT NOT NULL,
  state_reason TEXT NOT NULL DEFAULT '',
  pair_count INTEGER NOT NULL DEFAULT 0,
  solve_count INTEGER NOT NULL DEFAULT 0,
  created_at_ms INTEGER NOT NULL,
  updated_at_ms INTEGER NOT NULL,
  revision INTEGER NOT NULL
);
CREATE TABLE pairs (
  session_seq INTEGER NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  client_id TEXT,
  received TEXT NOT NULL
    CHECK (CASE WHEN json_valid(received) THEN json_type(received) = 'object' ELSE 0 END),
  t_base_flange BLOB NOT NULL CHECK (length(t_base_flange) = 128),
  t_cam_target BLOB NOT NULL CHECK (length(t_cam_target) = 128),
  excluded INTEGER NOT NULL DEFAULT 0,
  received_at_ms INTEGER NOT NULL,
  PRIMARY KEY (session_seq, idx)
) WITHOUT ROWID;
CREATE UNIQUE INDEX pairs_by_client_id ON pairs (session_seq, client_id)
  WHERE client_id IS NOT NULL;
CREATE TABLE solves (
  session_seq INTEGER NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  number INTEGER NOT NULL,
  solve_trigger TEXT NOT NULL CHECK (solve_trigger IN ('auto', 'manual')),
  method TEXT NOT NULL,
  options TEXT NOT NULL CHECK (json_valid(options)),
  calibration TEXT NOT NULL CHECK (json_valid(calibration)),
  created_at_ms INTEGER NOT NULL,
  PRIMARY KEY (session_seq, number)
) WITHOUT ROWID;
)sql";

// Version 2: free-form solver options per session (a JSON object), "{}" for existing sessions.
constexpr std::string_view kV2 = R"sql(
ALTER TABLE sessions ADD COLUMN solver_options TEXT NOT NULL DEFAULT '{}'
  CHECK (CASE WHEN json_valid(solver_options) THEN json_type(solver_options) = 'object' ELSE 0 END);
)sql";

// Version 3: verifications (issue 15), pose pairs tested against a solve, never solved on.
constexpr std::string_view kV3 = R"sql(
CREATE TABLE verifications (
  session_seq INTEGER NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  solve_number INTEGER NOT NULL,
  received TEXT NOT NULL
    CHECK (CASE WHEN json_valid(received) THEN json_type(received) = 'object' ELSE 0 END),
  result TEXT NOT NULL
    CHECK (CASE WHEN json_valid(result) THEN json_type(result) = 'object' ELSE 0 END),
  drifted INTEGER NOT NULL CHECK (drifted IN (0, 1)),
  created_at_ms INTEGER NOT NULL,
  PRIMARY KEY (session_seq, idx)
) WITHOUT ROWID;
)sql";

// Version 4: stale solves (issue 11). `pairs_revision` is the session revision at which its pairs
// last changed (appended, excluded or included again); a solve keeps the revision it read its
// pairs at, and is `stale` when the pairs changed before it was stored. Existing rows: 0, not
// stale.
constexpr std::string_view kV4 = R"sql(
ALTER TABLE sessions ADD COLUMN pairs_revision INTEGER NOT NULL DEFAULT 0;
ALTER TABLE solves ADD COLUMN read_revision INTEGER NOT NULL DEFAULT 0;
ALTER TABLE solves ADD COLUMN stale INTEGER NOT NULL DEFAULT 0 CHECK (stale IN (0, 1));
)sql";

// Version 5: stream sessions (issue 16). `intake` says what a session takes: pose pairs, or two
// unsynchronised streams of timed samples (robot T_base_flange, camera T_cam_target), each
// sample keyed by its stream and its time on the sender's clock (`t`, seconds); `idx` is the
// arrival order within the stream. Existing sessions take pairs.
constexpr std::string_view kV5 = R"sql(
ALTER TABLE sessions ADD COLUMN intake TEXT NOT NULL DEFAULT 'pairs'
  CHECK (intake IN ('pairs', 'stream'));
ALTER TABLE sessions ADD COLUMN robot_sample_count INTEGER NOT NULL DEFAULT 0;
ALTER TABLE sessions ADD COLUMN camera_sample_count INTEGER NOT NULL DEFAULT 0;
CREATE TABLE stream_samples (
  session_seq INTEGER NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  stream TEXT NOT NULL CHECK (stream IN ('robot', 'camera')),
  idx INTEGER NOT NULL,
  t REAL NOT NULL,
  received TEXT NOT NULL
    CHECK (CASE WHEN json_valid(received) THEN json_type(received) = 'object' ELSE 0 END),
  pose BLOB NOT NULL CHECK (length(pose) = 128),
  received_at_ms INTEGER NOT NULL,
  PRIMARY KEY (session_seq, stream, idx)
) WITHOUT ROWID;
CREATE UNIQUE INDEX stream_samples_by_time ON stream_samples (session_seq, stream, t);
)sql";

// Version 6: compact rows (issue 18: a stored pair within 0.5 KB). `received` holds the text in
// the stored form of storage/received_codec.h (deflated, with its CRC-32), no longer JSON the
// schema can check: the store checks it before encoding. Poses are 12 little-endian IEEE-754
// doubles, the top three rows of the 4x4 matrix row by row (96 bytes); the last row, 0 0 0 1, is
// implied. SQLite cannot change a column's type, so the three tables are built again and filled
// from the old ones (handeye_encode_received: a function Migrate registers, the codec's encoder).
// `pairs` becomes a rowid table: rows are appended in arrival order to full pages, where the
// primary key's b-tree left pages 20 % empty when several sessions' batches interleave.
constexpr std::string_view kV6 = R"sql(
CREATE TABLE pairs_v6 (
  session_seq INTEGER NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  client_id TEXT,
  received BLOB NOT NULL CHECK (typeof(received) = 'blob' AND length(received) > 5
    AND substr(received, 1, 1) IN (x'00', x'01')),
  t_base_flange BLOB NOT NULL
    CHECK (typeof(t_base_flange) = 'blob' AND length(t_base_flange) = 96),
  t_cam_target BLOB NOT NULL CHECK (typeof(t_cam_target) = 'blob' AND length(t_cam_target) = 96),
  excluded INTEGER NOT NULL DEFAULT 0,
  received_at_ms INTEGER NOT NULL,
  PRIMARY KEY (session_seq, idx)
);
INSERT INTO pairs_v6 (session_seq, idx, client_id, received, t_base_flange, t_cam_target,
    excluded, received_at_ms)
  SELECT session_seq, idx, client_id, handeye_encode_received(received),
    substr(t_base_flange, 1, 96), substr(t_cam_target, 1, 96), excluded, received_at_ms
  FROM pairs ORDER BY session_seq, idx;
DROP TABLE pairs;
ALTER TABLE pairs_v6 RENAME TO pairs;
CREATE UNIQUE INDEX pairs_by_client_id ON pairs (session_seq, client_id)
  WHERE client_id IS NOT NULL;

CREATE TABLE stream_samples_v6 (
  session_seq INTEGER NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  stream TEXT NOT NULL CHECK (stream IN ('robot', 'camera')),
  idx INTEGER NOT NULL,
  t REAL NOT NULL,
  received BLOB NOT NULL CHECK (typeof(received) = 'blob' AND length(received) > 5
    AND substr(received, 1, 1) IN (x'00', x'01')),
  pose BLOB NOT NULL CHECK (typeof(pose) = 'blob' AND length(pose) = 96),
  received_at_ms INTEGER NOT NULL,
  PRIMARY KEY (session_seq, stream, idx)
) WITHOUT ROWID;
INSERT INTO stream_samples_v6 (session_seq, stream, idx, t, received, pose, received_at_ms)
  SELECT session_seq, stream, idx, t, handeye_encode_received(received), substr(pose, 1, 96),
    received_at_ms
  FROM stream_samples;
DROP TABLE stream_samples;
ALTER TABLE stream_samples_v6 RENAME TO stream_samples;
CREATE UNIQUE INDEX stream_samples_by_time ON stream_samples (session_seq, stream, t);

CREATE TABLE verifications_v6 (
  session_seq INTEGER NOT NULL REFERENCES sessions (seq) ON DELETE CASCADE,
  idx INTEGER NOT NULL,
  solve_number INTEGER NOT NULL,
  received BLOB NOT NULL CHECK (typeof(received) = 'blob' AND length(received) > 5
    AND substr(received, 1, 1) IN (x'00', x'01')),
  result TEXT NOT NULL
    CHECK (CASE WHEN json_valid(result) THEN json_type(result) = 'object' ELSE 0 END),
  drifted INTEGER NOT NULL CHECK (drifted IN (0, 1)),
  created_at_ms INTEGER NOT NULL,
  PRIMARY KEY (session_seq, idx)
) WITHOUT ROWID;
INSERT INTO verifications_v6 (session_seq, idx, solve_number, received, result, drifted,
    created_at_ms)
  SELECT session_seq, idx, solve_number, handeye_encode_received(received), result, drifted,
    created_at_ms
  FROM verifications;
DROP TABLE verifications;
ALTER TABLE verifications_v6 RENAME TO verifications;
)sql";

constexpr std::array<std::string_view, kSchemaVersion> kMigrations = {kV1, kV2, kV3, kV4, kV5, kV6};

// handeye_encode_received(text): the stored form of a `received` text (storage/received_codec.h),
// for migration 6. A text that is not a JSON object broke version 5's check: the database is
// damaged.
void EncodeReceivedSql(sqlite3_context* context, int /*argc*/, sqlite3_value** argv) {
  const auto* text = reinterpret_cast<const char*>(sqlite3_value_text(argv[0]));
  const int size = sqlite3_value_bytes(argv[0]);
  StoreResult<std::string> stored = EncodeReceived(
      std::string_view(text == nullptr ? "" : text, static_cast<std::size_t>(size)), "migration 6");
  if (!stored.ok()) {
    sqlite3_result_error(context, stored.status().message().c_str(), -1);
    sqlite3_result_error_code(context, SQLITE_CORRUPT);
    return;
  }
  sqlite3_result_blob(context, stored->data(), static_cast<int>(stored->size()), SQLITE_TRANSIENT);
}

}  // namespace

std::string_view MigrationSql(int to) {
  return to >= 1 && to <= kSchemaVersion ? kMigrations[static_cast<std::size_t>(to - 1)]
                                         : std::string_view();
}

int SchemaVersion(SQLite::Database& db) { return db.execAndGet("PRAGMA user_version").getInt(); }

Status Migrate(SQLite::Database& db) {
  db.createFunction("handeye_encode_received", 1, /*abDeterministic=*/true, nullptr,
                    &EncodeReceivedSql);
  for (;;) {
    // BEGIN IMMEDIATE takes the write lock first, so a second process opening the same file at the
    // same moment waits and then sees the version this one wrote.
    SQLite::Transaction transaction(db, SQLite::TransactionBehavior::IMMEDIATE);
    const int version = SchemaVersion(db);
    if (version > kSchemaVersion) {
      return Status::Invalid("database schema version " + std::to_string(version) +
                             " is newer than this program's " + std::to_string(kSchemaVersion));
    }
    if (version == kSchemaVersion) return Status::Ok();  // the transaction rolls back: nothing done
    db.exec(std::string(MigrationSql(version + 1)));
    db.exec("PRAGMA user_version = " + std::to_string(version + 1));
    transaction.commit();
  }
}

}  // namespace handeye::storage
