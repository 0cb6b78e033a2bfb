#include "storage/pg_statements.h"

namespace handeye::storage {

std::vector<std::pair<std::string, std::string>> PgPreparedStatements() {
  return {
      {kInsertPair, R"sql(
          INSERT INTO pairs (session_seq, idx, client_id, received, t_base_flange, t_cam_target,
            received_at_ms) VALUES ($1, $2, $3, $4, $5, $6, $7))sql"},
      {kInsertPairs, R"sql(
          INSERT INTO pairs (session_seq, idx, client_id, received, t_base_flange, t_cam_target,
            received_at_ms)
          SELECT $1, u.idx, u.client_id, u.received, u.robot, u.camera, $7
          FROM unnest($2::bigint[], $3::text[], $4::bytea[], $5::bytea[], $6::bytea[])
            AS u (idx, client_id, received, robot, camera))sql"},
      {kInsertStreamSample, R"sql(
          INSERT INTO stream_samples (session_seq, stream, idx, t, received, pose, received_at_ms)
          VALUES ($1, $2, $3, $4, $5, $6, $7))sql"},
  };
}

std::optional<LockedSession> LockSession(pqxx::transaction_base& tx, const std::string& id) {
  const pqxx::result rows = tx.exec_params(R"sql(
      SELECT seq, revision, pair_count, solve_count, pairs_revision, intake, robot_sample_count,
        camera_sample_count FROM sessions WHERE id = $1 FOR UPDATE)sql",
                                           id);
  if (rows.empty()) return std::nullopt;
  const pqxx::row& row = rows[0];
  LockedSession session;
  session.seq = row[0].as<std::int64_t>();
  session.revision = row[1].as<std::int64_t>();
  session.pair_count = row[2].as<std::int64_t>();
  session.solve_count = row[3].as<std::int64_t>();
  session.pairs_revision = row[4].as<std::int64_t>();
  session.intake = ParseIntake(row[5].as<std::string>()).value_or(Intake::kPairs);
  session.robot_sample_count = row[6].as<std::int64_t>();
  session.camera_sample_count = row[7].as<std::int64_t>();
  return session;
}

std::int64_t TouchSession(pqxx::transaction_base& tx, std::int64_t seq, bool pairs_changed) {
  const pqxx::row row = tx.exec_params1(R"sql(
      UPDATE sessions SET revision = revision + 1, updated_at_ms = $1,
        pairs_revision = CASE WHEN $2 THEN revision + 1 ELSE pairs_revision END
      WHERE seq = $3 RETURNING revision)sql",
                                        NowMs(), pairs_changed, seq);
  return row[0].as<std::int64_t>();
}

std::optional<std::int64_t> FindPgSessionSeq(pqxx::transaction_base& tx, const std::string& id) {
  const pqxx::result rows = tx.exec_params("SELECT seq FROM sessions WHERE id = $1", id);
  if (rows.empty()) return std::nullopt;
  return rows[0][0].as<std::int64_t>();
}

}  // namespace handeye::storage
