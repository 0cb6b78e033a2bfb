// The checks a request passes before it is routed, in the order server/routes.cc runs them
// (see routes_checks.h).
#include "server/routes_checks.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

#include "server/http_util.h"

namespace handeye::server {

namespace {

// More header fields than any client sends (curl sends 3, a browser about 15).
constexpr std::size_t kMaxHeaderFields = 100;

// Paths anyone may read, token or not: probes and the dashboard page and files (it asks for a
// token itself).
bool IsPublic(const std::string& label) {
  return label == "/healthz" || label == "/readyz" || label == "/" || label == "/ui/{file}";
}

// One path segment against one segment of a route label: a literal, or a parameter with the
// same character rules as the route's regex ({id}: [A-Za-z0-9_-]{1,64}; {index}, {n}: 1 to 18
// digits; {stream}: robot or camera; {file}: name.ext). Hand-written so the per-request check costs
// no regex.
bool SegmentMatches(std::string_view segment, std::string_view pattern) {
  auto all_of = [&](auto ok, std::string_view text) {
    for (char ch : text) {
      if (!ok(static_cast<unsigned char>(ch))) return false;
    }
    return true;
  };
  auto id_char = [](unsigned char ch) { return std::isalnum(ch) || ch == '_' || ch == '-'; };
  if (pattern == "{id}")
    return !segment.empty() && segment.size() <= 64 && all_of(id_char, segment);
  if (pattern == "{index}" || pattern == "{n}") {
    return !segment.empty() && segment.size() <= 18 &&
           all_of([](unsigned char ch) { return std::isdigit(ch) != 0; }, segment);
  }
  if (pattern == "{stream}") return segment == "robot" || segment == "camera";
  if (pattern == "{file}") {
    const auto dot = segment.rfind('.');
    if (dot == std::string_view::npos || dot == 0 || dot > 64) return false;
    const std::string_view ext = segment.substr(dot + 1);
    return all_of(id_char, segment.substr(0, dot)) && !ext.empty() && ext.size() <= 8 &&
           all_of([](unsigned char ch) { return std::islower(ch) != 0; }, ext);
  }
  return segment == pattern;
}

const char* RoleName(Role role) {
  return role == Role::kAdmin ? "admin" : role == Role::kWrite ? "write" : "read";
}

bool EqualsIgnoringCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

bool IsDecimal(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(),
                                      [](unsigned char ch) { return std::isdigit(ch) != 0; });
}

}  // namespace

bool IsProbe(const std::string& path) { return path == "/healthz" || path == "/readyz"; }

bool PathMatchesLabel(std::string_view path, std::string_view label) {
  for (;;) {
    if (path.empty() || label.empty()) return path.empty() && label.empty();
    if (path[0] != '/' || label[0] != '/') return false;
    path.remove_prefix(1);
    label.remove_prefix(1);
    const std::size_t p = std::min(path.find('/'), path.size());
    const std::size_t l = std::min(label.find('/'), label.size());
    if (!SegmentMatches(path.substr(0, p), label.substr(0, l))) return false;
    path.remove_prefix(p);
    label.remove_prefix(l);
  }
}

bool Unauthorized(const DaemonContext& ctx, const char* method, const char* label, Role role,
                  const Request& req, Response& res) {
  if (ctx.config.tokens.empty() || IsPublic(label)) return false;
  const std::string header = req.get_header_value("Authorization");
  const std::string prefix = "Bearer ";  // the scheme is case-insensitive (RFC 9110 11.1)
  if (header.size() < prefix.size() ||
      !EqualsIgnoringCase(std::string_view(header).substr(0, prefix.size()), prefix)) {
    res.set_header("WWW-Authenticate", "Bearer realm=\"handeye\"");
    WriteProblem(res, Problem::kUnauthorized, "send Authorization: Bearer <token>");
    return true;
  }
  const std::string token = header.substr(prefix.size());
  for (const ApiToken& t : ctx.config.tokens) {
    if (t.token != token) continue;
    if (static_cast<int>(t.role) >= static_cast<int>(role)) return false;
    WriteProblem(res, Problem::kForbidden,
                 std::string("this token has the ") + RoleName(t.role) + " role; " + method + " " +
                     label + " needs " + RoleName(role));
    return true;
  }
  res.set_header("WWW-Authenticate", "Bearer realm=\"handeye\", error=\"invalid_token\"");
  WriteProblem(res, Problem::kUnauthorized, "unknown token");
  return true;
}

bool RefusedFraming(const DaemonContext& ctx, const Request& req, Response& res) {
  const std::size_t codings = req.get_header_value_count("Transfer-Encoding");
  const std::size_t lengths = req.get_header_value_count("Content-Length");
  const std::string coding = req.get_header_value("Transfer-Encoding");
  const std::string length = req.get_header_value("Content-Length");
  std::uint64_t declared = 0;  // stays 0 unless `length` starts with digits
  if (std::from_chars(length.data(), length.data() + length.size(), declared).ec ==
      std::errc::result_out_of_range) {
    declared = UINT64_MAX;
  }
  if (req.headers.size() > kMaxHeaderFields) {
    WriteProblem(res, Problem::kHeaderFieldsTooLarge,
                 std::to_string(req.headers.size()) + " header fields; at most " +
                     std::to_string(kMaxHeaderFields) + " are accepted");
  } else if (codings > 0 && lengths > 0) {
    WriteProblem(res, Problem::kBadRequest,
                 "Transfer-Encoding and Content-Length together: the body length is ambiguous");
  } else if (codings > 1 || (codings == 1 && !EqualsIgnoringCase(coding, "chunked"))) {
    WriteProblem(res, Problem::kNotImplemented,
                 "Transfer-Encoding '" + coding + "' is not supported: send the body with " +
                     "Content-Length, or as a single chunked coding");
  } else if (lengths > 1 || (lengths == 1 && !IsDecimal(length))) {
    WriteProblem(res, Problem::kBadRequest,
                 "Content-Length must be one decimal number, got '" + length + "'" +
                     (lengths > 1 ? " and " + std::to_string(lengths - 1) + " more" : ""));
  } else if (declared > ctx.config.body_limit_bytes) {
    WriteBodyTooLarge(res, ctx.config.body_limit_bytes);
  } else {
    return false;
  }
  CloseAfterResponse(res);
  return true;
}

bool RefusedByGuard(const RequestGuard& guard, const Request& req, Response& res) {
  const std::string host = req.get_header_value("Host");
  if (!guard.HostAllowed(host)) {
    WriteProblem(res, Problem::kMisdirectedRequest,
                 "this daemon does not serve the host '" + host +
                     "' (a DNS rebinding attempt?); add it with --allowed-hosts if it is the "
                     "daemon's own name");
  } else if (const std::string origin = req.get_header_value("Origin");
             !guard.OriginAllowed(req.method, origin, host)) {
    WriteProblem(res, Problem::kCrossOrigin,
                 req.method + " from the origin '" + origin +
                     "' refused: changes are accepted from the daemon's own pages only");
  } else {
    return false;
  }
  CloseAfterResponse(res);
  return true;
}

}  // namespace handeye::server
