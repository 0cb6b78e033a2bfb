// PgStore: pose pairs, solves and verifications. Each write locks the session's row first
// (storage/pg_statements.h LockSession); the batch rules are SQLite's (storage/sqlite_pairs.cc).
#include <limits>
#include <map>
#include <pqxx/transaction>
#include <string_view>
#include <unordered_map>

#include "storage/content_compare.h"
#include "storage/pg_rows.h"
#include "storage/pg_statements.h"
#include "storage/pg_store.h"
#include "storage/pg_store_access.h"
#include "storage/received_codec.h"
#include "storage/rows.h"
#include "storage/session_rows.h"

namespace handeye::storage {
namespace {

// The stored pairs holding the batch's client ids, in one query.
std::unordered_map<std::string, StoredPair> StoredPairsWithIds(pqxx::transaction_base& tx,
                                                               std::int64_t seq,
                                                               const std::vector<NewPair>& pairs) {
  std::vector<std::string> ids;
  for (const NewPair& pair : pairs) {
    if (pair.client_id) ids.push_back(*pair.client_id);
  }
  std::unordered_map<std::string, StoredPair> stored;
  if (ids.empty()) return stored;
  const pqxx::result rows = tx.exec_params(R"sql(
      SELECT client_id, idx, t_base_flange, t_cam_target, excluded FROM pairs
      WHERE session_seq = $1 AND client_id = ANY($2::text[]))sql",
                                           seq, PgTextArray(ids));
  for (const pqxx::row& row : rows) {
    stored.emplace(row[0].as<std::string>(),
                   StoredPair{row[1].as<std::int64_t>(), ReadPgPose(row[2]), ReadPgPose(row[3]),
                              row[4].as<bool>()});
  }
  return stored;
}

std::vector<Repeat> FindRepeats(pqxx::transaction_base& tx, std::int64_t seq,
                                const std::vector<NewPair>& pairs) {
  const std::unordered_map<std::string, StoredPair> stored = StoredPairsWithIds(tx, seq, pairs);
  return FindRepeats(pairs, [&](const std::string& id) -> std::optional<StoredPair> {
    const auto found = stored.find(id);
    if (found == stored.end()) return std::nullopt;
    return found->second;
  });
}

std::vector<PairRecord> ReadAllPairs(pqxx::transaction_base& tx, std::int64_t seq) {
  static const std::string kSql =
      std::string("SELECT ") + kPairColumns + " FROM pairs WHERE session_seq = $1 ORDER BY idx";
  const pqxx::result rows = tx.exec_params(kSql, seq);
  std::vector<PairRecord> pairs;
  pairs.reserve(rows.size());
  for (const pqxx::row& row : rows) pairs.push_back(ReadPgPair(row));
  return pairs;
}

// Batches of at least this many new pairs are stored by one statement (one round trip instead of
// one per pair); smaller ones row by row, which costs no savepoint.
constexpr std::size_t kBulkInsertRows = 8;

// Stores pairs[fresh[k]] at index outcome.items[fresh[k]].index, its received_json as
// received[fresh[k]] (the stored form). A failure names its pair: a failed bulk statement is rolled
// back to its savepoint and the pairs are stored one by one to find it.
Status InsertPairs(pqxx::transaction_base& tx, std::int64_t seq, const std::vector<NewPair>& pairs,
                   const std::vector<std::string>& received_forms,
                   const std::vector<std::size_t>& fresh, const AppendOutcome& outcome,
                   std::int64_t now) {
  if (fresh.size() >= kBulkInsertRows) {
    std::vector<std::string> indices, client_ids, received, robots, cameras;
    std::vector<bool> has_id;
    for (const std::size_t i : fresh) {
      indices.push_back(std::to_string(outcome.items[i].index));
      has_id.push_back(pairs[i].client_id.has_value());
      client_ids.push_back(pairs[i].client_id.value_or(""));
      received.push_back(PgByteaText(received_forms[i]));
      robots.push_back(PgByteaText(pairs[i].T_base_flange));
      cameras.push_back(PgByteaText(pairs[i].T_cam_target));
    }
    tx.exec("SAVEPOINT handeye_bulk_pairs");
    try {
      tx.exec_prepared(kInsertPairs, seq, "{" + Join(indices) + "}",
                       PgTextArray(client_ids, has_id), PgTextArray(received), PgTextArray(robots),
                       PgTextArray(cameras), now);
      tx.exec("RELEASE SAVEPOINT handeye_bulk_pairs");
      return Status::Ok();
    } catch (const pqxx::sql_error&) {  // row by row says which pair it was
      tx.exec("ROLLBACK TO SAVEPOINT handeye_bulk_pairs");
    }
  }
  for (const std::size_t i : fresh) {
    const NewPair& pair = pairs[i];
    try {
      tx.exec_prepared(kInsertPair, seq, outcome.items[i].index,
                       pair.client_id ? pair.client_id->c_str() : nullptr,
                       PgBytes(received_forms[i]), PgPose(pair.T_base_flange),
                       PgPose(pair.T_cam_target), now);
    } catch (const pqxx::sql_error& e) {  // e.g. a constraint of the schema
      return StatusFromPgException(e, "pair " + std::to_string(i) + " of the batch");
    }
  }
  return Status::Ok();
}
}  // namespace

