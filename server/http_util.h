// Small helpers every handler uses: JSON and problem+json responses (RFC 9457), the one mapping of
// error categories to HTTP statuses, body parsing with content-type checks, pagination, times.
#pragma once

#include "server/httplib_include.h"

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "solver/status.h"
#include "storage/status.h"

namespace handeye::server {

inline constexpr const char* kJson = "application/json";
inline constexpr const char* kProblemJson = "application/problem+json";
inline constexpr const char* kNdjson = "application/x-ndjson";

void WriteJson(httplib::Response& res, int status, const nlohmann::json& body);

// A problem document: `type` is "https://handeye.dev/problems/<slug>", `errors` the field errors.
void WriteProblem(httplib::Response& res, int status, const std::string& slug,
                  const std::string& title, const std::string& detail,
                  const nlohmann::json& errors = nlohmann::json::array());

// Field errors from the parsers: 422 with {"path", "message"}.
void WriteValidationError(httplib::Response& res, const Error& error);
void WriteValidationErrors(httplib::Response& res, const nlohmann::json& errors);

// The one mapping of storage categories to HTTP: not found 404, conflict 409, full 507, read-only
// and I/O 503, corrupt 500, invalid 400.
void WriteStorageError(httplib::Response& res, const storage::Status& status);

// The request body as JSON. Writes 415 (content type not JSON) or 400 (syntax) and returns
// nullopt on failure.
std::optional<nlohmann::json> ParseJsonBody(const httplib::Request& req, httplib::Response& res);

// Whether the request carries a body (Content-Length > 0 or chunked). A response written without
// reading it must close the connection: the unread bytes would be taken for the next request.
bool HasBody(const httplib::Request& req);

// Media type of the request without parameters, lower case ("application/json").
std::string MediaType(const httplib::Request& req);

// ?limit= (default 100, 1..1000) and ?cursor=. Writes 400 and returns false on a bad limit.
bool ReadPageParams(const httplib::Request& req, httplib::Response& res, int* limit,
                    std::string* cursor);

// 200 with one page of a list: {"<key>": items, "next_cursor": cursor or null}.
void WritePage(httplib::Response& res, const char* key, nlohmann::json items,
               const std::optional<std::string>& next_cursor);

// RFC 3339 UTC with milliseconds, e.g. "2026-12-13T04:05:06.789Z".
std::string FormatTime(std::int64_t unix_ms);

}  // namespace handeye::server
