#include "storage/open_store.h"

#include <regex>

#include "storage/pg_store.h"

namespace handeye::storage {
namespace {

// A libpq URI with connect_timeout set (5 s unless the URI says), so that an unreachable host
// fails a call in seconds rather than after the kernel's TCP timeout.
std::string WithConnectTimeout(const std::string& uri) {
  if (uri.find("connect_timeout=") != std::string::npos) return uri;
  return uri + (uri.find('?') == std::string::npos ? "?" : "&") + "connect_timeout=5";
}

}  // namespace

bool IsPostgresUri(std::string_view db) {
  return db.rfind("postgresql://", 0) == 0 || db.rfind("postgres://", 0) == 0;
}

std::string DisplayDbName(const std::string& db) {
  if (!IsPostgresUri(db)) return db;
  static const std::regex kUserPassword(R"(^(postgres(?:ql)?://[^:/@?]*):[^@/?]*@)");
  static const std::regex kPasswordParameter(R"(([?&]password=)[^&]*)");
  std::string shown = std::regex_replace(db, kUserPassword, "$1:***@");
  return std::regex_replace(shown, kPasswordParameter, "$1***");
}

StoreResult<std::unique_ptr<Store>> OpenPostgresStore(const std::string& uri,
                                                      const StoreOptions& options) {
  auto store = std::make_unique<PgStore>(WithConnectTimeout(uri), options);
  if (Status opened = store->Open(); !opened.ok()) return opened;
  return std::unique_ptr<Store>(std::move(store));
}

StoreResult<std::unique_ptr<Store>> OpenStore(const std::string& db, const StoreOptions& options) {
  if (IsPostgresUri(db)) return OpenPostgresStore(db, options);
  return OpenSqliteStore(db, options);
}

}  // namespace handeye::storage
