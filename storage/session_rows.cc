#include "storage/session_rows.h"

#include "storage/connection.h"
#include "storage/store.h"

namespace handeye::storage {

std::int64_t Touch(Connection& db, std::int64_t seq) {
  CachedStatement update = db.Prepare(R"sql(
      UPDATE sessions SET revision = revision + 1, updated_at_ms = ? WHERE seq = ?
      RETURNING revision)sql");
  update->bind(1, NowMs());
  update->bind(2, seq);
  update->executeStep();
  return update->getColumn(0).getInt64();
}

std::int64_t Revision(Connection& db, std::int64_t seq) {
  CachedStatement query = db.Prepare("SELECT revision FROM sessions WHERE seq = ?");
  query->bind(1, seq);
  query->executeStep();
  return query->getColumn(0).getInt64();
}

void MarkPairsChanged(Connection& db, std::int64_t seq, std::int64_t revision) {
  CachedStatement update = db.Prepare("UPDATE sessions SET pairs_revision = ? WHERE seq = ?");
  update->bind(1, revision);
  update->bind(2, seq);
  update->exec();
}

Status NoSession(const std::string& id) { return Status::NotFound("no session '" + id + "'"); }

Status CheckPage(int limit, const std::optional<std::int64_t>& after, const std::string& cursor) {
  if (!after) return Status::Invalid("malformed cursor '" + cursor + "'");
  if (limit < 1 || limit > kMaxPageSize) return Status::Invalid("limit out of [1, 1000]");
  return Status::Ok();
}

}  // namespace handeye::storage
