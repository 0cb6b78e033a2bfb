// PgStore::Write and PgStore::Read, shared by the .cc files that implement the store. Internal;
// include only from storage/pg_*.cc.
#pragma once

#include <optional>
#include <pqxx/transaction>
#include <type_traits>
#include <utility>

#include "storage/pg_error.h"
#include "storage/pg_store.h"

namespace handeye::storage {

inline constexpr int kPgAttempts = 3;

template <typename Body>
auto PgStore::Write(std::string_view what, Body&& body) {
  using R = std::decay_t<decltype(body(std::declval<pqxx::dbtransaction&>()))>;
  std::optional<R> result;
  for (int attempt = 1;; ++attempt) {
    StoreResult<PgConnectionPool::Lease> acquired = pool_.Acquire();
    if (!acquired) return R(acquired.status());
    PgConnectionPool::Lease lease = std::move(acquired).value();
    try {
      pqxx::work tx(lease.connection());
      result.emplace(body(static_cast<pqxx::dbtransaction&>(tx)));
      if (result->ok()) tx.commit();  // else the transaction rolls back as `tx` goes
      return std::move(*result);
    } catch (const std::exception& e) {
      if (IsConnectionLost(e)) lease.MarkBroken();
      if (!IsRetryable(e) || attempt == kPgAttempts) return R(StatusFromPgException(e, what));
    }
  }
}

template <typename Body>
auto PgStore::Read(std::string_view what, Body&& body) {
  using R = std::decay_t<decltype(body(std::declval<pqxx::dbtransaction&>()))>;
  for (int attempt = 1;; ++attempt) {
    StoreResult<PgConnectionPool::Lease> acquired = pool_.Acquire();
    if (!acquired) return R(acquired.status());
    PgConnectionPool::Lease lease = std::move(acquired).value();
    try {
      pqxx::transaction<pqxx::repeatable_read, pqxx::read_only> tx(lease.connection());
      R result = body(static_cast<pqxx::dbtransaction&>(tx));
      tx.commit();
      return result;
    } catch (const std::exception& e) {
      if (IsConnectionLost(e)) lease.MarkBroken();
      if (!IsRetryable(e) || attempt == kPgAttempts) return R(StatusFromPgException(e, what));
    }
  }
}

}  // namespace handeye::storage
