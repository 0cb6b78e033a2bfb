// SqliteStore: pose pairs and solves.
#include <SQLiteCpp/Statement.h>

#include <limits>
#include <string_view>
#include <unordered_map>

#include "storage/connection.h"
#include "storage/content_compare.h"
#include "storage/received_codec.h"
#include "storage/rows.h"
#include "storage/session_rows.h"
#include "storage/sqlite_store.h"
#include "storage/sqlite_store_access.h"

namespace handeye::storage {
namespace {

struct SessionCounters {
  std::int64_t seq = 0;
  std::int64_t pair_count = 0;
  std::int64_t solve_count = 0;
  std::int64_t pairs_revision = 0;  // the revision at which the pairs last changed
};

std::optional<SessionCounters> FindCounters(Connection& db, const std::string& id) {
  CachedStatement query =
      db.Prepare("SELECT seq, pair_count, solve_count, pairs_revision FROM sessions WHERE id = ?");
  query->bind(1, id);
  if (!query->executeStep()) return std::nullopt;
  return SessionCounters{query->getColumn(0).getInt64(), query->getColumn(1).getInt64(),
                         query->getColumn(2).getInt64(), query->getColumn(3).getInt64()};
}

std::vector<Repeat> FindRepeats(Connection& db, std::int64_t session_seq,
                                const std::vector<NewPair>& pairs) {
  CachedStatement lookup = db.Prepare(
      "SELECT idx, t_base_flange, t_cam_target, excluded FROM pairs "
      "WHERE session_seq = ? AND client_id = ?");
  return FindRepeats(pairs, [&](const std::string& id) -> std::optional<StoredPair> {
    lookup->reset();
    lookup->bind(1, session_seq);
    lookup->bindNoCopy(2, id);
    if (!lookup->executeStep()) return std::nullopt;
    const SQLite::Column robot = lookup->getColumn(1);
    const SQLite::Column camera = lookup->getColumn(2);
    return StoredPair{
        lookup->getColumn(0).getInt64(), DecodePose(robot.getBlob(), robot.getBytes()),
        DecodePose(camera.getBlob(), camera.getBytes()), lookup->getColumn(3).getInt() != 0};
  });
}

}  // namespace

// --- Pose pairs ----------------------------------------------------------------------------------

StoreResult<AppendOutcome> SqliteStore::AppendPairs(const std::string& session_id,
                                                    const std::vector<NewPair>& pairs) {
  StoreResult<std::vector<std::string>> encoded = EncodeBatch(pairs, "pair");
  if (!encoded.ok()) return encoded.status();
  const std::vector<std::string>& received = *encoded;  // the stored forms
  return Write("append pairs", [&](Connection& db) -> StoreResult<AppendOutcome> {
    const std::optional<SessionCounters> session = FindCounters(db, session_id);
    if (!session) return NoSession(session_id);
    const auto where = [](std::size_t i) { return "pair " + std::to_string(i) + " of the batch"; };
    // First pass, before anything is written: what each pair repeats, and whether one conflicts.
    const std::vector<Repeat> repeats = FindRepeats(db, session->seq, pairs);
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
        outcome.revision = Revision(db, session->seq);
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
    CachedStatement insert = db.Prepare(R"sql(
        INSERT INTO pairs (session_seq, idx, client_id, received, t_base_flange, t_cam_target,
          received_at_ms) VALUES (?, ?, ?, ?, ?, ?, ?))sql");
    const std::int64_t now = NowMs();
    outcome.items.reserve(pairs.size());
    std::int64_t next_index = session->pair_count;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const NewPair& pair = pairs[i];
      if (repeats[i].earlier_position) {
        outcome.items.push_back({outcome.items[*repeats[i].earlier_position].index, true});
        continue;
      }
      if (repeats[i].stored_index >= 0) {
        outcome.items.push_back({repeats[i].stored_index, true});
        continue;
      }
      const std::string robot = EncodePose(pair.T_base_flange);
      const std::string camera = EncodePose(pair.T_cam_target);
      insert->reset();
      insert->bind(1, session->seq);
      insert->bind(2, next_index);
      if (pair.client_id) {
        insert->bindNoCopy(3, *pair.client_id);
      } else {
        insert->bind(3);  // NULL
      }
      insert->bindNoCopy(4, received[i].data(), static_cast<int>(received[i].size()));
      insert->bindNoCopy(5, robot.data(), static_cast<int>(robot.size()));
      insert->bindNoCopy(6, camera.data(), static_cast<int>(camera.size()));
      insert->bind(7, now);
      try {
        insert->exec();
      } catch (const std::exception& e) {         // e.g. a constraint of the schema
        return StatusFromException(e, where(i));  // rolls the batch back
      }
      outcome.items.push_back({next_index, false});
      ++next_index;
      ++outcome.accepted;
    }
    outcome.duplicates = static_cast<int>(pairs.size()) - outcome.accepted;
    if (outcome.accepted == 0) {
      outcome.revision = Revision(db, session->seq);
      return outcome;
    }
    CachedStatement count = db.Prepare(R"sql(
        UPDATE sessions SET pair_count = ?, revision = revision + 1, updated_at_ms = ?
        WHERE seq = ? RETURNING revision)sql");
    count->bind(1, next_index);
    count->bind(2, NowMs());
    count->bind(3, session->seq);
    count->executeStep();
    outcome.revision = count->getColumn(0).getInt64();
    MarkPairsChanged(db, session->seq, outcome.revision);
    return outcome;
  });
}

