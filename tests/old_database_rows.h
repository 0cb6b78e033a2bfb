// Rows of a database written before the compact rows (SQLite's schema version 5, PostgreSQL's
// version 2: `received` as text, poses as 16 doubles), by hand, for the migration tests of both
// engines: the SQL that writes them and the check that they read back identical.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "storage_test_support.h"

namespace handeye::storage::testing {

// A pose as SQLite's schema up to version 5 and PostgreSQL's up to version 2 kept it (16
// little-endian doubles, the 4x4 matrix row by row), in hex: rows of an old database.
inline std::string FullPoseHex(const Pose& T) {
  std::string hex;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double value = T.matrix()(r, c);
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &value, sizeof value);
      for (const unsigned char byte : bytes) {
        static constexpr char kHex[] = "0123456789abcdef";
        hex += kHex[byte >> 4];
        hex += kHex[byte & 0xf];
      }
    }
  }
  return hex;
}

// Texts as clients send them, byte for byte: spacing, escapes, non-ASCII, a long one.
inline std::vector<std::string> ReceivedTexts() {
  std::string long_text = R"({"note": ")";
  for (int i = 0; i < 3000; ++i) long_text += "stop " + std::to_string(i * 7919 % 10007) + "; ";
  long_text += R"("})";
  return {R"({"robot": {"format": "ur", "values": [0.512, -0.133, 0.402, 2.21, -2.19, 0.03]}})",
          "{ \"id\" : \"caf\xc3\xa9 \\u00e9\\n\",\n\t\"camera\": {\"matrix\": [[1e-3]]}  }", "{}",
          long_text};
}

// `text` as an SQL string literal.
inline std::string SqlQuoted(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("''") : std::string(1, c);
  return quoted + "'";
}

// The INSERTs of the old rows: session "pairsession00001" with a pair and a verification per
// ReceivedTexts() item, session "streamsession001" with a robot sample per item. `postgres`
// selects the engine's spelling of booleans and bytea.
inline std::string OldRowsSql(bool postgres) {
  const std::string yes = postgres ? "true" : "1";
  const std::string no = postgres ? "false" : "0";
  const auto blob = [&](const Pose& T) {
    return postgres ? "'\\x" + FullPoseHex(T) + "'::bytea" : "x'" + FullPoseHex(T) + "'";
  };
  // PostgreSQL numbers sessions itself unless told to take the given seq.
  std::string sql =
      std::string("INSERT INTO sessions (seq, id, name, configuration, length_unit, ") +
      "angle_unit, pairing, solver_method, solver_translation_norm, solver_refine, " +
      "auto_solve_enabled, auto_solve_min_rotation_deg, " +
      "auto_solve_min_axis_angle_deg, state, created_at_ms, updated_at_ms, " +
      "revision, pair_count, intake, robot_sample_count) " +
      (postgres ? "OVERRIDING SYSTEM VALUE " : "") + "VALUES " +
      "(1, 'pairsession00001', 'pairs', 'eye_in_hand', 'm', 'rad', 'all', 'idq', " + "'linf', " +
      yes + ", " + yes + ", 5, 10, 'collecting', 1000, 1000, 1, 4, " +
      "'pairs', 0), (2, 'streamsession001', 'streams', 'eye_in_hand', 'm', 'rad', " +
      "'all', 'idq', 'linf', " + yes + ", " + yes + ", 5, 10, 'collecting', 1000, " +
      "1000, 1, 0, 'stream', 4);";
  const std::vector<std::string> texts = ReceivedTexts();
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const int k = static_cast<int>(i);
    const std::string index = std::to_string(k);
    sql +=
        "INSERT INTO pairs (session_seq, idx, client_id, received, t_base_flange, t_cam_target,"
        " received_at_ms) VALUES (1, " +
        index + ", 'p" + index + "', " + SqlQuoted(texts[i]) + ", " + blob(SamplePose(k)) + ", " +
        blob(SamplePose(k + 100).inverse()) + ", 2000);";
    sql +=
        "INSERT INTO stream_samples (session_seq, stream, idx, t, received, pose, "
        "received_at_ms) VALUES (2, 'robot', " +
        index + ", " + std::to_string(0.5 * k) + ", " + SqlQuoted(texts[i]) + ", " +
        blob(SamplePose(k)) + ", 2000);";
    sql +=
        "INSERT INTO verifications (session_seq, idx, solve_number, received, result, drifted,"
        " created_at_ms) VALUES (1, " +
        index + ", 1, " + SqlQuoted(texts[i]) + ", '{\"drifted\": false}', " + no + ", 3000);";
  }
  return sql;
}

// Every old row reads back identical through `store`: texts byte for byte, poses bit for bit. A
// repeated client id is still a duplicate (the index was kept or rebuilt).
inline void ExpectOldRowsReadBack(Store& store) {
  const std::vector<std::string> texts = ReceivedTexts();
  const std::vector<PairRecord> pairs = store.GetPairs("pairsession00001").value();
  ASSERT_EQ(pairs.size(), texts.size());
  const std::vector<StreamSampleRecord> samples =
      store.ListStreamSamples("streamsession001", StreamKind::kRobot, 100, "").value().items;
  ASSERT_EQ(samples.size(), texts.size());
  const std::vector<VerificationRecord> verifications =
      store.ListVerifications("pairsession00001", 100, "").value().items;
  ASSERT_EQ(verifications.size(), texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    SCOPED_TRACE(i);
    const int k = static_cast<int>(i);
    EXPECT_EQ(pairs[i].received_json, texts[i]);
    EXPECT_EQ(pairs[i].client_id, "p" + std::to_string(k));
    EXPECT_EQ(pairs[i].T_base_flange.matrix(), SamplePose(k).matrix());  // bit for bit
    EXPECT_EQ(pairs[i].T_cam_target.matrix(), SamplePose(k + 100).inverse().matrix());
    EXPECT_EQ(pairs[i].received_at_ms, 2000);
    EXPECT_EQ(samples[i].received_json, texts[i]);
    EXPECT_EQ(samples[i].pose.matrix(), SamplePose(k).matrix());
    EXPECT_EQ(samples[i].t_s, 0.5 * k);
    EXPECT_EQ(verifications[i].received_json, texts[i]);
    EXPECT_EQ(verifications[i].result_json, R"({"drifted": false})");
  }
  NewPair again;
  again.client_id = "p0";
  again.received_json = texts[0];
  again.T_base_flange = SamplePose(0);
  again.T_cam_target = SamplePose(100).inverse();
  const StoreResult<AppendOutcome> repeat = store.AppendPairs("pairsession00001", {again});
  ASSERT_TRUE(repeat.ok()) << repeat.status().ToString();
  EXPECT_EQ(repeat->duplicates, 1);
}

}  // namespace handeye::storage::testing