// --- Pose pairs ----------------------------------------------------------------------------------

StoreResult<AppendOutcome> PgStore::AppendPairs(const std::string& session_id,
                                                const std::vector<NewPair>& pairs) {
  StoreResult<std::vector<std::string>> encoded = EncodeBatch(pairs, "pair");
  if (!encoded.ok()) return encoded.status();
  const std::vector<std::string>& received = *encoded;  // the stored forms
  return Write("append pairs", [&](pqxx::dbtransaction& tx) -> StoreResult<AppendOutcome> {
    const std::optional<LockedSession> session = LockSession(tx, session_id);
    if (!session) return NoSession(session_id);
    const auto where = [](std::size_t i) { return "pair " + std::to_string(i) + " of the batch"; };
    // First pass, before anything is written: what each pair repeats, and whether one conflicts.
    const std::vector<Repeat> repeats = FindRepeats(tx, session->seq, pairs);
    AppendOutcome outcome;
    std::int64_t fresh = 0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const NewPair& pair = pairs[i];
      if (!pair.T_base_flange.matrix().allFinite() || !pair.T_cam_target.matrix().allFinite()) {
        return Status::Invalid(where(i) + ": pose has a non-finite entry");
      }
      if (pair.client_id && pair.client_id->size() > kMaxClientIdBytes) {
        return Status::Invalid(where(i) + ": id of " + std::to_string(pair.client_id->size()) +
                               " bytes, at most " + std::to_string(kMaxClientIdBytes));
      }
      if (repeats[i].conflict) {
        outcome.conflict = repeats[i].conflict;
        outcome.revision = session->revision;
        return outcome;  // nothing written
      }
      if (repeats[i].stored_index < 0 && !repeats[i].earlier_position) ++fresh;
    }
    const std::int64_t limit = options_.max_pairs_per_session;
    if (limit > 0 && session->pair_count + fresh > limit) {
      return Status::SessionFull(
          "session '" + session_id + "' holds " + std::to_string(session->pair_count) +
          " pairs: " + std::to_string(fresh) + " more would pass the limit of " +
          std::to_string(limit) + " (max_pairs_per_session)");
    }
    const std::int64_t now = NowMs();
    outcome.items.reserve(pairs.size());
    std::int64_t next_index = session->pair_count;
    std::vector<std::size_t> fresh_positions;  // the pairs to store, in order
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      if (repeats[i].earlier_position) {
        outcome.items.push_back({outcome.items[*repeats[i].earlier_position].index, true});
        continue;
      }
      if (repeats[i].stored_index >= 0) {
        outcome.items.push_back({repeats[i].stored_index, true});
        continue;
      }
      fresh_positions.push_back(i);
      outcome.items.push_back({next_index, false});
      ++next_index;
      ++outcome.accepted;
    }
    if (Status inserted =
            InsertPairs(tx, session->seq, pairs, received, fresh_positions, outcome, now);
        !inserted.ok()) {
      return inserted;  // rolls the batch back
    }
    outcome.duplicates = static_cast<int>(pairs.size()) - outcome.accepted;
    if (outcome.accepted == 0) {
      outcome.revision = session->revision;
      return outcome;
    }
    // The count and the revision in one statement: a batch is a write to the session.
    outcome.revision = tx.exec_params1(R"sql(
        UPDATE sessions SET pair_count = $1, revision = revision + 1, pairs_revision = revision + 1,
          updated_at_ms = $2 WHERE seq = $3 RETURNING revision)sql",
                                       next_index, now, session->seq)[0]
                           .as<std::int64_t>();
    return outcome;
  });
}

