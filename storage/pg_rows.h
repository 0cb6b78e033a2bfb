// Rows of the PostgreSQL schema (storage/pg_schema.cc) read into records, and the text forms of
// query parameters libpqxx 6 does not write itself. Internal. The column lists are SQLite's
// (storage/rows.h): both schemas name their columns alike. Decoding a row that breaks the schema's
// rules throws CorruptRow.
#pragma once

#include <pqxx/binarystring>
#include <pqxx/row>
#include <string>
#include <vector>

#include "storage/records.h"

namespace handeye::storage {

Session ReadPgSession(const pqxx::row& row);                  // kSessionColumns
PairRecord ReadPgPair(const pqxx::row& row);                  // kPairColumns
StreamSampleRecord ReadPgStreamSample(const pqxx::row& row);  // kStreamSampleColumns
SolveRecord ReadPgSolve(const pqxx::row& row);                // kSolveColumns
VerificationRecord ReadPgVerification(const pqxx::row& row);  // kPgVerificationColumns
extern const char* const kPgVerificationColumns;

// A bytea column as a pose (12 little-endian doubles, storage/rows.h DecodePose).
Pose ReadPgPose(const pqxx::field& field);
// A pose as a bytea parameter, sent in binary.
pqxx::binarystring PgPose(const Pose& T);
// The text of a bytea `received` column (storage/received_codec.h), damage reported at `name`.
std::string ReadPgReceived(const pqxx::field& field, const char* name);
// Bytes as a bytea parameter, sent in binary.
pqxx::binarystring PgBytes(const std::string& bytes);

// An array literal ("{...}") of texts, each quoted and escaped, for a `$n::text[]` parameter; with
// `present`, the items it marks false are NULL.
std::string PgTextArray(const std::vector<std::string>& items,
                        const std::vector<bool>& present = {});
// Bytes, or a pose's blob, as bytea's text form ("\\x" and two hex digits a byte), for the items
// of a `$n::bytea[]`.
std::string PgByteaText(const std::string& bytes);
std::string PgByteaText(const Pose& T);
// The items joined by commas.
std::string Join(const std::vector<std::string>& items);
// An array literal of doubles written to round-trip exactly, for a `$n::float8[]` parameter.
std::string PgDoubleArray(const std::vector<double>& items);

}  // namespace handeye::storage
