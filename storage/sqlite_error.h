// SQLite result codes and SQLiteCpp exceptions turned into storage Status values. Internal.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>

#include "storage/status.h"

namespace handeye::storage {

// A stored row that cannot be decoded (an unknown enum name, a pose blob of the wrong size).
class CorruptRow : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The Status for an (extended) SQLite result code; `what` says what was being done.
Status StatusFromSqliteCode(int extended_code, std::string_view what, std::string_view detail);

// The Status for an exception thrown while doing `what` (SQLite::Exception, CorruptRow, other).
Status StatusFromException(const std::exception& e, std::string_view what);

// Runs `body` (returning a Status or a StoreResult) and turns any exception into its Status, so
// that none leaves the store.
template <typename Body>
auto Guarded(std::string_view what, Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const std::exception& e) {
    return StatusFromException(e, what);
  }
}

}  // namespace handeye::storage
