// SqliteStore: the timed samples of stream sessions (issue 16).
#include <SQLiteCpp/Statement.h>

#include <cmath>
#include <map>

#include "storage/connection.h"
#include "storage/content_compare.h"
#include "storage/received_codec.h"
#include "storage/rows.h"
#include "storage/session_rows.h"
#include "storage/sqlite_store.h"
#include "storage/sqlite_store_access.h"

namespace handeye::storage {
namespace {

struct StreamSession {
  std::int64_t seq = 0;
  Intake intake = Intake::kPairs;
  std::int64_t robot_count = 0;
  std::int64_t camera_count = 0;
};

std::optional<StreamSession> FindStreamSession(Connection& db, const std::string& id) {
  CachedStatement query = db.Prepare(
      "SELECT seq, intake, robot_sample_count, camera_sample_count FROM sessions WHERE id = ?");
  query->bind(1, id);
  if (!query->executeStep()) return std::nullopt;
  return StreamSession{query->getColumn(0).getInt64(),
                       ParseIntake(query->getColumn(1).getString()).value_or(Intake::kPairs),
                       query->getColumn(2).getInt64(), query->getColumn(3).getInt64()};
}

const char* CountColumn(StreamKind stream) {
  return stream == StreamKind::kRobot ? "robot_sample_count" : "camera_sample_count";
}

}  // namespace

StoreResult<AppendOutcome> SqliteStore::AppendStreamSamples(
    const std::string& session_id, StreamKind stream, const std::vector<NewStreamSample>& samples) {
  StoreResult<std::vector<std::string>> encoded = EncodeBatch(samples, "sample");
  if (!encoded.ok()) return encoded.status();
  const std::vector<std::string>& received = *encoded;  // the stored forms
  return Write("append stream samples", [&](Connection& db) -> StoreResult<AppendOutcome> {
    const std::optional<StreamSession> session = FindStreamSession(db, session_id);
    if (!session) return NoSession(session_id);
    if (Status checked = CheckStreamBatch(session_id, session->intake, samples); !checked.ok()) {
      return checked;
    }
    const std::string name(StreamKindName(stream));
    const auto where = [](std::size_t i) {
      return "sample " + std::to_string(i) + " of the batch";
    };
    CachedStatement lookup = db.Prepare(
        "SELECT idx, pose FROM stream_samples WHERE session_seq = ? AND stream = ? AND t = ?");
    AppendOutcome outcome;
    outcome.items.resize(samples.size());
    std::map<double, std::size_t> first;  // time -> first position in the batch
    std::int64_t next_index =
        stream == StreamKind::kRobot ? session->robot_count : session->camera_count;
    std::vector<std::size_t> fresh;
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const NewStreamSample& sample = samples[i];
      if (auto seen = first.find(sample.t_s); seen != first.end()) {
        if (!SamePose(sample.pose, samples[seen->second].pose)) {
          outcome.items.clear();
          outcome.conflict = PairConflict{i, TimeText(sample.t_s), -1, seen->second,
                                          "sample " + std::to_string(seen->second) +
                                              " of the batch has this time with another pose"};
          outcome.revision = Revision(db, session->seq);
          return outcome;
        }
        outcome.items[i] = {outcome.items[seen->second].index, true};
        continue;
      }
      first.emplace(sample.t_s, i);
      lookup->reset();
      lookup->bind(1, session->seq);
      lookup->bind(2, name);
      lookup->bind(3, sample.t_s);
      if (lookup->executeStep()) {
        const std::int64_t index = lookup->getColumn(0).getInt64();
        const SQLite::Column pose = lookup->getColumn(1);
        const Pose stored = DecodePose(pose.getBlob(), pose.getBytes());
        if (!SamePose(sample.pose, stored)) {
          outcome.items.clear();
          outcome.conflict =
              PairConflict{i, TimeText(sample.t_s), index, 0,
                           "stored " + name + " sample " + std::to_string(index) +
                               " has this time with another pose (matrices differ by up to " +
                               std::to_string(LargestDifference(sample.pose, stored)) + ")"};
          outcome.revision = Revision(db, session->seq);
          return outcome;
        }
        outcome.items[i] = {index, true};
        continue;
      }
      outcome.items[i] = {next_index++, false};
      fresh.push_back(i);
    }
    const std::int64_t stored_before =
        stream == StreamKind::kRobot ? session->robot_count : session->camera_count;
    const std::int64_t limit = options_.max_samples_per_stream;
    if (limit > 0 && next_index > limit) {
      return Status::SessionFull(
          "the " + name + " stream of session '" + session_id + "' holds " +
          std::to_string(stored_before) + " samples: " + std::to_string(fresh.size()) +
          " more would pass the limit of " + std::to_string(limit) + " (max_stream_samples)");
    }
    CachedStatement insert = db.Prepare(R"sql(
        INSERT INTO stream_samples (session_seq, stream, idx, t, received, pose, received_at_ms)
        VALUES (?, ?, ?, ?, ?, ?, ?))sql");
    const std::int64_t now = NowMs();
    for (const std::size_t i : fresh) {
      const std::string pose = EncodePose(samples[i].pose);
      insert->reset();
      insert->bind(1, session->seq);
      insert->bind(2, name);
      insert->bind(3, outcome.items[i].index);
      insert->bind(4, samples[i].t_s);
      insert->bindNoCopy(5, received[i].data(), static_cast<int>(received[i].size()));
      insert->bindNoCopy(6, pose.data(), static_cast<int>(pose.size()));
      insert->bind(7, now);
      try {
        insert->exec();
      } catch (const std::exception& e) {         // e.g. a constraint of the schema
        return StatusFromException(e, where(i));  // rolls the batch back
      }
    }
    outcome.accepted = static_cast<int>(fresh.size());
    outcome.duplicates = static_cast<int>(samples.size() - fresh.size());
    if (outcome.accepted == 0) {
      outcome.revision = Revision(db, session->seq);
      return outcome;
    }
    CachedStatement count = db.Prepare(std::string("UPDATE sessions SET ") + CountColumn(stream) +
                                       " = ?, revision = revision + 1, updated_at_ms = ? "
                                       "WHERE seq = ? RETURNING revision");
    count->bind(1, next_index);
    count->bind(2, now);
    count->bind(3, session->seq);
    count->executeStep();
    outcome.revision = count->getColumn(0).getInt64();
    MarkPairsChanged(db, session->seq, outcome.revision);
    return outcome;
  });
}

