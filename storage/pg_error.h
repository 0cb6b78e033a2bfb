// libpqxx exceptions turned into storage Status values, by SQLSTATE class. Internal.
#pragma once

#include <exception>
#include <string_view>

#include "storage/status.h"

namespace handeye::storage {

// The Status for an exception thrown while doing `what` on PostgreSQL: an unreachable server or a
// lost connection is kIo ("PostgreSQL unreachable: ..."), a malformed value or a broken constraint
// kInvalid, a duplicate key kDuplicate, a full disk kFull, a read-only transaction kReadOnly, data
// corruption kCorrupt, anything else kIo.
Status StatusFromPgException(const std::exception& e, std::string_view what);

// The connection is gone (the server stopped, the network broke): the pool replaces it.
bool IsConnectionLost(const std::exception& e);
// A write that may simply be run again: a serialization failure or a deadlock (SQLSTATE 40xxx),
// or a connection lost before the commit was sent.
bool IsRetryable(const std::exception& e);

}  // namespace handeye::storage