StoreResult<Page<PairRecord>> SqliteStore::ListPairs(const std::string& session_id, int limit,
                                                     const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, -1);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read("list pairs", [&](Connection& db) -> StoreResult<Page<PairRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kPairColumns +
                                    " FROM pairs WHERE session_seq = ? AND idx > ? "
                                    "ORDER BY idx LIMIT ?";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *seq);
    query->bind(2, *after);
    query->bind(3, limit + 1);
    return CollectPage(*query, limit, &ReadPair, 0);
  });
}

namespace {

std::vector<PairRecord> ReadAllPairs(Connection& db, std::int64_t seq) {
  static const std::string kSql =
      std::string("SELECT ") + kPairColumns + " FROM pairs WHERE session_seq = ? ORDER BY idx";
  CachedStatement query = db.Prepare(kSql);
  query->bind(1, seq);
  std::vector<PairRecord> pairs;
  while (query->executeStep()) pairs.push_back(ReadPair(*query));
  return pairs;
}

}  // namespace

StoreResult<std::vector<PairRecord>> SqliteStore::GetPairs(const std::string& session_id) {
  return Read("get pairs", [&](Connection& db) -> StoreResult<std::vector<PairRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    return ReadAllPairs(db, *seq);
  });
}

StoreResult<SessionPairs> SqliteStore::GetSessionPairs(const std::string& session_id) {
  return Read("get session pairs", [&](Connection& db) -> StoreResult<SessionPairs> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    std::optional<Session> session = LoadSession(db, session_id);
    if (!seq || !session) return NoSession(session_id);
    return SessionPairs{std::move(*session), ReadAllPairs(db, *seq)};
  });
}

StoreResult<PairRecord> SqliteStore::SetExcluded(const std::string& session_id, std::int64_t index,
                                                 bool excluded) {
  return Write("set excluded", [&](Connection& db) -> StoreResult<PairRecord> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql =
        std::string("SELECT ") + kPairColumns + " FROM pairs WHERE session_seq = ? AND idx = ?";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *seq);
    query->bind(2, index);
    if (!query->executeStep()) {
      return Status::NotFound("session '" + session_id + "' has no pair " + std::to_string(index));
    }
    PairRecord pair = ReadPair(*query);
    if (pair.excluded == excluded) return pair;
    CachedStatement update =
        db.Prepare("UPDATE pairs SET excluded = ? WHERE session_seq = ? AND idx = ?");
    update->bind(1, excluded ? 1 : 0);
    update->bind(2, *seq);
    update->bind(3, index);
    update->exec();
    MarkPairsChanged(db, *seq, Touch(db, *seq));
    pair.excluded = excluded;
    return pair;
  });
}

// --- Solves --------------------------------------------------------------------------------------

