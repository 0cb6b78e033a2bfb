// The statements every PostgreSQL connection prepares once (the ones a batch runs per row), and
// the session bookkeeping shared by PgStore's writes and lists. Internal; include only from
// storage/pg_*.cc.
#pragma once

#include <cstdint>
#include <optional>
#include <pqxx/result>
#include <pqxx/transaction_base>
#include <string>
#include <utility>
#include <vector>

#include "storage/records.h"
#include "storage/rows.h"

namespace handeye::storage {

// Prepared statement names.
inline constexpr const char* kInsertPair = "handeye_insert_pair";
inline constexpr const char* kInsertPairs = "handeye_insert_pairs";  // a batch, from arrays
inline constexpr const char* kInsertStreamSample = "handeye_insert_stream_sample";

// (name, SQL) of every prepared statement.
std::vector<std::pair<std::string, std::string>> PgPreparedStatements();

// What a write to a session needs of its row, read under the row's lock.
struct LockedSession {
  std::int64_t seq = 0;
  std::int64_t revision = 0;
  std::int64_t pair_count = 0;
  std::int64_t solve_count = 0;
  std::int64_t pairs_revision = 0;  // the revision at which its pairs (or samples) last changed
  Intake intake = Intake::kPairs;
  std::int64_t robot_sample_count = 0;
  std::int64_t camera_sample_count = 0;
};

// Locks the session's row until the transaction ends (SELECT ... FOR UPDATE): every write to one
// session, from any daemon, runs after the one before it has committed, and sees what it wrote.
std::optional<LockedSession> LockSession(pqxx::transaction_base& tx, const std::string& id);

// Marks the session changed: one more revision, updated now. Returns the new revision; with
// `pairs_changed`, solves that read an older revision become stale (AddSolve).
std::int64_t TouchSession(pqxx::transaction_base& tx, std::int64_t seq, bool pairs_changed);

// The session's key, if there is one (for reads).
std::optional<std::int64_t> FindPgSessionSeq(pqxx::transaction_base& tx, const std::string& id);

// Up to `limit` rows of `rows` (queried with LIMIT limit + 1) read with `read`; when a further
// row exists, the cursor names the key (column `key_column`) of the last row kept.
template <typename T>
Page<T> CollectPgPage(const pqxx::result& rows, int limit, T (*read)(const pqxx::row&),
                      int key_column) {
  Page<T> page;
  for (const pqxx::row& row : rows) {
    if (static_cast<int>(page.items.size()) == limit) {
      page.next_cursor = MakeCursor(rows[limit - 1][key_column].as<std::int64_t>());
      break;
    }
    page.items.push_back(read(row));
  }
  return page;
}

}  // namespace handeye::storage
