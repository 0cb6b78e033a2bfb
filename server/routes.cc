// Every route of the daemon in one table, and the concerns that cut across them: bearer-token
// roles, 405 for a known path with the wrong method, problem+json for every error (never an HTML
// page), the access log line and the request metrics.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <string_view>

#include "server/daemon.h"
#include "server/handlers.h"
#include "server/http_util.h"

namespace handeye::server {

namespace {

using Clock = std::chrono::steady_clock;
using PlainHandler = void (*)(DaemonContext&, const Request&, Response&);
using ReaderHandler = void (*)(DaemonContext&, const Request&, Response&,
                               const httplib::ContentReader&);

constexpr const char* kId = "([A-Za-z0-9_-]{1,64})";
constexpr const char* kNumber = "([0-9]{1,18})";

struct Route {
  const char* method;
  std::string pattern;  // the regex cpp-httplib routes by
  const char* label;    // the same path as a template: matched by the pre-routing checks, and the
                        // label of logs and metrics
  Role role;            // the least role a token needs
  PlainHandler handler = nullptr;
  ReaderHandler reader_handler = nullptr;  // for bodies read as they stream in
};

std::vector<Route> RouteTable() {
  const std::string session = std::string("/v1/sessions/") + kId;
  return {
      {"POST", "/v1/sessions", "/v1/sessions", Role::kWrite, CreateSession},
      {"GET", "/v1/sessions", "/v1/sessions", Role::kRead, ListSessions},
      {"GET", session, "/v1/sessions/{id}", Role::kRead, GetSession},
      {"DELETE", session, "/v1/sessions/{id}", Role::kAdmin, DeleteSession},
      {"POST", session + "/poses", "/v1/sessions/{id}/poses", Role::kWrite, nullptr, PostPoses},
      {"GET", session + "/poses", "/v1/sessions/{id}/poses", Role::kRead, ListPoses},
      {"PATCH", session + "/poses/" + kNumber, "/v1/sessions/{id}/poses/{index}", Role::kWrite,
       PatchPose},
      {"POST", session + "/solve", "/v1/sessions/{id}/solve", Role::kWrite, PostSolve},
      {"GET", session + "/calibration", "/v1/sessions/{id}/calibration", Role::kRead,
       GetCalibration},
      {"GET", session + "/solves", "/v1/sessions/{id}/solves", Role::kRead, ListSolves},
      {"GET", session + "/solves/" + kNumber, "/v1/sessions/{id}/solves/{n}", Role::kRead,
       GetSolve},
      {"GET", "/healthz", "/healthz", Role::kRead, Healthz},
      {"GET", "/readyz", "/readyz", Role::kRead, Readyz},
      {"GET", "/metrics", "/metrics", Role::kRead, MetricsText},
      {"GET", "/v1/openapi.yaml", "/v1/openapi.yaml", Role::kRead, OpenApi},
      {"GET", "/", "/", Role::kRead, Dashboard},
      {"GET", "/ui/([A-Za-z0-9_-]{1,64}\\.[a-z]{1,8})", "/ui/{file}", Role::kRead, UiFile},
  };
}

// Paths anyone may read, token or not: probes and the dashboard page and files (it asks for a
// token itself).
bool IsPublic(const std::string& label) {
  return label == "/healthz" || label == "/readyz" || label == "/" || label == "/ui/{file}";
}

// One path segment against one segment of a route label: a literal, or a parameter with the
// same character rules as the route's regex ({id}: [A-Za-z0-9_-]{1,64}; {index}, {n}: 1 to 18
// digits; {file}: name.ext). Hand-written so the per-request check costs no regex.
bool SegmentMatches(std::string_view segment, std::string_view pattern) {
  auto all_of = [&](auto ok, std::string_view text) {
    for (char ch : text) {
      if (!ok(static_cast<unsigned char>(ch))) return false;
    }
    return true;
  };
  auto id_char = [](unsigned char ch) { return std::isalnum(ch) || ch == '_' || ch == '-'; };
  if (pattern == "{id}") return !segment.empty() && segment.size() <= 64 && all_of(id_char, segment);
  if (pattern == "{index}" || pattern == "{n}") {
    return !segment.empty() && segment.size() <= 18 &&
           all_of([](unsigned char ch) { return std::isdigit(ch) != 0; }, segment);
  }
  if (pattern == "{file}") {
    const auto dot = segment.rfind('.');
    if (dot == std::string_view::npos || dot == 0 || dot > 64) return false;
    const std::string_view ext = segment.substr(dot + 1);
    return all_of(id_char, segment.substr(0, dot)) && !ext.empty() && ext.size() <= 8 &&
           all_of([](unsigned char ch) { return std::islower(ch) != 0; }, ext);
  }
  return segment == pattern;
}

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

// What the pre-routing step learned about a request, for the logger that runs after it (same
// thread: cpp-httplib handles a request on one worker).
struct RequestScope {
  Clock::time_point start;
  const char* label = "unmatched";
};
thread_local RequestScope current_request;

const char* RoleName(Role role) {
  return role == Role::kAdmin ? "admin" : role == Role::kWrite ? "write" : "read";
}

// 401 / 403 written and true when the request may not proceed.
bool Unauthorized(const DaemonContext& ctx, const Route& route, const Request& req,
                  Response& res) {
  if (ctx.config.tokens.empty() || IsPublic(route.label)) return false;
  const std::string header = req.get_header_value("Authorization");
  const std::string prefix = "Bearer ";
  if (header.compare(0, prefix.size(), prefix) != 0) {
    res.set_header("WWW-Authenticate", "Bearer realm=\"handeye\"");
    WriteProblem(res, 401, "unauthorized", "Unauthorized",
                 "send Authorization: Bearer <token>");
    return true;
  }
  const std::string token = header.substr(prefix.size());
  for (const ApiToken& t : ctx.config.tokens) {
    if (t.token != token) continue;
    if (static_cast<int>(t.role) >= static_cast<int>(route.role)) return false;
    WriteProblem(res, 403, "forbidden", "Forbidden",
                 std::string("this token has the ") + RoleName(t.role) + " role; " +
                     route.method + " " + route.label + " needs " + RoleName(route.role));
    return true;
  }
  res.set_header("WWW-Authenticate", "Bearer realm=\"handeye\", error=\"invalid_token\"");
  WriteProblem(res, 401, "unauthorized", "Unauthorized", "unknown token");
  return true;
}

}  // namespace

void RegisterRoutes(httplib::Server& server, DaemonContext& ctx) {
  auto routes = std::make_shared<std::vector<Route>>(RouteTable());
  for (const Route& route : *routes) {
    DaemonContext* c = &ctx;
    const std::string method = route.method;
    if (route.reader_handler) {
      ReaderHandler h = route.reader_handler;
      auto call = [c, h](const Request& req, Response& res, const httplib::ContentReader& reader) {
        h(*c, req, res, reader);
      };
      if (method == "POST") server.Post(route.pattern, call);
      continue;
    }
    PlainHandler h = route.handler;
    auto call = [c, h](const Request& req, Response& res) { h(*c, req, res); };
    if (method == "GET") server.Get(route.pattern, call);
    if (method == "POST") server.Post(route.pattern, call);
    if (method == "PATCH") server.Patch(route.pattern, call);
    if (method == "DELETE") server.Delete(route.pattern, call);
  }

  server.set_pre_routing_handler([routes, &ctx](const Request& req, Response& res) {
    current_request = {Clock::now(), "unmatched"};
    std::string allowed;
    const Route* match = nullptr;
    for (const Route& r : *routes) {
      if (!PathMatchesLabel(req.path, r.label)) continue;
      current_request.label = r.label;
      allowed += (allowed.empty() ? "" : ", ") + std::string(r.method);
      if (req.method == r.method || (req.method == "HEAD" && std::string(r.method) == "GET")) {
        match = &r;
      }
    }
    // Refused here, the body is never read: the connection cannot carry another request.
    auto refused = [&] {
      if (HasBody(req)) res.set_header("Connection", "close");
      return httplib::Server::HandlerResponse::Handled;
    };
    if (!allowed.empty() && !match) {
      res.set_header("Allow", allowed);
      WriteProblem(res, 405, "method-not-allowed", "Method not allowed",
                   req.method + " is not allowed on " + current_request.label + " (allowed: " +
                       allowed + ")");
      return refused();
    }
    if (match && Unauthorized(ctx, *match, req, res)) return refused();
    return httplib::Server::HandlerResponse::Unhandled;
  });

  // Errors produced by cpp-httplib itself (404, 413, 400 on a bad request line) get a problem
  // body too; handlers' own problem bodies are left as they are.
  server.set_error_handler(httplib::Server::HandlerWithResponse([](const Request& req,
                                                                     Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    switch (res.status) {
      case 404:
        WriteProblem(res, 404, "not-found", "Not found", "no route for " + req.path);
        break;
      case 413:
        WriteProblem(res, 413, "payload-too-large", "Payload too large",
                     "the request body exceeds the daemon's limit");
        break;
      default:
        WriteProblem(res, res.status, "http-error", "HTTP error",
                     "the request could not be served (status " + std::to_string(res.status) + ")");
    }
    return httplib::Server::HandlerResponse::Handled;
  }));

  server.set_exception_handler([](const Request& req, Response& res, std::exception_ptr ep) {
    std::string what = "unknown exception";
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
    spdlog::error("{} {}: unhandled exception: {}", req.method, req.path, what);
    WriteProblem(res, 500, "internal-error", "Internal error", "the daemon hit an internal error");
  });

  server.set_logger([&ctx](const Request& req, const Response& res) {
    const double seconds =
        std::chrono::duration<double>(Clock::now() - current_request.start).count();
    ctx.metrics.RecordRequest(req.method, current_request.label, res.status, seconds);
    spdlog::info("{} {} {} {:.3f} ms", req.method, req.path, res.status, seconds * 1e3);
  });
}

}  // namespace handeye::server