StoreResult<Page<PairRecord>> PgStore::ListPairs(const std::string& session_id, int limit,
                                                 const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, -1);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read("list pairs", [&](pqxx::dbtransaction& tx) -> StoreResult<Page<PairRecord>> {
    const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kPairColumns +
                                    " FROM pairs WHERE session_seq = $1 AND idx > $2 "
                                    "ORDER BY idx LIMIT $3";
    return CollectPgPage<PairRecord>(tx.exec_params(kSql, *seq, *after, limit + 1), limit,
                                     &ReadPgPair, 0);
  });
}

StoreResult<std::vector<PairRecord>> PgStore::GetPairs(const std::string& session_id) {
  return Read("get pairs", [&](pqxx::dbtransaction& tx) -> StoreResult<std::vector<PairRecord>> {
    const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
    if (!seq) return NoSession(session_id);
    return ReadAllPairs(tx, *seq);
  });
}

StoreResult<SessionPairs> PgStore::GetSessionPairs(const std::string& session_id) {
  return Read("get session pairs", [&](pqxx::dbtransaction& tx) -> StoreResult<SessionPairs> {
    static const std::string kSql =
        std::string("SELECT ") + kSessionColumns + ", seq FROM sessions WHERE id = $1";
    const pqxx::result rows = tx.exec_params(kSql, session_id);
    if (rows.empty()) return NoSession(session_id);
    return SessionPairs{ReadPgSession(rows[0]), ReadAllPairs(tx, rows[0][23].as<std::int64_t>())};
  });
}

StoreResult<PairRecord> PgStore::SetExcluded(const std::string& session_id, std::int64_t index,
                                             bool excluded) {
  return Write("set excluded", [&](pqxx::dbtransaction& tx) -> StoreResult<PairRecord> {
    const std::optional<LockedSession> session = LockSession(tx, session_id);
    if (!session) return NoSession(session_id);
    static const std::string kSql =
        std::string("SELECT ") + kPairColumns + " FROM pairs WHERE session_seq = $1 AND idx = $2";
    const pqxx::result rows = tx.exec_params(kSql, session->seq, index);
    if (rows.empty()) {
      return Status::NotFound("session '" + session_id + "' has no pair " + std::to_string(index));
    }
    PairRecord pair = ReadPgPair(rows[0]);
    if (pair.excluded == excluded) return pair;
    tx.exec_params("UPDATE pairs SET excluded = $1 WHERE session_seq = $2 AND idx = $3", excluded,
                   session->seq, index);
    TouchSession(tx, session->seq, /*pairs_changed=*/true);
    pair.excluded = excluded;
    return pair;
  });
}

// --- Solves --------------------------------------------------------------------------------------

