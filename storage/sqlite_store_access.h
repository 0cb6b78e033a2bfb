// SqliteStore::Write and SqliteStore::Read, shared by the .cc files that implement the store.
// Internal; include only from storage/*.cc.
#pragma once

#include <optional>
#include <type_traits>
#include <utility>

#include "storage/connection.h"
#include "storage/sqlite_error.h"
#include "storage/sqlite_store.h"

namespace handeye::storage {

template <typename Body>
auto SqliteStore::Write(std::string_view what, Body&& body) {
  using R = std::decay_t<decltype(body(std::declval<Connection&>()))>;
  std::optional<R> result;  // written by the leader of the group, which may be another thread
  auto run = [&](Connection& writer) -> bool {
    result.emplace(Guarded(what, [&]() -> R { return body(writer); }));
    return result->ok();
  };
  PendingWrite write;
  write.what = what;
  write.body = &run;
  write.run = [](void* context, Connection& writer) -> bool {
    return (*static_cast<decltype(run)*>(context))(writer);
  };
  Commit(write);
  if (!write.failure.ok()) return R(std::move(write.failure));
  return std::move(*result);
}

template <typename Body>
auto SqliteStore::Read(std::string_view what, Body&& body) {
  using R = std::decay_t<decltype(body(std::declval<Connection&>()))>;
  return Guarded(what, [&]() -> R {
    ConnectionPool::Lease lease = readers_.Acquire();
    Connection& reader = lease.connection();
    reader.Exec("BEGIN DEFERRED");
    struct EndSnapshot {
      Connection& reader;
      ~EndSnapshot() {
        if (reader.Autocommit()) return;
        try {
          reader.Exec("ROLLBACK");
        } catch (...) {  // a failed ROLLBACK of a read leaves nothing to undo; SQLite ends it
        }
      }
    } end{reader};
    return body(reader);  // the read transaction ends (rolls back) with `end`
  });
}

}  // namespace handeye::storage
