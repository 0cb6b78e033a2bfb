#include "storage/sqlite_error.h"

#include <SQLiteCpp/Exception.h>
#include <sqlite3.h>

namespace handeye::storage {

Status StatusFromSqliteCode(int extended_code, std::string_view what, std::string_view detail) {
  std::string message(what);
  if (!detail.empty()) message.append(": ").append(detail);
  switch (extended_code & 0xff) {  // the primary code
    case SQLITE_FULL:
      return Status::Full(std::move(message));
    case SQLITE_READONLY:
      return Status::ReadOnly(std::move(message));
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return Status::Corrupt(std::move(message));
    case SQLITE_CONSTRAINT:
      if (extended_code == SQLITE_CONSTRAINT_UNIQUE ||
          extended_code == SQLITE_CONSTRAINT_PRIMARYKEY) {
        return Status::Duplicate(std::move(message));
      }
      return Status::Invalid(std::move(message));
    case SQLITE_TOOBIG:
    case SQLITE_MISMATCH:
    case SQLITE_RANGE:
      return Status::Invalid(std::move(message));
    default:  // CANTOPEN, IOERR, PERM, BUSY, LOCKED, NOMEM, PROTOCOL, ...
      return Status::Io(std::move(message));
  }
}

Status StatusFromException(const std::exception& e, std::string_view what) {
  if (const auto* sqlite = dynamic_cast<const SQLite::Exception*>(&e)) {
    const int extended = sqlite->getExtendedErrorCode();  // -1 when SQLiteCpp raised it itself
    return StatusFromSqliteCode(extended >= 0 ? extended : sqlite->getErrorCode(), what,
                                sqlite->what());
  }
  if (dynamic_cast<const CorruptRow*>(&e) != nullptr) {
    return Status::Corrupt(std::string(what) + ": " + e.what());
  }
  return Status::Io(std::string(what) + ": " + e.what());
}

}  // namespace handeye::storage
