#include "storage/pg_rows.h"

#include <charconv>
#include <pqxx/field>

#include "storage/received_codec.h"
#include "storage/rows.h"
#include "storage/sqlite_error.h"  // CorruptRow

namespace handeye::storage {
namespace {

std::string Text(const pqxx::field& field) { return field.as<std::string>(); }

}  // namespace

const char* const kPgVerificationColumns =
    "idx, solve_number, received, result, drifted, created_at_ms";

Pose ReadPgPose(const pqxx::field& field) {
  const pqxx::binarystring blob(field);
  return DecodePose(blob.data(), static_cast<int>(blob.size()));
}

pqxx::binarystring PgPose(const Pose& T) { return PgBytes(EncodePose(T)); }

pqxx::binarystring PgBytes(const std::string& bytes) {
  return pqxx::binarystring(bytes.data(), bytes.size());
}

std::string ReadPgReceived(const pqxx::field& field, const char* name) {
  const pqxx::binarystring blob(field);
  return DecodeReceived(blob.data(), blob.size(), name);
}

Session ReadPgSession(const pqxx::row& row) {
  Session s;
  s.id = row[0].as<std::string>();
  s.spec.name = row[1].as<std::string>();
  s.spec.configuration = StoredEnum(kConfigurationNames, Text(row[2]), "configuration");
  s.spec.length_unit = StoredEnum(kLengthUnitNames, Text(row[3]), "length_unit");
  s.spec.angle_unit = StoredEnum(kAngleUnitNames, Text(row[4]), "angle_unit");
  s.spec.pairing = StoredEnum(kPairingNames, Text(row[5]), "pairing");
  s.spec.solver.method = StoredEnum(kMethodNames, Text(row[6]), "solver_method");
  s.spec.solver.translation_norm =
      StoredEnum(kTranslationNormNames, Text(row[7]), "solver_translation_norm");
  s.spec.solver.refine = row[8].as<bool>();
  s.spec.solver.options_json = row[9].as<std::string>();
  s.spec.auto_solve.enabled = row[10].as<bool>();
  s.spec.auto_solve.min_rotation_deg = row[11].as<double>();
  s.spec.auto_solve.min_axis_angle_deg = row[12].as<double>();
  s.state = StoredEnum(&ParseSessionState, Text(row[13]), "state");
  s.state_reason = row[14].as<std::string>();
  s.pair_count = row[15].as<std::int64_t>();
  s.solve_count = row[16].as<std::int64_t>();
  s.created_at_ms = row[17].as<std::int64_t>();
  s.updated_at_ms = row[18].as<std::int64_t>();
  s.revision = row[19].as<std::int64_t>();
  s.spec.intake = StoredEnum(&ParseIntake, Text(row[20]), "intake");
  s.robot_sample_count = row[21].as<std::int64_t>();
  s.camera_sample_count = row[22].as<std::int64_t>();
  return s;
}

PairRecord ReadPgPair(const pqxx::row& row) {
  PairRecord p;
  p.index = row[0].as<std::int64_t>();
  if (!row[1].is_null()) p.client_id = row[1].as<std::string>();
  p.received_json = ReadPgReceived(row[2], "pairs.received");
  p.T_base_flange = ReadPgPose(row[3]);
  p.T_cam_target = ReadPgPose(row[4]);
  p.excluded = row[5].as<bool>();
  p.received_at_ms = row[6].as<std::int64_t>();
  return p;
}

StreamSampleRecord ReadPgStreamSample(const pqxx::row& row) {
  StreamSampleRecord sample;
  sample.index = row[0].as<std::int64_t>();
  sample.t_s = row[1].as<double>();
  sample.received_json = ReadPgReceived(row[2], "stream_samples.received");
  sample.pose = ReadPgPose(row[3]);
  sample.received_at_ms = row[4].as<std::int64_t>();
  return sample;
}

SolveRecord ReadPgSolve(const pqxx::row& row) {
  SolveRecord s;
  s.number = row[0].as<std::int64_t>();
  s.trigger = StoredEnum(&ParseSolveTrigger, Text(row[1]), "solve_trigger");
  s.method = StoredEnum(kMethodNames, Text(row[2]), "method");
  s.options_json = row[3].as<std::string>();
  s.calibration_json = row[4].as<std::string>();
  s.created_at_ms = row[5].as<std::int64_t>();
  s.read_revision = row[6].as<std::int64_t>();
  s.stale = row[7].as<bool>();
  return s;
}

VerificationRecord ReadPgVerification(const pqxx::row& row) {
  VerificationRecord v;
  v.index = row[0].as<std::int64_t>();
  v.solve_number = row[1].as<std::int64_t>();
  v.received_json = ReadPgReceived(row[2], "verifications.received");
  v.result_json = row[3].as<std::string>();
  v.drifted = row[4].as<bool>();
  v.created_at_ms = row[5].as<std::int64_t>();
  return v;
}

std::string PgTextArray(const std::vector<std::string>& items, const std::vector<bool>& present) {
  std::string literal = "{";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) literal += ',';
    if (i < present.size() && !present[i]) {
      literal += "NULL";
      continue;
    }
    literal += '"';
    for (const char c : items[i]) {
      if (c == '"' || c == '\\') literal += '\\';
      literal += c;
    }
    literal += '"';
  }
  literal += '}';
  return literal;
}

std::string PgByteaText(const Pose& T) { return PgByteaText(EncodePose(T)); }

std::string PgByteaText(const std::string& bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string text = "\\x";
  text.reserve(2 + 2 * bytes.size());
  for (const char c : bytes) {
    const auto byte = static_cast<unsigned char>(c);
    text += kHex[byte >> 4];
    text += kHex[byte & 0xf];
  }
  return text;
}

std::string Join(const std::vector<std::string>& items) {
  std::string joined;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) joined += ',';
    joined += items[i];
  }
  return joined;
}

std::string PgDoubleArray(const std::vector<double>& items) {
  std::string literal = "{";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) literal += ',';
    char text[32];
    const auto [end, ec] = std::to_chars(text, text + sizeof text, items[i]);  // shortest exact
    literal.append(text, ec == std::errc() ? end : text);
  }
  literal += '}';
  return literal;
}

}  // namespace handeye::storage
