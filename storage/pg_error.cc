#include "storage/pg_error.h"

#include <pqxx/except>
#include <string>

#include "storage/sqlite_error.h"  // CorruptRow, shared by both engines' row decoding

namespace handeye::storage {
namespace {

std::string Message(std::string_view what, const char* detail) {
  std::string message(what);
  std::string text(detail);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  if (const std::size_t line = text.find('\n'); line != std::string::npos) {
    text.resize(line);  // libpq's first line says it; the rest repeats the query
  }
  if (!text.empty()) message.append(": ").append(text);
  return message;
}

Status FromSqlState(const std::string& state, std::string message) {
  const std::string_view code(state);
  const std::string_view klass = code.substr(0, 2);
  if (code == "23505") return Status::Duplicate(std::move(message));
  if (klass == "23" || klass == "22" || code == "42804") return Status::Invalid(std::move(message));
  if (code == "53100") return Status::Full(std::move(message));
  if (code == "25006") return Status::ReadOnly(std::move(message));
  if (code == "XX001" || code == "XX002") return Status::Corrupt(std::move(message));
  if (klass == "08" || klass == "57") {
    return Status::Io("PostgreSQL unreachable: " + std::move(message));
  }
  return Status::Io(std::move(message));  // 53 (resources), 55P03 (lock timeout), 40, 42, ...
}

}  // namespace

Status StatusFromPgException(const std::exception& e, std::string_view what) {
  if (const auto* sql = dynamic_cast<const pqxx::sql_error*>(&e)) {
    return FromSqlState(sql->sqlstate(), Message(what, e.what()));
  }
  if (dynamic_cast<const pqxx::broken_connection*>(&e) != nullptr) {
    return Status::Io("PostgreSQL unreachable: " + Message(what, e.what()));
  }
  if (dynamic_cast<const pqxx::in_doubt_error*>(&e) != nullptr) {
    return Status::Io(Message(what,
                              "the connection was lost during COMMIT: the write may or may "
                              "not be stored (send it again: pair ids make that safe)"));
  }
  if (dynamic_cast<const CorruptRow*>(&e) != nullptr) {
    return Status::Corrupt(Message(what, e.what()));
  }
  if (dynamic_cast<const pqxx::conversion_error*>(&e) != nullptr) {
    return Status::Corrupt(Message(what, e.what()));  // a stored value of the wrong form
  }
  return Status::Io(Message(what, e.what()));
}

bool IsConnectionLost(const std::exception& e) {
  if (dynamic_cast<const pqxx::broken_connection*>(&e) != nullptr) return true;
  if (dynamic_cast<const pqxx::in_doubt_error*>(&e) != nullptr) return true;
  if (const auto* sql = dynamic_cast<const pqxx::sql_error*>(&e)) {
    const std::string& state = sql->sqlstate();
    return state.rfind("08", 0) == 0 || state.rfind("57P", 0) == 0;
  }
  return false;
}

bool IsRetryable(const std::exception& e) {
  if (dynamic_cast<const pqxx::broken_connection*>(&e) != nullptr) return true;
  if (const auto* sql = dynamic_cast<const pqxx::sql_error*>(&e)) {
    return sql->sqlstate().rfind("40", 0) == 0;
  }
  return false;
}

}  // namespace handeye::storage