StoreResult<SolveRecord> PgStore::AddSolve(const std::string& session_id, const NewSolve& solve) {
  return Write("add solve", [&](pqxx::dbtransaction& tx) -> StoreResult<SolveRecord> {
    const std::optional<LockedSession> session = LockSession(tx, session_id);
    if (!session) return NoSession(session_id);
    SolveRecord record{session->solve_count + 1, solve.trigger,          solve.method,
                       solve.options_json,       solve.calibration_json, NowMs()};
    record.read_revision = solve.read_revision.value_or(0);
    // Checked under the session's lock: no batch of any daemon can come between.
    record.stale = solve.read_revision && *solve.read_revision < session->pairs_revision;
    tx.exec_params(R"sql(
        INSERT INTO solves (session_seq, number, solve_trigger, method, options, calibration,
          created_at_ms, read_revision, stale) VALUES ($1, $2, $3, $4, $5, $6, $7, $8, $9))sql",
                   session->seq, record.number, std::string(SolveTriggerName(record.trigger)),
                   std::string(kMethodNames.Name(record.method)), record.options_json,
                   record.calibration_json, record.created_at_ms, record.read_revision,
                   record.stale);
    tx.exec_params("UPDATE sessions SET solve_count = $1 WHERE seq = $2", record.number,
                   session->seq);
    if (record.stale) {
      tx.exec_params(
          "UPDATE sessions SET state = 'ready', state_reason = $1 WHERE seq = $2 AND state = "
          "'solving'",
          "the pairs changed while solve " + std::to_string(record.number) +
              " ran (it read revision " + std::to_string(record.read_revision) + ")",
          session->seq);
    } else if (solve.new_state) {
      tx.exec_params("UPDATE sessions SET state = $1, state_reason = $2 WHERE seq = $3",
                     std::string(SessionStateName(*solve.new_state)), solve.new_state_reason,
                     session->seq);
    }
    TouchSession(tx, session->seq, /*pairs_changed=*/false);
    return record;
  });
}

Status PgStore::ReplaceSolveDocument(const std::string& session_id, std::int64_t number,
                                     const std::string& calibration_json) {
  return Write("replace solve document", [&](pqxx::dbtransaction& tx) -> Status {
    const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
    if (!seq) return NoSession(session_id);
    const pqxx::result updated =
        tx.exec_params("UPDATE solves SET calibration = $1 WHERE session_seq = $2 AND number = $3",
                       calibration_json, *seq, number);
    if (updated.affected_rows() == 0) {
      return Status::NotFound("session '" + session_id + "' has no solve " +
                              std::to_string(number));
    }
    return Status::Ok();
  });
}

StoreResult<SolveRecord> PgStore::GetSolve(const std::string& session_id, std::int64_t number) {
  return Read("get solve", [&](pqxx::dbtransaction& tx) -> StoreResult<SolveRecord> {
    const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = $1 AND number = $2";
    const pqxx::result rows = tx.exec_params(kSql, *seq, number);
    if (rows.empty()) {
      return Status::NotFound("session '" + session_id + "' has no solve " +
                              std::to_string(number));
    }
    return ReadPgSolve(rows[0]);
  });
}

StoreResult<Page<SolveRecord>> PgStore::ListSolves(const std::string& session_id, int limit,
                                                   const std::string& cursor) {
  const std::optional<std::int64_t> before =
      ParseCursor(cursor, std::numeric_limits<std::int64_t>::max());
  if (Status valid = CheckPage(limit, before, cursor); !valid.ok()) return valid;
  return Read("list solves", [&](pqxx::dbtransaction& tx) -> StoreResult<Page<SolveRecord>> {
    const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = $1 AND number < $2 "
                                    "ORDER BY number DESC LIMIT $3";
    return CollectPgPage<SolveRecord>(tx.exec_params(kSql, *seq, *before, limit + 1), limit,
                                      &ReadPgSolve, 0);
  });
}

