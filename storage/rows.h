// Rows of the schema (storage/schema.cc) read into records, and poses encoded as blobs. Internal.
// Decoding a row that breaks the schema's rules throws CorruptRow (storage/sqlite_error.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "solver/setting_names.h"
#include "storage/records.h"

namespace SQLite {
class Column;
class Statement;
}  // namespace SQLite

namespace handeye::storage {

class Connection;

// A pose as 12 little-endian doubles: the top three rows of the 4x4 matrix, row by row (96 bytes;
// schema version 6). The last row, 0 0 0 1, is implied.
std::string EncodePose(const Pose& T);
Pose DecodePose(const void* data, int size);

// The enumerator named `text`, read from column `column` (both engines' row decoding), through
// `find` (a Parse* function of records.h) or a table of solver/setting_names.h. A name the program
// does not know (a damaged or newer database) throws CorruptRow naming the column and the value:
// never a default in its place.
[[noreturn]] void ThrowUnknownName(const char* column, const std::string& text);
template <typename Enum>
Enum StoredEnum(std::optional<Enum> (*find)(std::string_view), const std::string& text,
                const char* column) {
  const std::optional<Enum> value = find(text);
  if (!value) ThrowUnknownName(column, text);
  return *value;
}
template <typename Enum, std::size_t N>
Enum StoredEnum(const NameTable<Enum, N>& names, const std::string& text, const char* column) {
  const std::optional<Enum> value = names.Find(text);
  if (!value) ThrowUnknownName(column, text);
  return *value;
}

// Column lists for SELECTs whose rows the Read* functions below decode, in this order.
extern const char* const kSessionColumns;  // from `sessions`
// The number of columns in kSessionColumns: a SELECT that adds columns after them reads the first
// at this index.
extern const int kSessionColumnCount;
extern const char* const kPairColumns;          // from `pairs`
extern const char* const kStreamSampleColumns;  // from `stream_samples`
extern const char* const kSolveColumns;         // from `solves`
// Store::SessionsWithVerifications in both engines: the ids of the sessions holding a
// verification, in creation order, by one probe of the verifications' primary key per session.
extern const char* const kSessionsWithVerificationsQuery;

// The text of a `received` column (storage/received_codec.h); `name` ("pairs.received") is the
// column a damaged value is reported at.
std::string ReadReceived(const SQLite::Column& column, const char* name);

Session ReadSession(const SQLite::Statement& row);
PairRecord ReadPair(const SQLite::Statement& row);
StreamSampleRecord ReadStreamSample(const SQLite::Statement& row);
SolveRecord ReadSolve(const SQLite::Statement& row);

// The session with public id `id`, if there is one.
std::optional<Session> LoadSession(Connection& db, const std::string& id);
// The integer key of the session with public id `id`, if there is one.
std::optional<std::int64_t> FindSessionSeq(Connection& db, const std::string& id);

// Cursors are the last key of the page before, written as decimal; nullopt when malformed. The
// empty cursor (first page) parses as `first`.
std::optional<std::int64_t> ParseCursor(const std::string& cursor, std::int64_t first);
std::string MakeCursor(std::int64_t key);

std::int64_t NowMs();

}  // namespace handeye::storage
