// Damage to one b-tree page of a closed SQLite database, found by name (the layout of a new
// database changes with the migrations), for the tests of what a damaged page does. A binary that
// includes it links SQLite::SQLite3.
#pragma once

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fstream>
#include <string>

namespace handeye::testing {

// The root page (1-based) of table or index `name`, from the schema; 0 when there is none.
inline int RawRootPage(const std::string& path, const std::string& name) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* query = nullptr;
  sqlite3_prepare_v2(db, "SELECT rootpage FROM sqlite_master WHERE name = ?", -1, &query, nullptr);
  sqlite3_bind_text(query, 1, name.c_str(), -1, SQLITE_TRANSIENT);
  const int page = sqlite3_step(query) == SQLITE_ROW ? sqlite3_column_int(query, 0) : 0;
  sqlite3_finalize(query);
  sqlite3_close(db);
  return page;
}

// Overwrites 2,000 bytes of the root page of `table` past its header: the schema still reads, the
// table (an interior root once it holds a few pages of rows) does not.
inline void DamageRootPage(const std::string& path, const std::string& table) {
  const int root = RawRootPage(path, table);
  ASSERT_GT(root, 1) << table;
  std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
  file.seekp(static_cast<std::streamoff>(root - 1) * 4096 + 16);
  file << std::string(2000, '\xA5');
}

}  // namespace handeye::testing
