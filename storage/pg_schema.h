// The PostgreSQL schema and its forward migrations. Internal to storage/ (tests include it).
//
// Same tables and columns as the SQLite schema (storage/schema.cc) at its version 6, in PostgreSQL
// types, numbered on their own: the version lives in table `schema_version` (one row per applied
// migration). Migration k takes the database from version k - 1 to k in its own transaction,
// together with its row; each transaction first takes an advisory lock, so two daemons starting
// together on a new database migrate it once, the second waiting and then finding it current.
// DO NOT EDIT A RELEASED MIGRATION: add a new one.
#pragma once

#include <pqxx/connection>
#include <string_view>

#include "storage/status.h"

namespace handeye::storage {

inline constexpr int kPgSchemaVersion = 3;

// The SQL of migration `to` (1 <= to <= kPgSchemaVersion). Migration 3 also rewrites every
// `received` value in C++ (MigratePg): its SQL alone leaves the tables half migrated.
std::string_view PgMigrationSql(int to);

// Applies every migration the database still needs. kInvalid when it is newer than this program;
// with `read_only`, writes nothing and fails with kReadOnly unless the schema is current.
// Exceptions from libpqxx propagate.
Status MigratePg(pqxx::connection& connection, bool read_only);

// The database's schema version (0: no schema_version table).
int PgSchemaVersion(pqxx::connection& connection);

}  // namespace handeye::storage
