#include "server/http_util.h"

#include <algorithm>
#include <cctype>
#include <ctime>
#include <memory>

#include "api/json_text.h"

namespace handeye::server {

using nlohmann::json;

namespace {

// Every string member of each error object, escaped (see WriteProblem).
json EscapedErrors(const json& errors) {
  json out = errors;
  for (json& error : out) {
    if (!error.is_object()) continue;
    for (auto& [key, value] : error.items()) {
      if (value.is_string()) value = EscapeInvalidUtf8(value.get<std::string>());
    }
  }
  return out;
}

void WriteProblemDocument(httplib::Response& res, int status, Problem problem,
                          const std::string& detail, const json& errors) {
  const ProblemType& type = TypeOf(problem);
  json body = {{"type", std::string("https://handeye.dev/problems/") + type.slug},
               {"title", type.title},
               {"status", status},
               {"detail", EscapeInvalidUtf8(detail)}};
  if (!errors.empty()) body["errors"] = EscapedErrors(errors);
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), kProblemJson);
}

}  // namespace

void WriteJson(httplib::Response& res, int status, const json& body) {
  res.status = status;
  // Invalid UTF-8 from a client is echoed replaced, never a thrown exception.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), kJson);
}

void WriteProblemWithStatus(httplib::Response& res, int status, Problem problem,
                            const std::string& detail) {
  WriteProblemDocument(res, status, problem, detail, json::array());
}

void WriteProblem(httplib::Response& res, Problem problem, const std::string& detail,
                  const json& errors) {
  WriteProblemDocument(res, TypeOf(problem).status, problem, detail, errors);
}

void WriteValidationErrors(httplib::Response& res, const json& errors) {
  const std::string detail =
      errors.size() == 1 ? errors[0].value("path", "") + ": " + errors[0].value("message", "")
                         : std::to_string(errors.size()) + " invalid fields";
  WriteProblem(res, Problem::kInvalidInput, detail, errors);
}

void WriteError(httplib::Response& res, const Error& error) {
  if (error.code == ErrorCode::kInvalidInput) {
    return WriteValidationErrors(res,
                                 json::array({{{"path", error.path}, {"message", error.message}}}));
  }
  WriteProblem(res, ProblemFor(error.code), error.ToString());
}

void WriteStorageError(httplib::Response& res, const storage::Status& status) {
  std::string detail = status.message();
  if (status.IsFull()) {
    detail = "the database is full; nothing of this request was stored: " + detail;
  } else if (status.IsSessionFull()) {
    detail += "; nothing of this request was stored";
  }
  WriteProblem(res, ProblemFor(status.code()), detail);
}

bool HasBody(const httplib::Request& req) {
  if (req.get_header_value("Transfer-Encoding").find("chunked") != std::string::npos) return true;
  const std::string length = req.get_header_value("Content-Length");
  return !length.empty() && length.find_first_not_of('0') != std::string::npos;
}

std::string MediaType(const httplib::Request& req) {
  std::string type = req.get_header_value("Content-Type");
  type = type.substr(0, type.find(';'));
  type.erase(
      std::remove_if(type.begin(), type.end(), [](unsigned char c) { return std::isspace(c); }),
      type.end());
  std::transform(type.begin(), type.end(), type.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return type;
}

std::optional<json> ParseJsonBody(const httplib::Request& req, httplib::Response& res) {
  const std::string type = MediaType(req);
  if (type != kJson) {
    WriteProblem(res, Problem::kUnsupportedMediaType,
                 "send Content-Type: application/json" +
                     std::string(type.empty() ? "" : " (got " + type + ")"));
    return std::nullopt;
  }
  return ParseJsonOr400(req.body, res);
}

std::optional<json> ParseJsonOr400(std::string_view text, httplib::Response& res) {
  Result<json> parsed = ParseJsonText(text);
  if (parsed) return std::move(*parsed);
  if (!parsed.error().path.empty()) {  // a duplicate key: valid JSON, an invalid document
    WriteError(res, parsed.error());
    return std::nullopt;
  }
  WriteProblem(res, Problem::kBadJson, parsed.error().message);
  return std::nullopt;
}

bool ReadBody(const httplib::Request& req, const httplib::ContentReader& content, std::size_t limit,
              httplib::Response& res, std::string* body) {
  body->clear();
  if (!HasBody(req)) return true;
  bool too_large = false;
  const bool read = content([&](const char* data, std::size_t length) {
    too_large = body->size() + length > limit;
    if (!too_large) body->append(data, length);
    return !too_large;
  });
  if (read && !too_large) return true;
  if (too_large) {
    WriteBodyTooLarge(res, limit);
  } else {
    WriteProblem(res, Problem::kBadRequest,
                 "the body ended early or its chunked framing is malformed");
  }
  CloseAfterResponse(res);
  return false;
}

void WriteBodyTooLarge(httplib::Response& res, std::size_t limit) {
  WriteProblem(
      res, Problem::kPayloadTooLarge,
      "the request body exceeds the daemon's limit of " + std::to_string(limit) + " bytes");
}

void CloseAfterResponse(httplib::Response& res) {
  auto body = std::make_shared<std::string>(std::move(res.body));
  res.body.clear();
  if (body->empty()) *body = " ";  // a provider of no bytes is never called
  const std::string type = res.get_header_value("Content-Type");
  res.headers.erase("Content-Type");  // set_content_provider adds it again
  res.set_header("Connection", "close");
  res.set_content_provider(
      body->size(), type, [body](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
        sink.write(body->data() + offset, length);
        return false;  // all is written: failing now makes cpp-httplib close the connection
      });
}

bool ReadPageParams(const httplib::Request& req, httplib::Response& res, int* limit,
                    std::string* cursor) {
  *limit = 100;
  if (req.has_param("limit")) {
    const std::string text = req.get_param_value("limit");
    int value = 0;
    std::size_t used = 0;
    try {
      value = std::stoi(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || value < 1 || value > 1000) {
      WriteProblem(res, Problem::kBadRequest,
                   "limit must be an integer from 1 to 1000, got '" + text + "'",
                   json::array({{{"path", "?limit"}, {"message", "must be 1..1000"}}}));
      return false;
    }
    *limit = value;
  }
  *cursor = req.has_param("cursor") ? req.get_param_value("cursor") : "";
  return true;
}

void WritePage(httplib::Response& res, const char* key, json items,
               const std::optional<std::string>& next_cursor) {
  WriteJson(
      res, 200,
      {{key, std::move(items)}, {"next_cursor", next_cursor ? json(*next_cursor) : json(nullptr)}});
}

std::string FormatTime(std::int64_t unix_ms) {
  const auto seconds = static_cast<std::time_t>(unix_ms / 1000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char buffer[40];
  const std::size_t n = std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(buffer + n, sizeof buffer - n, ".%03dZ", static_cast<int>(unix_ms % 1000));
  return buffer;
}

bool AnswerNotModified(const httplib::Request& req, httplib::Response& res,
                       const std::string& etag) {
  res.set_header("ETag", etag);
  res.set_header("Cache-Control", "no-cache");
  if (req.get_header_value("If-None-Match") != etag) return false;
  res.status = 304;
  return true;
}

}  // namespace handeye::server
