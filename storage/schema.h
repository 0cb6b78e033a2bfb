// The on-disk schema and its forward migrations. Internal to storage/ (tests include it to build a
// database at an older version); callers use storage/store.h.
//
// The version lives in `PRAGMA user_version`. Migration k takes a database from version k - 1 to k;
// each runs in its own transaction together with the version bump, so a crash leaves the database
// at one version or the next, never between. DO NOT EDIT A RELEASED MIGRATION: add a new one.
#pragma once

#include <string_view>

#include "storage/status.h"

namespace SQLite {
class Database;
}

namespace handeye::storage {

inline constexpr int kSchemaVersion = 6;

// The SQL of migration `to` (1 <= to <= kSchemaVersion): from version to - 1 to version to.
// Migration 6 calls handeye_encode_received, which Migrate registers on its connection.
std::string_view MigrationSql(int to);

// Applies every migration the database at `db` still needs. Fails with kInvalid when the database
// is newer than kSchemaVersion. Exceptions from SQLiteCpp propagate.
Status Migrate(SQLite::Database& db);

// The database's schema version (PRAGMA user_version).
int SchemaVersion(SQLite::Database& db);

}  // namespace handeye::storage
