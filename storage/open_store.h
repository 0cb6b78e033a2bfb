// Which store a --db value names, and opening it: a PostgreSQL connection URI
// (postgresql://user@host:port/dbname, or postgres://...) opens the PostgreSQL store, shared by
// several daemons (storage/pg_store.h); anything else is the path of a SQLite file (the default).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "storage/store.h"

namespace handeye::storage {

// True for "postgresql://..." and "postgres://..." (libpq's URI schemes).
bool IsPostgresUri(std::string_view db);

// `db` fit for a log line: a URI's password (user:password@ or password=...) as "***".
std::string DisplayDbName(const std::string& db);

// Opens the store `db` names with `options`: OpenPostgresStore for a PostgreSQL URI, else
// OpenSqliteStore (storage/store.h).
StoreResult<std::unique_ptr<Store>> OpenStore(const std::string& db,
                                              const StoreOptions& options = {});

// Connects to the PostgreSQL database at `uri` (a libpq URI; connect_timeout defaults to 5 s) and
// applies forward schema migrations (storage/pg_schema.h). The database itself must exist
// (createdb): `create_if_missing` does not apply. Of the options, `durability` sets
// synchronous_commit (kFull: on), `read_only` default_transaction_read_only, `busy_timeout_ms`
// lock_timeout, `reader_connections` + 1 the pool's size; the session limits apply as for SQLite;
// the SQLite-only ones (quick_check, group commit, max_page_count) do not. Errors: kIo (the server
// cannot be reached or refuses the login: the message says why), kReadOnly (read-only but a
// migration is needed), kInvalid (the schema is newer than this program).
StoreResult<std::unique_ptr<Store>> OpenPostgresStore(const std::string& uri,
                                                      const StoreOptions& options = {});

}  // namespace handeye::storage
