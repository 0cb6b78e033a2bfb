#include "server/problems.h"

#include <array>
#include <cstddef>
#include <iterator>

namespace handeye::server {

namespace {

struct Row {
  Problem problem;
  ProblemType type;
};

// In the enum's order (checked below). The statuses, slugs and titles are the API's: see the
// warning in problems.h.
constexpr Row kTable[] = {
    {Problem::kBadJson, {400, "bad-json", "Malformed JSON"}},
    {Problem::kBadRequest, {400, "bad-request", "Bad request"}},
    {Problem::kUnauthorized, {401, "unauthorized", "Unauthorized"}},
    {Problem::kForbidden, {403, "forbidden", "Forbidden"}},
    {Problem::kCrossOrigin, {403, "cross-origin", "Cross-origin request refused"}},
    {Problem::kNotFound, {404, "not-found", "Not found"}},
    {Problem::kMethodNotAllowed, {405, "method-not-allowed", "Method not allowed"}},
    {Problem::kRequestTimeout, {408, "request-timeout", "Request timeout"}},
    {Problem::kConflict, {409, "conflict", "Conflict"}},
    {Problem::kDuplicate, {409, "duplicate", "Duplicate"}},
    {Problem::kSessionFull, {409, "session-full", "Session full"}},
    {Problem::kNotReady, {409, "not-ready", "No calibration yet"}},
    {Problem::kNoSuggestions, {409, "not-ready", "No suggestions yet"}},
    {Problem::kSolving, {409, "solving", "Being solved"}},
    {Problem::kInconsistent, {409, "inconsistent", "Inconsistent data"}},
    {Problem::kMotionsUnavailable,
     {409, "motions-unavailable", "Per-motion residuals unavailable"}},
    {Problem::kPayloadTooLarge, {413, "payload-too-large", "Payload too large"}},
    {Problem::kUriTooLong, {414, "uri-too-long", "URI too long"}},
    {Problem::kUnsupportedMediaType, {415, "unsupported-media-type", "Unsupported media type"}},
    {Problem::kMisdirectedRequest, {421, "misdirected-request", "Misdirected request"}},
    {Problem::kInvalidInput, {422, "invalid-input", "Invalid input"}},
    {Problem::kHeaderFieldsTooLarge,
     {431, "header-fields-too-large", "Request header fields too large"}},
    {Problem::kInternalError, {500, "internal-error", "Internal error"}},
    {Problem::kSolveFailed, {500, "solve-failed", "Solve failed"}},
    {Problem::kExportFailed, {500, "export-failed", "Export failed"}},
    {Problem::kStorageError, {500, "storage-error", "Storage error"}},
    {Problem::kNotImplemented, {501, "not-implemented", "Not implemented"}},
    {Problem::kReadOnly, {503, "read-only", "Storage is read-only"}},
    {Problem::kStorageUnavailable, {503, "storage-unavailable", "Storage unavailable"}},
    {Problem::kDatabaseNotReady, {503, "not-ready", "Database not answering"}},
    {Problem::kDatabaseDamaged, {503, "not-ready", "Database failed its integrity check"}},
    {Problem::kTooManyConnections, {503, "too-many-connections", "Too many connections"}},
    {Problem::kStorageFull, {507, "storage-full", "Insufficient storage"}},
    {Problem::kHttpError, {500, "http-error", "HTTP error"}},
};

constexpr std::size_t kCount = std::size(kTable);
static_assert(kCount == static_cast<std::size_t>(Problem::kHttpError) + 1,
              "every Problem has a row");

constexpr bool InEnumOrder() {
  for (std::size_t i = 0; i < kCount; ++i) {
    if (kTable[i].problem != static_cast<Problem>(i)) return false;
  }
  return true;
}
static_assert(InEnumOrder(), "kTable lists the problems in the enum's order");

constexpr std::array<Problem, kCount> kAll = [] {
  std::array<Problem, kCount> all{};
  for (std::size_t i = 0; i < kCount; ++i) all[i] = kTable[i].problem;
  return all;
}();

template <typename Code>
struct Mapping {
  Code code;
  Problem problem;
};

// The store's categories; kCorrupt (and kOk, never an error) are the catch-all kStorageError.
constexpr Mapping<storage::StorageError> kByStorageError[] = {
    {storage::StorageError::kNotFound, Problem::kNotFound},
    {storage::StorageError::kConflict, Problem::kConflict},
    {storage::StorageError::kDuplicate, Problem::kDuplicate},
    {storage::StorageError::kFull, Problem::kStorageFull},
    {storage::StorageError::kReadOnly, Problem::kReadOnly},
    {storage::StorageError::kIo, Problem::kStorageUnavailable},
    {storage::StorageError::kInvalid, Problem::kBadRequest},
    {storage::StorageError::kSessionFull, Problem::kSessionFull},
};

// The solver's categories (and the parsers'). A numerical failure is the server's: 500.
constexpr Mapping<ErrorCode> kBySolverError[] = {
    {ErrorCode::kInvalidInput, Problem::kInvalidInput},
    {ErrorCode::kDegenerate, Problem::kNotReady},
    {ErrorCode::kInconsistent, Problem::kInconsistent},
    {ErrorCode::kNumerical, Problem::kSolveFailed},
};

template <typename Code, std::size_t N>
Problem Lookup(const Mapping<Code> (&table)[N], Code code, Problem otherwise) {
  for (const Mapping<Code>& row : table) {
    if (row.code == code) return row.problem;
  }
  return otherwise;
}

}  // namespace

const ProblemType& TypeOf(Problem problem) {
  return kTable[static_cast<std::size_t>(problem)].type;
}

std::span<const Problem> AllProblems() { return kAll; }

Problem ProblemFor(storage::StorageError code) {
  return Lookup(kByStorageError, code, Problem::kStorageError);
}

Problem ProblemFor(ErrorCode code) { return Lookup(kBySolverError, code, Problem::kSolveFailed); }

Problem ProblemForSolveState(storage::SessionState state) {
  if (state == storage::SessionState::kDegenerate) return ProblemFor(ErrorCode::kDegenerate);
  if (state == storage::SessionState::kInconsistent) return ProblemFor(ErrorCode::kInconsistent);
  return Problem::kSolveFailed;
}

}  // namespace handeye::server
