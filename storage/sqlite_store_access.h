// SqliteStore::Write and SqliteStore::Read, shared by the .cc files that implement the store.
// Internal; include only from storage/*.cc.
#pragma once

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Transaction.h>

#include "storage/sqlite_error.h"
#include "storage/sqlite_store.h"

namespace handeye::storage {

template <typename Body>
auto SqliteStore::Write(std::string_view what, Body&& body) {
  using R = decltype(body(*writer_));
  std::lock_guard<std::mutex> lock(write_mutex_);
  return Guarded(what, [&]() -> R {
    SQLite::Transaction transaction(*writer_, SQLite::TransactionBehavior::IMMEDIATE);
    R result = body(*writer_);
    if (result.ok()) transaction.commit();  // otherwise the destructor rolls everything back
    return result;
  });
}

template <typename Body>
auto SqliteStore::Read(std::string_view what, Body&& body) {
  using R = decltype(body(std::declval<SQLite::Database&>()));
  return Guarded(what, [&]() -> R {
    ConnectionPool::Lease lease = readers_.Acquire();
    SQLite::Transaction snapshot(lease.db(), SQLite::TransactionBehavior::DEFERRED);
    return body(lease.db());  // the read transaction ends (rolls back) with `snapshot`
  });
}

}  // namespace handeye::storage