StoreResult<std::optional<SolveRecord>> PgStore::LatestSolve(const std::string& session_id) {
  using Latest = std::optional<SolveRecord>;
  return Read("latest solve", [&](pqxx::dbtransaction& tx) -> StoreResult<Latest> {
    const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = $1 AND NOT stale "
                                    "ORDER BY number DESC LIMIT 1";
    const pqxx::result rows = tx.exec_params(kSql, *seq);
    if (rows.empty()) return Latest();
    return Latest(ReadPgSolve(rows[0]));
  });
}

// --- Verifications -------------------------------------------------------------------------------

StoreResult<VerificationRecord> PgStore::AddVerification(const std::string& session_id,
                                                         const NewVerification& verification) {
  StoreResult<std::string> received = EncodeReceived(verification.received_json, "verification");
  if (!received.ok()) return received.status();
  return Write("add verification", [&](pqxx::dbtransaction& tx) -> StoreResult<VerificationRecord> {
    const std::optional<LockedSession> session = LockSession(tx, session_id);
    if (!session) return NoSession(session_id);
    // Dense under the session's lock.
    const pqxx::row next = tx.exec_params1(
        "SELECT COALESCE(MAX(idx) + 1, 0) FROM verifications WHERE session_seq = $1", session->seq);
    VerificationRecord record{next[0].as<std::int64_t>(), verification.solve_number,
                              verification.received_json, verification.result_json,
                              verification.drifted,       NowMs()};
    tx.exec_params(R"sql(
        INSERT INTO verifications (session_seq, idx, solve_number, received, result, drifted,
          created_at_ms) VALUES ($1, $2, $3, $4, $5, $6, $7))sql",
                   session->seq, record.index, record.solve_number, PgBytes(*received),
                   record.result_json, record.drifted, record.created_at_ms);
    TouchSession(tx, session->seq, /*pairs_changed=*/false);
    return record;
  });
}

StoreResult<Page<VerificationRecord>> PgStore::ListVerifications(const std::string& session_id,
                                                                 int limit,
                                                                 const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, -1);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read("list verifications",
              [&](pqxx::dbtransaction& tx) -> StoreResult<Page<VerificationRecord>> {
                const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
                if (!seq) return NoSession(session_id);
                static const std::string kSql =
                    std::string("SELECT ") + kPgVerificationColumns +
                    " FROM verifications WHERE session_seq = $1 AND idx > $2 ORDER BY idx LIMIT $3";
                return CollectPgPage<VerificationRecord>(
                    tx.exec_params(kSql, *seq, *after, limit + 1), limit, &ReadPgVerification, 0);
              });
}

StoreResult<std::vector<Verdict>> PgStore::VerdictsOfSolve(const std::string& session_id,
                                                           std::int64_t solve_number) {
  return Read("verdicts", [&](pqxx::dbtransaction& tx) -> StoreResult<std::vector<Verdict>> {
    const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
    if (!seq) return NoSession(session_id);
    const pqxx::result rows = tx.exec_params(
        "SELECT drifted, created_at_ms FROM verifications WHERE session_seq = $1 AND "
        "solve_number = $2 ORDER BY idx",
        *seq, solve_number);
    std::vector<Verdict> verdicts;
    for (const pqxx::row& row : rows) {
      verdicts.push_back({row[0].as<bool>(), row[1].as<std::int64_t>()});
    }
    return verdicts;
  });
}

StoreResult<std::vector<std::string>> PgStore::SessionsWithVerifications() {
  return Read("sessions with verifications",
              [&](pqxx::dbtransaction& tx) -> StoreResult<std::vector<std::string>> {
                const pqxx::result rows = tx.exec(kSessionsWithVerificationsQuery);
                std::vector<std::string> ids;
                ids.reserve(rows.size());
                for (const pqxx::row& row : rows) ids.push_back(row[0].as<std::string>());
                return ids;
              });
}

}  // namespace handeye::storage
