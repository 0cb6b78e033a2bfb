// One SQLite connection with its cache of prepared statements. Internal to storage/.
//
// Preparing a statement parses and plans its SQL; on the daemon's hot paths (a GetSession per
// conditional GET, a few statements per appended pair) that was most of the store's CPU. A
// Connection keeps every statement it has prepared, keyed by its SQL, and hands it out again reset
// and with no bindings. A Connection is used by one thread at a time (the writer under the write
// mutex, a reader while leased from the pool), so the cache needs no lock.
#pragma once

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

namespace handeye::storage {

class Connection;

// A statement on loan from a Connection's cache: use it like a SQLite::Statement (`->`, `*`). When
// the handle ends the statement is reset (ending any read it holds open) and its bindings cleared
// (so it keeps no pointer into the caller's memory), and goes back to the cache.
class CachedStatement {
 public:
  CachedStatement(CachedStatement&& other) noexcept;
  CachedStatement& operator=(CachedStatement&&) = delete;
  CachedStatement(const CachedStatement&) = delete;
  ~CachedStatement();

  SQLite::Statement& operator*() { return *statement_; }
  SQLite::Statement* operator->() { return statement_; }

 private:
  friend class Connection;
  CachedStatement(SQLite::Statement* statement, bool* in_use,
                  std::unique_ptr<SQLite::Statement> owned);

  SQLite::Statement* statement_;
  bool* in_use_;                              // the cache entry's flag; null when not cached
  std::unique_ptr<SQLite::Statement> owned_;  // a one-off statement (the cached one was on loan)
};

class Connection {
 public:
  explicit Connection(std::unique_ptr<SQLite::Database> db);
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  SQLite::Database& db() { return *db_; }

  // The prepared statement for `sql`, from the cache (prepared on first use). Should the cached one
  // be on loan already (the same SQL used twice at once), a one-off statement is prepared instead.
  // Throws SQLite::Exception when `sql` does not compile.
  CachedStatement Prepare(std::string_view sql);

  // Runs a statement without results (BEGIN, SAVEPOINT, COMMIT, ...) through the cache.
  void Exec(std::string_view sql);

  // True when no transaction is open: after COMMIT or ROLLBACK, or when SQLite rolled a
  // transaction back by itself after an error (SQLITE_FULL, SQLITE_IOERR, SQLITE_NOMEM, ...).
  bool Autocommit() const;

  std::size_t CachedStatements() const { return cache_.size(); }

 private:
  struct Entry {
    std::unique_ptr<SQLite::Statement> statement;
    bool in_use = false;
  };
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view text) const {
      return std::hash<std::string_view>()(text);
    }
  };

  std::unique_ptr<SQLite::Database> db_;
  // Destroyed before db_, as every statement must be finalized before its connection closes.
  std::unordered_map<std::string, Entry, Hash, std::equal_to<>> cache_;
};

}  // namespace handeye::storage
