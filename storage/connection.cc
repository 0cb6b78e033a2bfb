#include "storage/connection.h"

#include <sqlite3.h>

namespace handeye::storage {

CachedStatement::CachedStatement(SQLite::Statement* statement, bool* in_use,
                                 std::unique_ptr<SQLite::Statement> owned)
    : statement_(statement), in_use_(in_use), owned_(std::move(owned)) {}

CachedStatement::CachedStatement(CachedStatement&& other) noexcept
    : statement_(other.statement_), in_use_(other.in_use_), owned_(std::move(other.owned_)) {
  other.statement_ = nullptr;
  other.in_use_ = nullptr;
}

CachedStatement::~CachedStatement() {
  if (statement_ == nullptr || in_use_ == nullptr) return;  // moved from, or a one-off
  statement_->tryReset();
  try {
    statement_->clearBindings();  // sqlite3_clear_bindings cannot fail; SQLiteCpp checks anyway
  } catch (...) {
  }
  *in_use_ = false;
}

Connection::Connection(std::unique_ptr<SQLite::Database> db) : db_(std::move(db)) {}

Connection::~Connection() {
  cache_.clear();  // finalize every statement while the connection is still open
}

CachedStatement Connection::Prepare(std::string_view sql) {
  auto found = cache_.find(sql);
  if (found == cache_.end()) {
    Entry entry;
    entry.statement = std::make_unique<SQLite::Statement>(*db_, std::string(sql));
    found = cache_.emplace(std::string(sql), std::move(entry)).first;
  } else if (found->second.in_use) {
    auto one_off = std::make_unique<SQLite::Statement>(*db_, std::string(sql));
    SQLite::Statement* statement = one_off.get();
    return CachedStatement(statement, nullptr, std::move(one_off));
  }
  Entry& entry = found->second;
  entry.in_use = true;
  return CachedStatement(entry.statement.get(), &entry.in_use, nullptr);
}

void Connection::Exec(std::string_view sql) { Prepare(sql)->exec(); }

bool Connection::Autocommit() const { return sqlite3_get_autocommit(db_->getHandle()) != 0; }

}  // namespace handeye::storage