StoreResult<SolveRecord> SqliteStore::AddSolve(const std::string& session_id,
                                               const NewSolve& solve) {
  return Write("add solve", [&](Connection& db) -> StoreResult<SolveRecord> {
    const std::optional<SessionCounters> session = FindCounters(db, session_id);
    if (!session) return NoSession(session_id);
    SolveRecord record{session->solve_count + 1, solve.trigger,          solve.method,
                       solve.options_json,       solve.calibration_json, NowMs()};
    record.read_revision = solve.read_revision.value_or(0);
    record.stale = solve.read_revision && *solve.read_revision < session->pairs_revision;
    CachedStatement insert = db.Prepare(R"sql(
        INSERT INTO solves (session_seq, number, solve_trigger, method, options, calibration,
          created_at_ms, read_revision, stale) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?))sql");
    insert->bind(1, session->seq);
    insert->bind(2, record.number);
    insert->bind(3, std::string(SolveTriggerName(record.trigger)));
    insert->bind(4, std::string(kMethodNames.Name(record.method)));
    insert->bindNoCopy(5, record.options_json);
    insert->bindNoCopy(6, record.calibration_json);
    insert->bind(7, record.created_at_ms);
    insert->bind(8, record.read_revision);
    insert->bind(9, record.stale ? 1 : 0);
    insert->exec();
    CachedStatement count = db.Prepare("UPDATE sessions SET solve_count = ? WHERE seq = ?");
    count->bind(1, record.number);
    count->bind(2, session->seq);
    count->exec();
    if (record.stale) {
      CachedStatement state = db.Prepare(R"sql(
          UPDATE sessions SET state = 'ready', state_reason = ? WHERE seq = ? AND state = 'solving')sql");
      state->bind(1, "the pairs changed while solve " + std::to_string(record.number) +
                         " ran (it read revision " + std::to_string(record.read_revision) + ")");
      state->bind(2, session->seq);
      state->exec();
    } else if (solve.new_state) {
      CachedStatement state =
          db.Prepare("UPDATE sessions SET state = ?, state_reason = ? WHERE seq = ?");
      state->bind(1, std::string(SessionStateName(*solve.new_state)));
      state->bind(2, solve.new_state_reason);
      state->bind(3, session->seq);
      state->exec();
    }
    Touch(db, session->seq);
    return record;
  });
}

Status SqliteStore::ReplaceSolveDocument(const std::string& session_id, std::int64_t number,
                                         const std::string& calibration_json) {
  return Write("replace solve document", [&](Connection& db) -> Status {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    CachedStatement update =
        db.Prepare("UPDATE solves SET calibration = ? WHERE session_seq = ? AND number = ?");
    update->bindNoCopy(1, calibration_json);
    update->bind(2, *seq);
    update->bind(3, number);
    if (update->exec() == 0) {
      return Status::NotFound("session '" + session_id + "' has no solve " +
                              std::to_string(number));
    }
    return Status::Ok();
  });
}

StoreResult<SolveRecord> SqliteStore::GetSolve(const std::string& session_id, std::int64_t number) {
  return Read("get solve", [&](Connection& db) -> StoreResult<SolveRecord> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = ? AND number = ?";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *seq);
    query->bind(2, number);
    if (!query->executeStep()) {
      return Status::NotFound("session '" + session_id + "' has no solve " +
                              std::to_string(number));
    }
    return ReadSolve(*query);
  });
}

StoreResult<Page<SolveRecord>> SqliteStore::ListSolves(const std::string& session_id, int limit,
                                                       const std::string& cursor) {
  const std::optional<std::int64_t> before =
      ParseCursor(cursor, std::numeric_limits<std::int64_t>::max());
  if (Status valid = CheckPage(limit, before, cursor); !valid.ok()) return valid;
  return Read("list solves", [&](Connection& db) -> StoreResult<Page<SolveRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = ? AND number < ? "
                                    "ORDER BY number DESC LIMIT ?";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *seq);
    query->bind(2, *before);
    query->bind(3, limit + 1);
    return CollectPage(*query, limit, &ReadSolve, 0);
  });
}

