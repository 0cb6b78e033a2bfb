// SqliteStore: pose pairs and solves.
#include <SQLiteCpp/Statement.h>

#include <limits>
#include <unordered_map>

#include "storage/rows.h"
#include "storage/sqlite_store.h"
#include "storage/sqlite_store_access.h"

namespace handeye::storage {
namespace {

struct SessionCounters {
  std::int64_t seq = 0;
  std::int64_t pair_count = 0;
  std::int64_t solve_count = 0;
};

std::optional<SessionCounters> FindCounters(SQLite::Database& db, const std::string& id) {
  SQLite::Statement query(db, "SELECT seq, pair_count, solve_count FROM sessions WHERE id = ?");
  query.bind(1, id);
  if (!query.executeStep()) return std::nullopt;
  return SessionCounters{query.getColumn(0).getInt64(), query.getColumn(1).getInt64(),
                         query.getColumn(2).getInt64()};
}

// Marks the session changed: one more revision, updated now. Returns the new revision.
std::int64_t Touch(SQLite::Database& db, std::int64_t seq) {
  SQLite::Statement update(db, R"sql(
      UPDATE sessions SET revision = revision + 1, updated_at_ms = ? WHERE seq = ?
      RETURNING revision)sql");
  update.bind(1, NowMs());
  update.bind(2, seq);
  update.executeStep();
  return update.getColumn(0).getInt64();
}

std::int64_t Revision(SQLite::Database& db, std::int64_t seq) {
  SQLite::Statement query(db, "SELECT revision FROM sessions WHERE seq = ?");
  query.bind(1, seq);
  query.executeStep();
  return query.getColumn(0).getInt64();
}

Status NoSession(const std::string& id) { return Status::NotFound("no session '" + id + "'"); }

Status CheckPage(int limit, const std::optional<std::int64_t>& after, const std::string& cursor) {
  if (!after) return Status::Invalid("malformed cursor '" + cursor + "'");
  if (limit < 1 || limit > kMaxPageSize) return Status::Invalid("limit out of [1, 1000]");
  return Status::Ok();
}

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

}  // namespace

// --- Pose pairs ----------------------------------------------------------------------------------

StoreResult<AppendOutcome> SqliteStore::AppendPairs(const std::string& session_id,
                                                    const std::vector<NewPair>& pairs) {
  return Write("append pairs", [&](SQLite::Database& db) -> StoreResult<AppendOutcome> {
    const std::optional<SessionCounters> session = FindCounters(db, session_id);
    if (!session) return NoSession(session_id);
    SQLite::Statement lookup(db, "SELECT idx FROM pairs WHERE session_seq = ? AND client_id = ?");
    SQLite::Statement insert(db, R"sql(
        INSERT INTO pairs (session_seq, idx, client_id, received, t_base_flange, t_cam_target,
          received_at_ms) VALUES (?, ?, ?, ?, ?, ?, ?))sql");
    const std::int64_t now = NowMs();
    std::unordered_map<std::string, std::int64_t> batch_ids;  // client id -> index in this batch
    AppendOutcome outcome;
    std::int64_t next_index = session->pair_count;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const NewPair& pair = pairs[i];
      const std::string where = "pair " + std::to_string(i) + " of the batch";
      if (pair.client_id) {
        if (auto seen = batch_ids.find(*pair.client_id); seen != batch_ids.end()) {
          outcome.items.push_back({seen->second, true});
          continue;
        }
        lookup.reset();
        lookup.bind(1, session->seq);
        lookup.bind(2, *pair.client_id);
        if (lookup.executeStep()) {
          outcome.items.push_back({lookup.getColumn(0).getInt64(), true});
          continue;
        }
      }
      if (!pair.T_base_flange.matrix().allFinite() || !pair.T_cam_target.matrix().allFinite()) {
        return Status::Invalid(where + ": pose has a non-finite entry");  // rolls the batch back
      }
      const std::string robot = EncodePose(pair.T_base_flange);
      const std::string camera = EncodePose(pair.T_cam_target);
      insert.reset();
      insert.bind(1, session->seq);
      insert.bind(2, next_index);
      if (pair.client_id) {
        insert.bind(3, *pair.client_id);
      } else {
        insert.bind(3);  // NULL
      }
      insert.bindNoCopy(4, pair.received_json);
      insert.bindNoCopy(5, robot.data(), static_cast<int>(robot.size()));
      insert.bindNoCopy(6, camera.data(), static_cast<int>(camera.size()));
      insert.bind(7, now);
      try {
        insert.exec();
      } catch (const std::exception& e) {  // e.g. received_json is not a JSON object
        return StatusFromException(e, where);
      }
      if (pair.client_id) batch_ids.emplace(*pair.client_id, next_index);
      outcome.items.push_back({next_index, false});
      ++next_index;
      ++outcome.accepted;
    }
    outcome.duplicates = static_cast<int>(pairs.size()) - outcome.accepted;
    if (outcome.accepted == 0) {
      outcome.revision = Revision(db, session->seq);
      return outcome;
    }
    SQLite::Statement count(db, "UPDATE sessions SET pair_count = ? WHERE seq = ?");
    count.bind(1, next_index);
    count.bind(2, session->seq);
    count.exec();
    outcome.revision = Touch(db, session->seq);
    return outcome;
  });
}

