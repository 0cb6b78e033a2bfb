// Session bookkeeping shared by the store's writes and lists: revisions, the pairs-changed mark
// (stale solves), page checks and page collection. Internal; include only from storage/*.cc.
#pragma once

#include <SQLiteCpp/Column.h>
#include <SQLiteCpp/Statement.h>

#include <cstdint>
#include <optional>
#include <string>

#include "storage/records.h"
#include "storage/rows.h"
#include "storage/status.h"

namespace handeye::storage {

class Connection;

// Marks the session changed: one more revision, updated now. Returns the new revision.
std::int64_t Touch(Connection& db, std::int64_t seq);
std::int64_t Revision(Connection& db, std::int64_t seq);
// Records that the session's pairs (or stream samples) changed at `revision`: solves that read an
// older one are stale.
void MarkPairsChanged(Connection& db, std::int64_t seq, std::int64_t revision);

Status NoSession(const std::string& id);
Status CheckPage(int limit, const std::optional<std::int64_t>& after, const std::string& cursor);

// Reads up to `limit` rows of `query` with `read`; when a further row exists, the cursor names the
// key (column `key_column`) of the last row kept.
template <typename T>
Page<T> CollectPage(SQLite::Statement& query, int limit, T (*read)(const SQLite::Statement&),
                    int key_column) {
  Page<T> page;
  std::int64_t last_key = 0;
  while (query.executeStep()) {
    if (static_cast<int>(page.items.size()) == limit) {
      page.next_cursor = MakeCursor(last_key);
      break;
    }
    page.items.push_back(read(query));
    last_key = query.getColumn(key_column).getInt64();
  }
  return page;
}

}  // namespace handeye::storage
