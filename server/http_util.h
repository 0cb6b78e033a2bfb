// Small helpers every handler uses: JSON and problem+json responses (RFC 9457), the one mapping of
// error categories to HTTP statuses, body parsing with content-type checks, pagination, times.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "server/httplib_include.h"
#include "server/problems.h"
#include "solver/status.h"
#include "storage/status.h"

namespace handeye::server {

inline constexpr const char* kJson = "application/json";
inline constexpr const char* kProblemJson = "application/problem+json";
inline constexpr const char* kNdjson = "application/x-ndjson";

void WriteJson(httplib::Response& res, int status, const nlohmann::json& body);

// The problem document of `problem` (server/problems.h): its status, its `type`
// "https://handeye.dev/problems/<slug>" and its title, with `detail` and the field errors
// `errors`. Client bytes that `detail` or the errors echo (a path, a header, a JSON token) are
// escaped where they are not UTF-8 (EscapeInvalidUtf8: "\xFF"), so the document is always valid
// JSON in UTF-8.
void WriteProblem(httplib::Response& res, Problem problem, const std::string& detail,
                  const nlohmann::json& errors = nlohmann::json::array());

// The same with another HTTP status than the table's: for Problem::kHttpError, the status
// cpp-httplib chose.
void WriteProblemWithStatus(httplib::Response& res, int status, Problem problem,
                            const std::string& detail);

// A solver or parser error as its problem (ProblemFor): invalid input is 422 with the one field
// error {"path", "message"}; the other categories carry the message as the detail.
void WriteError(httplib::Response& res, const Error& error);

// Field errors from the parsers: 422 with {"path", "message"} each.
void WriteValidationErrors(httplib::Response& res, const nlohmann::json& errors);

// A store failure as its problem (ProblemFor): not found 404, conflict 409, full 507, read-only
// and I/O 503, corrupt 500, invalid 400.
void WriteStorageError(httplib::Response& res, const storage::Status& status);

// `text` as JSON (api/json_text.h), or 400 bad-json written, its detail the reason and the byte
// position (422 naming the key for a duplicate key), and nullopt.
std::optional<nlohmann::json> ParseJsonOr400(std::string_view text, httplib::Response& res);

// The request body as JSON. Writes 415 (content type not JSON) or 400 (syntax) and returns
// nullopt on failure.
std::optional<nlohmann::json> ParseJsonBody(const httplib::Request& req, httplib::Response& res);

// Reads the whole request body into *body through `content`, at most `limit` bytes (chunked
// bodies too: cpp-httplib bounds only a declared Content-Length). A request with neither
// Content-Length nor chunked coding has no body (RFC 9112 section 6.3) and is not read: cpp-httplib
// would wait for the client to close the connection. On failure writes 413 (beyond the limit) or
// 400 (the body ended early, or its chunked framing is broken), makes the connection close and
// returns false.
bool ReadBody(const httplib::Request& req, const httplib::ContentReader& content, std::size_t limit,
              httplib::Response& res, std::string* body);

// 413 with the limit in the detail. The caller closes the connection when the body is unread.
void WriteBodyTooLarge(httplib::Response& res, std::size_t limit);

// Makes the connection close once the response written so far is sent. Every answer that leaves
// (some of) the request body unread needs it: the unread bytes must never be parsed as the next
// request (request smuggling). cpp-httplib 0.11 ignores a handler's "Connection: close", so the
// body is sent by a content provider that fails once it has written everything, the one signal
// that makes cpp-httplib drop the connection. Call it last: it takes the body over.
void CloseAfterResponse(httplib::Response& res);

// Whether the request carries a body (Content-Length > 0 or chunked). A response written without
// reading it must close the connection: the unread bytes would be taken for the next request.
bool HasBody(const httplib::Request& req);

// Media type of the request without parameters, lower case ("application/json").
std::string MediaType(const httplib::Request& req);

// ?limit= (default 100, 1..1000) and ?cursor=. Writes 400 and returns false on a bad limit.
// Revalidation by ETag: sets `etag` and Cache-Control: no-cache, and answers 304 (no body) and
// true when the request's If-None-Match is that tag.
bool AnswerNotModified(const httplib::Request& req, httplib::Response& res,
                       const std::string& etag);

bool ReadPageParams(const httplib::Request& req, httplib::Response& res, int* limit,
                    std::string* cursor);

// 200 with one page of a list: {"<key>": items, "next_cursor": cursor or null}.
void WritePage(httplib::Response& res, const char* key, nlohmann::json items,
               const std::optional<std::string>& next_cursor);

// RFC 3339 UTC with milliseconds, e.g. "2026-12-13T04:05:06.789Z".
std::string FormatTime(std::int64_t unix_ms);

}  // namespace handeye::server
