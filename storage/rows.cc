#include "storage/rows.h"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>

#include <array>
#include <bit>
#include <charconv>
#include <chrono>
#include <cstring>

#include "storage/connection.h"
#include "storage/received_codec.h"
#include "storage/sqlite_error.h"

namespace handeye::storage {
namespace {

static_assert(std::endian::native == std::endian::little,
              "pose blobs are little-endian doubles; add byte swapping for this platform");
constexpr int kPoseDoubles = 12;  // the 4x4 matrix without its last row
constexpr int kPoseBytes = kPoseDoubles * static_cast<int>(sizeof(double));

std::optional<std::string> OptionalText(const SQLite::Column& column) {
  if (column.isNull()) return std::nullopt;
  return column.getString();
}

}  // namespace

void ThrowUnknownName(const char* column, const std::string& text) {
  throw CorruptRow(std::string("column ") + column + " holds unknown value '" + text + "'");
}

std::string EncodePose(const Pose& T) {
  std::array<double, kPoseDoubles> rows;
  std::size_t i = 0;  // row-major: rows[4 * r + c], the top three rows
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) rows[i++] = T.matrix()(r, c);
  }
  std::string blob(kPoseBytes, '\0');
  std::memcpy(blob.data(), rows.data(), kPoseBytes);
  return blob;
}

Pose DecodePose(const void* data, int size) {
  if (size != kPoseBytes || data == nullptr) {
    throw CorruptRow("pose blob of " + std::to_string(size) + " bytes, expected " +
                     std::to_string(kPoseBytes));
  }
  std::array<double, kPoseDoubles> rows;
  std::memcpy(rows.data(), data, kPoseBytes);
  Pose T = Pose::Identity();  // the last row, 0 0 0 1, is implied
  std::size_t i = 0;          // row-major: rows[4 * r + c]
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = rows[i++];
  }
  return T;
}

const char* const kSessionColumns =
    "id, name, configuration, length_unit, angle_unit, pairing, solver_method, "
    "solver_translation_norm, solver_refine, solver_options, auto_solve_enabled, "
    "auto_solve_min_rotation_deg, auto_solve_min_axis_angle_deg, state, state_reason, pair_count, "
    "solve_count, created_at_ms, updated_at_ms, revision, intake, robot_sample_count, "
    "camera_sample_count";
const int kSessionColumnCount = 23;
const char* const kPairColumns =
    "idx, client_id, received, t_base_flange, t_cam_target, excluded, received_at_ms";
const char* const kStreamSampleColumns = "idx, t, received, pose, received_at_ms";
const char* const kSolveColumns =
    "number, solve_trigger, method, options, calibration, created_at_ms, read_revision, stale";
const char* const kSessionsWithVerificationsQuery =
    "SELECT id FROM sessions AS s WHERE EXISTS (SELECT 1 FROM verifications AS v "
    "WHERE v.session_seq = s.seq) ORDER BY seq";

std::string ReadReceived(const SQLite::Column& column, const char* name) {
  return DecodeReceived(column.getBlob(), static_cast<std::size_t>(column.getBytes()), name);
}

