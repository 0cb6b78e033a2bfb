// PgStore: the timed samples of stream sessions (issue 16), under the session's row lock; the
// batch rules are SQLite's (storage/sqlite_streams.cc).
#include <cmath>
#include <map>
#include <pqxx/transaction>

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

struct StoredSample {
  std::int64_t index = 0;
  Pose pose;
};

// The stored samples of `stream` at the batch's times, in one query.
std::map<double, StoredSample> StoredSamplesAt(pqxx::transaction_base& tx, std::int64_t seq,
                                               const std::string& stream,
                                               const std::vector<NewStreamSample>& samples) {
  std::vector<double> times;
  times.reserve(samples.size());
  for (const NewStreamSample& sample : samples) times.push_back(sample.t_s);
  std::map<double, StoredSample> stored;
  if (times.empty()) return stored;
  const pqxx::result rows = tx.exec_params(R"sql(
      SELECT t, idx, pose FROM stream_samples
      WHERE session_seq = $1 AND stream = $2 AND t = ANY($3::float8[]))sql",
                                           seq, stream, PgDoubleArray(times));
  for (const pqxx::row& row : rows) {
    stored.emplace(row[0].as<double>(),
                   StoredSample{row[1].as<std::int64_t>(), ReadPgPose(row[2])});
  }
  return stored;
}

std::vector<StreamSampleRecord> ReadStream(pqxx::transaction_base& tx, std::int64_t seq,
                                           StreamKind stream) {
  static const std::string kSql = std::string("SELECT ") + kStreamSampleColumns +
                                  " FROM stream_samples WHERE session_seq = $1 AND stream = $2 "
                                  "ORDER BY t";
  const pqxx::result rows = tx.exec_params(kSql, seq, std::string(StreamKindName(stream)));
  std::vector<StreamSampleRecord> samples;
  samples.reserve(rows.size());
  for (const pqxx::row& row : rows) samples.push_back(ReadPgStreamSample(row));
  return samples;
}

}  // namespace

