// The problems the HTTP API answers (RFC 9457 problem+json, api/openapi.yaml): one table from a
// Problem to its HTTP status, its type slug ("https://handeye.dev/problems/<slug>") and its title,
// and the one mapping of the store's and the solver's error categories to a Problem. Handlers
// name a Problem (server/http_util.h WriteProblem) and never spell a status, slug or title.
//
// DO NOT CHANGE a status, slug or title: clients match on the slug, and the OpenAPI document and
// the daemon tests name them. A slug may serve several problems (`not-ready` is a session without
// a calibration, 409, and a database that does not answer /readyz, 503).
#pragma once

#include <span>

#include "solver/status.h"
#include "storage/records.h"
#include "storage/status.h"

namespace handeye::server {

enum class Problem {
  kBadJson,               // 400: the body is not JSON
  kBadRequest,            // 400: a malformed query parameter, header or framing
  kUnauthorized,          // 401: no token, or an unknown one
  kForbidden,             // 403: the token's role is too low
  kCrossOrigin,           // 403: a change from a foreign Origin
  kNotFound,              // 404: no such route, session, pair or solve
  kMethodNotAllowed,      // 405
  kRequestTimeout,        // 408: the request did not arrive in time (written by the connection)
  kConflict,              // 409: the session changed, or takes the other kind of data
  kDuplicate,             // 409: a unique key exists
  kSessionFull,           // 409: max_pairs_per_session or max_stream_samples reached
  kNotReady,              // 409: no calibration (yet): degenerate data, or no solve stored
  kNoSuggestions,         // 409: no stops or no solve to suggest from
  kSolving,               // 409: another solve of the session is still running
  kInconsistent,          // 409: robot and camera cannot describe one rig (a length-unit mistake)
  kMotionsUnavailable,    // 409: a solve's per-motion residuals cannot be formed again
  kPayloadTooLarge,       // 413
  kUriTooLong,            // 414
  kUnsupportedMediaType,  // 415
  kMisdirectedRequest,    // 421: a Host the daemon does not serve
  kInvalidInput,          // 422: field errors, each naming its JSON path
  kHeaderFieldsTooLarge,  // 431
  kInternalError,         // 500: an exception reached the last-resort handler
  kSolveFailed,           // 500: the solver failed for a reason other than the data
  kExportFailed,          // 500: a calibration could not be written in an export format
  kStorageError,          // 500: a corrupt database, or a store failure of no other category
  kNotImplemented,        // 501: a transfer coding other than chunked
  kReadOnly,              // 503: the database cannot be written
  kStorageUnavailable,    // 503: the database cannot be reached or stays locked
  kDatabaseNotReady,      // 503: /readyz, the database does not answer
  kDatabaseDamaged,       // 503: /readyz, the background integrity check found damage
  kTooManyConnections,    // 503: the client holds --max-connections-per-client connections
  kStorageFull,           // 507: the disk or the page quota is full
  kHttpError,             // any other status cpp-httplib answered itself (the table says 500)
};

struct ProblemType {
  int status;         // HTTP status
  const char* slug;   // the last segment of the type URI
  const char* title;  // a short, fixed summary
};

// The table's row for `problem`.
const ProblemType& TypeOf(Problem problem);

// Every Problem, in the enum's order (for tests and documentation).
std::span<const Problem> AllProblems();

// The store's categories: not found 404, conflict and duplicate and session-full 409, full 507,
// read-only and I/O 503, invalid 400, corrupt (and ok, which is never an error) 500.
Problem ProblemFor(storage::StorageError code);

// The solver's and parsers' categories: invalid input 422 (a malformed request the handlers refuse
// before parsing, such as bad JSON or a bad query parameter, is 400), degenerate 409 not-ready,
// inconsistent 409, numerical 500 solve-failed.
Problem ProblemFor(ErrorCode code);

// What a solve answers when it ended in `state` (anything but solved): degenerate 409 not-ready,
// inconsistent 409, failed (a numerical failure, or stored data the solver refused) 500
// solve-failed.
Problem ProblemForSolveState(storage::SessionState state);

}  // namespace handeye::server