StoreResult<std::optional<SolveRecord>> SqliteStore::LatestSolve(const std::string& session_id) {
  using Latest = std::optional<SolveRecord>;
  return Read("latest solve", [&](Connection& db) -> StoreResult<Latest> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kSolveColumns +
                                    " FROM solves WHERE session_seq = ? AND stale = 0 "
                                    "ORDER BY number DESC LIMIT 1";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *seq);
    if (!query->executeStep()) return Latest();
    return Latest(ReadSolve(*query));
  });
}

// --- Verifications -------------------------------------------------------------------------------

namespace {

VerificationRecord ReadVerification(const SQLite::Statement& row) {
  VerificationRecord v;
  v.index = row.getColumn(0).getInt64();
  v.solve_number = row.getColumn(1).getInt64();
  v.received_json = ReadReceived(row.getColumn(2), "verifications.received");
  v.result_json = row.getColumn(3).getString();
  v.drifted = row.getColumn(4).getInt() != 0;
  v.created_at_ms = row.getColumn(5).getInt64();
  return v;
}

constexpr const char* kVerificationColumns =
    "idx, solve_number, received, result, drifted, created_at_ms";

}  // namespace

StoreResult<VerificationRecord> SqliteStore::AddVerification(const std::string& session_id,
                                                             const NewVerification& verification) {
  StoreResult<std::string> received = EncodeReceived(verification.received_json, "verification");
  if (!received.ok()) return received.status();
  return Write("add verification", [&](Connection& db) -> StoreResult<VerificationRecord> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    CachedStatement next =
        db.Prepare("SELECT COALESCE(MAX(idx) + 1, 0) FROM verifications WHERE session_seq = ?");
    next->bind(1, *seq);
    next->executeStep();
    VerificationRecord record{next->getColumn(0).getInt64(), verification.solve_number,
                              verification.received_json,    verification.result_json,
                              verification.drifted,          NowMs()};
    CachedStatement insert = db.Prepare(R"sql(
        INSERT INTO verifications (session_seq, idx, solve_number, received, result, drifted,
          created_at_ms) VALUES (?, ?, ?, ?, ?, ?, ?))sql");
    insert->bind(1, *seq);
    insert->bind(2, record.index);
    insert->bind(3, record.solve_number);
    insert->bindNoCopy(4, received->data(), static_cast<int>(received->size()));
    insert->bindNoCopy(5, record.result_json);
    insert->bind(6, record.drifted ? 1 : 0);
    insert->bind(7, record.created_at_ms);
    insert->exec();
    Touch(db, *seq);
    return record;
  });
}

StoreResult<Page<VerificationRecord>> SqliteStore::ListVerifications(const std::string& session_id,
                                                                     int limit,
                                                                     const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, -1);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read("list verifications", [&](Connection& db) -> StoreResult<Page<VerificationRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kVerificationColumns +
                                    " FROM verifications WHERE session_seq = ? AND idx > ? "
                                    "ORDER BY idx LIMIT ?";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *seq);
    query->bind(2, *after);
    query->bind(3, limit + 1);
    return CollectPage(*query, limit, &ReadVerification, 0);
  });
}

StoreResult<std::vector<Verdict>> SqliteStore::VerdictsOfSolve(const std::string& session_id,
                                                               std::int64_t solve_number) {
  return Read("verdicts", [&](Connection& db) -> StoreResult<std::vector<Verdict>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    CachedStatement query = db.Prepare(
        "SELECT drifted, created_at_ms FROM verifications WHERE session_seq = ? AND "
        "solve_number = ? ORDER BY idx");
    query->bind(1, *seq);
    query->bind(2, solve_number);
    std::vector<Verdict> verdicts;
    while (query->executeStep()) {
      verdicts.push_back({query->getColumn(0).getInt() != 0, query->getColumn(1).getInt64()});
    }
    return verdicts;
  });
}

StoreResult<std::vector<std::string>> SqliteStore::SessionsWithVerifications() {
  return Read("sessions with verifications",
              [&](Connection& db) -> StoreResult<std::vector<std::string>> {
                CachedStatement query = db.Prepare(kSessionsWithVerificationsQuery);
                std::vector<std::string> ids;
                while (query->executeStep()) ids.push_back(query->getColumn(0).getString());
                return ids;
              });
}

}  // namespace handeye::storage