StoreResult<Page<PairRecord>> SqliteStore::ListPairs(const std::string& session_id, int limit,
                                                     const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, -1);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read("list pairs", [&](SQLite::Database& db) -> StoreResult<Page<PairRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    SQLite::Statement query(db, std::string("SELECT ") + kPairColumns +
                                    " FROM pairs WHERE session_seq = ? AND idx > ? "
                                    "ORDER BY idx LIMIT ?");
    query.bind(1, *seq);
    query.bind(2, *after);
    query.bind(3, limit + 1);
    return CollectPage(query, limit, &ReadPair, 0);
  });
}

StoreResult<std::vector<PairRecord>> SqliteStore::GetPairs(const std::string& session_id) {
  return Read("get pairs", [&](SQLite::Database& db) -> StoreResult<std::vector<PairRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    SQLite::Statement query(db, std::string("SELECT ") + kPairColumns +
                                    " FROM pairs WHERE session_seq = ? ORDER BY idx");
    query.bind(1, *seq);
    std::vector<PairRecord> pairs;
    while (query.executeStep()) pairs.push_back(ReadPair(query));
    return pairs;
  });
}

StoreResult<PairRecord> SqliteStore::SetExcluded(const std::string& session_id, std::int64_t index,
                                                 bool excluded) {
  return Write("set excluded", [&](SQLite::Database& db) -> StoreResult<PairRecord> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    SQLite::Statement query(db, std::string("SELECT ") + kPairColumns +
                                    " FROM pairs WHERE session_seq = ? AND idx = ?");
    query.bind(1, *seq);
    query.bind(2, index);
    if (!query.executeStep()) {
      return Status::NotFound("session '" + session_id + "' has no pair " + std::to_string(index));
    }
    PairRecord pair = ReadPair(query);
    if (pair.excluded == excluded) return pair;
    SQLite::Statement update(db, "UPDATE pairs SET excluded = ? WHERE session_seq = ? AND idx = ?");
    update.bind(1, excluded ? 1 : 0);
    update.bind(2, *seq);
    update.bind(3, index);
    update.exec();
    Touch(db, *seq);
    pair.excluded = excluded;
    return pair;
  });
}

// --- Solves --------------------------------------------------------------------------------------

StoreResult<SolveRecord> SqliteStore::AddSolve(const std::string& session_id,
                                               const NewSolve& solve) {
  return Write("add solve", [&](SQLite::Database& db) -> StoreResult<SolveRecord> {
    const std::optional<SessionCounters> session = FindCounters(db, session_id);
    if (!session) return NoSession(session_id);
    SolveRecord record{session->solve_count + 1, solve.trigger,          solve.method,
                       solve.options_json,       solve.calibration_json, NowMs()};
    SQLite::Statement insert(db, R"sql(
        INSERT INTO solves (session_seq, number, solve_trigger, method, options, calibration,
          created_at_ms) VALUES (?, ?, ?, ?, ?, ?, ?))sql");
    insert.bind(1, session->seq);
    insert.bind(2, record.number);
    insert.bind(3, std::string(SolveTriggerName(record.trigger)));
    insert.bindNoCopy(4, record.method);
    insert.bindNoCopy(5, record.options_json);
    insert.bindNoCopy(6, record.calibration_json);
    insert.bind(7, record.created_at_ms);
    insert.exec();
    SQLite::Statement count(db, "UPDATE sessions SET solve_count = ? WHERE seq = ?");
    count.bind(1, record.number);
    count.bind(2, session->seq);
    count.exec();
    if (solve.new_state) {
      SQLite::Statement state(db, "UPDATE sessions SET state = ?, state_reason = ? WHERE seq = ?");
      state.bind(1, std::string(SessionStateName(*solve.new_state)));
      state.bind(2, solve.new_state_reason);
      state.bind(3, session->seq);
      state.exec();
    }
    Touch(db, session->seq);
    return record;
  });
}

StoreResult<SolveRecord> SqliteStore::GetSolve(const std::string& session_id, std::int64_t number) {
  return Read("get solve", [&](SQLite::Database& db) -> StoreResult<SolveRecord> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    SQLite::Statement query(db, std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = ? AND number = ?");
    query.bind(1, *seq);
    query.bind(2, number);
    if (!query.executeStep()) {
      return Status::NotFound("session '" + session_id + "' has no solve " +
                              std::to_string(number));
    }
    return ReadSolve(query);
  });
}

StoreResult<Page<SolveRecord>> SqliteStore::ListSolves(const std::string& session_id, int limit,
                                                       const std::string& cursor) {
  const std::optional<std::int64_t> before =
      ParseCursor(cursor, std::numeric_limits<std::int64_t>::max());
  if (Status valid = CheckPage(limit, before, cursor); !valid.ok()) return valid;
  return Read("list solves", [&](SQLite::Database& db) -> StoreResult<Page<SolveRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    SQLite::Statement query(db, std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = ? AND number < ? "
                                    "ORDER BY number DESC LIMIT ?");
    query.bind(1, *seq);
    query.bind(2, *before);
    query.bind(3, limit + 1);
    return CollectPage(query, limit, &ReadSolve, 0);
  });
}

StoreResult<std::optional<SolveRecord>> SqliteStore::LatestSolve(const std::string& session_id) {
  using Latest = std::optional<SolveRecord>;
  return Read("latest solve", [&](SQLite::Database& db) -> StoreResult<Latest> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    SQLite::Statement query(db, std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = ? "
                                    "ORDER BY number DESC LIMIT 1");
    query.bind(1, *seq);
    if (!query.executeStep()) return Latest();
    return Latest(ReadSolve(query));
  });
}

}  // namespace handeye::storage