StoreResult<AppendOutcome> PgStore::AppendStreamSamples(
    const std::string& session_id, StreamKind stream, const std::vector<NewStreamSample>& samples) {
  StoreResult<std::vector<std::string>> encoded = EncodeBatch(samples, "sample");
  if (!encoded.ok()) return encoded.status();
  const std::vector<std::string>& received = *encoded;  // the stored forms
  return Write("append stream samples", [&](pqxx::dbtransaction& tx) -> StoreResult<AppendOutcome> {
    const std::optional<LockedSession> session = LockSession(tx, session_id);
    if (!session) return NoSession(session_id);
    if (Status checked = CheckStreamBatch(session_id, session->intake, samples); !checked.ok()) {
      return checked;
    }
    const std::string name(StreamKindName(stream));
    const auto where = [](std::size_t i) {
      return "sample " + std::to_string(i) + " of the batch";
    };
    const std::map<double, StoredSample> stored = StoredSamplesAt(tx, session->seq, name, samples);
    AppendOutcome outcome;
    outcome.items.resize(samples.size());
    std::map<double, std::size_t> first;  // time -> first position in the batch
    const std::int64_t stored_before =
        stream == StreamKind::kRobot ? session->robot_sample_count : session->camera_sample_count;
    std::int64_t next_index = stored_before;
    std::vector<std::size_t> fresh;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const NewStreamSample& sample = samples[i];
      if (auto seen = first.find(sample.t_s); seen != first.end()) {
        if (!SamePose(sample.pose, samples[seen->second].pose)) {
          outcome.items.clear();
          outcome.conflict = PairConflict{i, TimeText(sample.t_s), -1, seen->second,
                                          "sample " + std::to_string(seen->second) +
                                              " of the batch has this time with another pose"};
          outcome.revision = session->revision;
          return outcome;
        }
        outcome.items[i] = {outcome.items[seen->second].index, true};
        continue;
      }
      first.emplace(sample.t_s, i);
      if (auto match = stored.find(sample.t_s); match != stored.end()) {
        const StoredSample& existing = match->second;
        if (!SamePose(sample.pose, existing.pose)) {
          outcome.items.clear();
          outcome.conflict =
              PairConflict{i, TimeText(sample.t_s), existing.index, 0,
                           "stored " + name + " sample " + std::to_string(existing.index) +
                               " has this time with another pose (matrices differ by up to " +
                               std::to_string(LargestDifference(sample.pose, existing.pose)) + ")"};
          outcome.revision = session->revision;
          return outcome;
        }
        outcome.items[i] = {existing.index, true};
        continue;
      }
      outcome.items[i] = {next_index++, false};
      fresh.push_back(i);
    }
    const std::int64_t limit = options_.max_samples_per_stream;
    if (limit > 0 && next_index > limit) {
      return Status::SessionFull(
          "the " + name + " stream of session '" + session_id + "' holds " +
          std::to_string(stored_before) + " samples: " + std::to_string(fresh.size()) +
          " more would pass the limit of " + std::to_string(limit) + " (max_stream_samples)");
    }
    const std::int64_t now = NowMs();
    for (const std::size_t i : fresh) {
      try {
        tx.exec_prepared(kInsertStreamSample, session->seq, name, outcome.items[i].index,
                         samples[i].t_s, PgBytes(received[i]), PgPose(samples[i].pose), now);
      } catch (const pqxx::sql_error& e) {          // e.g. a constraint of the schema
        return StatusFromPgException(e, where(i));  // rolls the batch back
      }
    }
    outcome.accepted = static_cast<int>(fresh.size());
    outcome.duplicates = static_cast<int>(samples.size() - fresh.size());
    if (outcome.accepted == 0) {
      outcome.revision = session->revision;
      return outcome;
    }
    const std::string count_column =
        stream == StreamKind::kRobot ? "robot_sample_count" : "camera_sample_count";
    outcome.revision =
        tx.exec_params1("UPDATE sessions SET " + count_column +
                            " = $1, revision = revision + 1, pairs_revision = revision + 1, "
                            "updated_at_ms = $2 WHERE seq = $3 RETURNING revision",
                        next_index, now, session->seq)[0]
            .as<std::int64_t>();
    return outcome;
  });
}

StoreResult<Page<StreamSampleRecord>> PgStore::ListStreamSamples(const std::string& session_id,
                                                                 StreamKind stream, int limit,
                                                                 const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, -1);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read(
      "list stream samples", [&](pqxx::dbtransaction& tx) -> StoreResult<Page<StreamSampleRecord>> {
        const std::optional<std::int64_t> seq = FindPgSessionSeq(tx, session_id);
        if (!seq) return NoSession(session_id);
        static const std::string kSql =
            std::string("SELECT ") + kStreamSampleColumns +
            " FROM stream_samples WHERE session_seq = $1 AND stream = $2 AND idx > $3 "
            "ORDER BY idx LIMIT $4";
        return CollectPgPage<StreamSampleRecord>(
            tx.exec_params(kSql, *seq, std::string(StreamKindName(stream)), *after, limit + 1),
            limit, &ReadPgStreamSample, 0);
      });
}

StoreResult<SessionStreams> PgStore::GetSessionStreams(const std::string& session_id) {
  return Read("get session streams", [&](pqxx::dbtransaction& tx) -> StoreResult<SessionStreams> {
    static const std::string kSql =
        std::string("SELECT ") + kSessionColumns + ", seq FROM sessions WHERE id = $1";
    const pqxx::result rows = tx.exec_params(kSql, session_id);
    if (rows.empty()) return NoSession(session_id);
    const auto seq = rows[0][23].as<std::int64_t>();
    return SessionStreams{ReadPgSession(rows[0]), ReadStream(tx, seq, StreamKind::kRobot),
                          ReadStream(tx, seq, StreamKind::kCamera)};
  });
}

}  // namespace handeye::storage