Session ReadSession(const SQLite::Statement& row) {
  Session s;
  s.id = row.getColumn(0).getString();
  s.spec.name = row.getColumn(1).getString();
  s.spec.configuration =
      StoredEnum(kConfigurationNames, row.getColumn(2).getString(), "configuration");
  s.spec.length_unit = StoredEnum(kLengthUnitNames, row.getColumn(3).getString(), "length_unit");
  s.spec.angle_unit = StoredEnum(kAngleUnitNames, row.getColumn(4).getString(), "angle_unit");
  s.spec.pairing = StoredEnum(kPairingNames, row.getColumn(5).getString(), "pairing");
  s.spec.solver.method = StoredEnum(kMethodNames, row.getColumn(6).getString(), "solver_method");
  s.spec.solver.translation_norm =
      StoredEnum(kTranslationNormNames, row.getColumn(7).getString(), "solver_translation_norm");
  s.spec.solver.refine = row.getColumn(8).getInt() != 0;
  s.spec.solver.options_json = row.getColumn(9).getString();
  s.spec.auto_solve.enabled = row.getColumn(10).getInt() != 0;
  s.spec.auto_solve.min_rotation_deg = row.getColumn(11).getDouble();
  s.spec.auto_solve.min_axis_angle_deg = row.getColumn(12).getDouble();
  s.state = StoredEnum(&ParseSessionState, row.getColumn(13).getString(), "state");
  s.state_reason = row.getColumn(14).getString();
  s.pair_count = row.getColumn(15).getInt64();
  s.solve_count = row.getColumn(16).getInt64();
  s.created_at_ms = row.getColumn(17).getInt64();
  s.updated_at_ms = row.getColumn(18).getInt64();
  s.revision = row.getColumn(19).getInt64();
  s.spec.intake = StoredEnum(&ParseIntake, row.getColumn(20).getString(), "intake");
  s.robot_sample_count = row.getColumn(21).getInt64();
  s.camera_sample_count = row.getColumn(22).getInt64();
  return s;
}

PairRecord ReadPair(const SQLite::Statement& row) {
  PairRecord p;
  p.index = row.getColumn(0).getInt64();
  p.client_id = OptionalText(row.getColumn(1));
  p.received_json = ReadReceived(row.getColumn(2), "pairs.received");
  const SQLite::Column robot = row.getColumn(3);
  p.T_base_flange = DecodePose(robot.getBlob(), robot.getBytes());
  const SQLite::Column camera = row.getColumn(4);
  p.T_cam_target = DecodePose(camera.getBlob(), camera.getBytes());
  p.excluded = row.getColumn(5).getInt() != 0;
  p.received_at_ms = row.getColumn(6).getInt64();
  return p;
}

StreamSampleRecord ReadStreamSample(const SQLite::Statement& row) {
  StreamSampleRecord sample;
  sample.index = row.getColumn(0).getInt64();
  sample.t_s = row.getColumn(1).getDouble();
  sample.received_json = ReadReceived(row.getColumn(2), "stream_samples.received");
  const SQLite::Column pose = row.getColumn(3);
  sample.pose = DecodePose(pose.getBlob(), pose.getBytes());
  sample.received_at_ms = row.getColumn(4).getInt64();
  return sample;
}

SolveRecord ReadSolve(const SQLite::Statement& row) {
  SolveRecord s;
  s.number = row.getColumn(0).getInt64();
  s.trigger = StoredEnum(&ParseSolveTrigger, row.getColumn(1).getString(), "solve_trigger");
  s.method = StoredEnum(kMethodNames, row.getColumn(2).getString(), "method");
  s.options_json = row.getColumn(3).getString();
  s.calibration_json = row.getColumn(4).getString();
  s.created_at_ms = row.getColumn(5).getInt64();
  s.read_revision = row.getColumn(6).getInt64();
  s.stale = row.getColumn(7).getInt() != 0;
  return s;
}

std::optional<Session> LoadSession(Connection& db, const std::string& id) {
  static const std::string kSql =
      std::string("SELECT ") + kSessionColumns + " FROM sessions WHERE id = ?";
  CachedStatement query = db.Prepare(kSql);
  query->bind(1, id);
  if (!query->executeStep()) return std::nullopt;
  return ReadSession(*query);
}

std::optional<std::int64_t> FindSessionSeq(Connection& db, const std::string& id) {
  CachedStatement query = db.Prepare("SELECT seq FROM sessions WHERE id = ?");
  query->bind(1, id);
  if (!query->executeStep()) return std::nullopt;
  return query->getColumn(0).getInt64();
}

std::optional<std::int64_t> ParseCursor(const std::string& cursor, std::int64_t first) {
  if (cursor.empty()) return first;
  std::int64_t key = 0;
  const char* end = cursor.data() + cursor.size();
  const auto [ptr, ec] = std::from_chars(cursor.data(), end, key);
  if (ec != std::errc() || ptr != end || key < 0) return std::nullopt;
  return key;
}

std::string MakeCursor(std::int64_t key) { return std::to_string(key); }

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace handeye::storage