StoreResult<Page<StreamSampleRecord>> SqliteStore::ListStreamSamples(const std::string& session_id,
                                                                     StreamKind stream, int limit,
                                                                     const std::string& cursor) {
  const std::optional<std::int64_t> after = ParseCursor(cursor, -1);
  if (Status valid = CheckPage(limit, after, cursor); !valid.ok()) return valid;
  return Read("list stream samples", [&](Connection& db) -> StoreResult<Page<StreamSampleRecord>> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    if (!seq) return NoSession(session_id);
    static const std::string kSql = std::string("SELECT ") + kStreamSampleColumns +
                                    " FROM stream_samples WHERE session_seq = ? AND stream = ? "
                                    "AND idx > ? ORDER BY idx LIMIT ?";
    CachedStatement query = db.Prepare(kSql);
    query->bind(1, *seq);
    query->bind(2, std::string(StreamKindName(stream)));
    query->bind(3, *after);
    query->bind(4, limit + 1);
    return CollectPage(*query, limit, &ReadStreamSample, 0);
  });
}

namespace {

std::vector<StreamSampleRecord> ReadStream(Connection& db, std::int64_t seq, StreamKind stream) {
  static const std::string kSql = std::string("SELECT ") + kStreamSampleColumns +
                                  " FROM stream_samples WHERE session_seq = ? AND stream = ? "
                                  "ORDER BY t";
  CachedStatement query = db.Prepare(kSql);
  query->bind(1, seq);
  query->bind(2, std::string(StreamKindName(stream)));
  std::vector<StreamSampleRecord> samples;
  while (query->executeStep()) samples.push_back(ReadStreamSample(*query));
  return samples;
}

}  // namespace

StoreResult<SessionStreams> SqliteStore::GetSessionStreams(const std::string& session_id) {
  return Read("get session streams", [&](Connection& db) -> StoreResult<SessionStreams> {
    const std::optional<std::int64_t> seq = FindSessionSeq(db, session_id);
    std::optional<Session> session = LoadSession(db, session_id);
    if (!seq || !session) return NoSession(session_id);
    return SessionStreams{std::move(*session), ReadStream(db, *seq, StreamKind::kRobot),
                          ReadStream(db, *seq, StreamKind::kCamera)};
  });
}

}  // namespace handeye::storage
