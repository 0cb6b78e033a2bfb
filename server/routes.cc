// Every route of the daemon in one table, one list per resource, and the concerns that cut across
// them: the checks before routing (server/routes_checks.h: body framing, Host and Origin, bearer
// tokens), 405 for a known path with the wrong method, bodies read within the limit, problem+json
// for every error (never an HTML page), the access log line and the request metrics.
#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "server/daemon.h"
#include "server/deadline_server.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/request_guard.h"
#include "server/routes_checks.h"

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

// The route table, one group per resource, in the order cpp-httplib tries them and the Allow
// header lists their methods.

std::string SessionPath() { return std::string("/v1/sessions/") + kId; }

std::vector<Route> SessionRoutes() {
  const std::string session = SessionPath();
  return {
      {"POST", "/v1/sessions", "/v1/sessions", Role::kWrite, CreateSession},
      {"GET", "/v1/sessions", "/v1/sessions", Role::kRead, ListSessions},
      {"GET", session, "/v1/sessions/{id}", Role::kRead, GetSession},
      {"DELETE", session, "/v1/sessions/{id}", Role::kAdmin, DeleteSession},
  };
}

std::vector<Route> PoseRoutes() {
  const std::string session = SessionPath();
  return {
      {"POST", session + "/poses", "/v1/sessions/{id}/poses", Role::kWrite, nullptr, PostPoses},
      {"GET", session + "/poses", "/v1/sessions/{id}/poses", Role::kRead, ListPoses},
      {"PATCH", session + "/poses/" + kNumber, "/v1/sessions/{id}/poses/{index}", Role::kWrite,
       PatchPose},
  };
}

std::vector<Route> StreamRoutes() {
  const std::string session = SessionPath();
  return {
      {"POST", session + "/streams/(robot|camera)", "/v1/sessions/{id}/streams/{stream}",
       Role::kWrite, nullptr, PostStreamSamples},
      {"GET", session + "/streams/(robot|camera)", "/v1/sessions/{id}/streams/{stream}",
       Role::kRead, ListStreamSamples},
      {"GET", session + "/streams", "/v1/sessions/{id}/streams", Role::kRead, GetStreams},
  };
}

std::vector<Route> SolveRoutes() {
  const std::string session = SessionPath();
  return {
      {"POST", session + "/solve", "/v1/sessions/{id}/solve", Role::kWrite, PostSolve},
      {"GET", session + "/calibration", "/v1/sessions/{id}/calibration", Role::kRead,
       GetCalibration},
      {"GET", session + "/solves", "/v1/sessions/{id}/solves", Role::kRead, ListSolves},
      {"GET", session + "/solves/" + kNumber, "/v1/sessions/{id}/solves/{n}", Role::kRead,
       GetSolve},
  };
}

// Checking a calibration (verifications) and choosing the next poses (suggestions).
std::vector<Route> GuidanceRoutes() {
  const std::string session = SessionPath();
  return {
      {"POST", session + "/verifications", "/v1/sessions/{id}/verifications", Role::kWrite,
       PostVerification},
      {"GET", session + "/verifications", "/v1/sessions/{id}/verifications", Role::kRead,
       ListVerifications},
      {"GET", session + "/suggestions", "/v1/sessions/{id}/suggestions", Role::kRead,
       GetSuggestions},
      {"POST", session + "/suggestions", "/v1/sessions/{id}/suggestions", Role::kRead,
       PostSuggestions},
  };
}

// Probes, metrics, the API document and the dashboard.
std::vector<Route> OperationRoutes() {
  return {
      {"GET", "/healthz", "/healthz", Role::kRead, Healthz},
      {"GET", "/readyz", "/readyz", Role::kRead, Readyz},
      {"GET", "/metrics", "/metrics", Role::kRead, MetricsText},
      {"GET", "/v1/openapi.yaml", "/v1/openapi.yaml", Role::kRead, OpenApi},
      {"GET", "/", "/", Role::kRead, Dashboard},
      {"GET", "/ui/([A-Za-z0-9_-]{1,64}\\.[a-z]{1,8})", "/ui/{file}", Role::kRead, UiFile},
  };
}

std::vector<Route> RouteTable() {
  std::vector<Route> table;
  for (auto group :
       {SessionRoutes, PoseRoutes, StreamRoutes, SolveRoutes, GuidanceRoutes, OperationRoutes}) {
    std::vector<Route> part = group();
    table.insert(table.end(), std::make_move_iterator(part.begin()),
                 std::make_move_iterator(part.end()));
  }
  return table;
}

// What the pre-routing step learned about a request, for the post-routing step and the logger
// that run after it (same thread: cpp-httplib handles a request on one worker).
struct RequestScope {
  Clock::time_point start;
  const char* label = "unmatched";
  bool counted = false;  // the request metrics have it
};
thread_local RequestScope current_request;

// The dashboard's policy, on every response under / and /ui/ (errors and 304 too): the page
// loads nothing from any other origin, and no other page may frame it (clickjacking).
constexpr const char* kDashboardPolicy =
    "default-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; "
    "connect-src 'self'; frame-ancestors 'none'";

bool IsDashboardPath(const std::string& path) { return path == "/" || path.rfind("/ui/", 0) == 0; }

// A handler for a method that may carry a body. Every such route is read with a content reader, so
// that the daemon reads the body, not cpp-httplib: it would read a chunked body whole, whatever
// its size, and wait for the connection to close when a POST declares no length. A plain handler
// gets the body read within the limit, in a copy of the request.
httplib::Server::HandlerWithContentReader BodyHandler(DaemonContext* c, const Route& route) {
  if (route.reader_handler) {
    ReaderHandler h = route.reader_handler;
    return [c, h](const Request& req, Response& res, const httplib::ContentReader& reader) {
      h(*c, req, res, reader);
    };
  }
  PlainHandler h = route.handler;
  return [c, h](const Request& req, Response& res, const httplib::ContentReader& reader) {
    Request with_body = req;
    if (!ReadBody(req, reader, c->config.body_limit_bytes, res, &with_body.body)) return;
    h(*c, with_body, res);
  };
}

void RegisterHandlers(httplib::Server& server, DaemonContext& ctx,
                      const std::vector<Route>& routes) {
  for (const Route& route : routes) {
    DaemonContext* c = &ctx;
    const std::string method = route.method;
    if (method == "GET") {
      PlainHandler h = route.handler;
      server.Get(route.pattern, [c, h](const Request& req, Response& res) { h(*c, req, res); });
      continue;
    }
    const httplib::Server::HandlerWithContentReader call = BodyHandler(c, route);
    if (method == "POST") server.Post(route.pattern, call);
    if (method == "PATCH") server.Patch(route.pattern, call);
    if (method == "DELETE") server.Delete(route.pattern, call);
  }
}

// The route whose label the path matches and whose method is the request's (HEAD serves as GET),
// or nullptr; `allowed` gets the methods of every route on the path (empty: no route has it),
// and current_request.label the path's label.
const Route* MatchRoute(const std::vector<Route>& routes, const Request& req,
                        std::string& allowed) {
  const Route* match = nullptr;
  for (const Route& r : routes) {
    if (!PathMatchesLabel(req.path, r.label)) continue;
    current_request.label = r.label;
    allowed += (allowed.empty() ? "" : ", ") + std::string(r.method);
    if (req.method == r.method || (req.method == "HEAD" && std::string(r.method) == "GET")) {
      match = &r;
    }
  }
  return match;
}

// Before routing: framing, Host and Origin, 404 and 405, a body where none is taken, and tokens.
// Handled when the request was answered here.
httplib::Server::HandlerResponse PreRoute(const std::vector<Route>& routes,
                                          const RequestGuard& guard, const DaemonContext& ctx,
                                          const Request& req, Response& res) {
  current_request = {Clock::now(), "unmatched"};
  if (RefusedFraming(ctx, req, res)) return httplib::Server::HandlerResponse::Handled;
  if (!IsProbe(req.path) && RefusedByGuard(guard, req, res)) {
    return httplib::Server::HandlerResponse::Handled;
  }
  std::string allowed;
  const Route* match = MatchRoute(routes, req, allowed);
  // Refused here, the body is never read: the connection cannot carry another request.
  auto refused = [&] {
    if (HasBody(req)) CloseAfterResponse(res);
    return httplib::Server::HandlerResponse::Handled;
  };
  if (!allowed.empty() && !match) {
    res.set_header("Allow", allowed);
    WriteProblem(
        res, Problem::kMethodNotAllowed,
        req.method + " is not allowed on " + current_request.label + " (allowed: " + allowed + ")");
    return refused();
  }
  if (!match) {  // answered here: cpp-httplib would read the body first, a chunked one whole
    WriteProblem(res, Problem::kNotFound, "no route for " + req.path);
    return refused();
  }
  if (HasBody(req) && std::string_view(match->method) == "GET") {  // HEAD too
    WriteProblem(res, Problem::kBadRequest, req.method + " " + match->label + " takes no body");
    return refused();
  }
  if (Unauthorized(ctx, match->method, match->label, match->role, req, res)) return refused();
  return httplib::Server::HandlerResponse::Unhandled;
}

void AddDashboardPolicy(const Request& req, Response& res) {
  if (IsDashboardPath(req.path)) res.set_header("Content-Security-Policy", kDashboardPolicy);
}

// Errors produced by cpp-httplib itself (404, 413, 400 on a bad request line, 414) get a problem
// body too; handlers' own problem bodies (in res.body, or sent by CloseAfterResponse's content
// provider) are left as they are.
httplib::Server::HandlerResponse AnswerServerError(const Request& req, Response& res) {
  if (!res.body.empty() || res.content_provider_) {
    return httplib::Server::HandlerResponse::Unhandled;
  }
  switch (res.status) {
    case 404:
      WriteProblem(res, Problem::kNotFound, "no route for " + req.path);
      break;
    case 413:
      WriteProblem(res, Problem::kPayloadTooLarge, "the request body exceeds the daemon's limit");
      break;
    case 400:  // cpp-httplib could not parse the request line or a header
      WriteProblem(res, Problem::kBadRequest,
                   "the request line or a header is malformed, or a header line is longer "
                   "than 8192 bytes");
      break;
    case 414:
      WriteProblem(res, Problem::kUriTooLong, "the request line is longer than 8192 bytes");
      break;
    default:
      WriteProblemWithStatus(
          res, res.status, Problem::kHttpError,
          "the request could not be served (status " + std::to_string(res.status) + ")");
  }
  // After a request cpp-httplib could not parse, the rest of it (headers, a body) must not be
  // taken for the next request.
  if (res.status == 400 || res.status == 414) CloseAfterResponse(res);
  return httplib::Server::HandlerResponse::Handled;
}

// The last resort: a 500 problem, and the exception's message in the log, not in the response.
void AnswerException(const Request& req, Response& res, const std::exception_ptr& ep) {
  std::string what = "unknown exception";
  try {
    if (ep) std::rethrow_exception(ep);
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
  }
  spdlog::error("{} {}: unhandled exception: {}", req.method, req.path, what);
  WriteProblem(res, Problem::kInternalError, "the daemon hit an internal error");
}

// The request metrics, labelled by route. Counted as the response is about to be sent, not
// after it (the logger): a client that has its response and asks /metrics next, on another
// connection, must find its request counted. The latency is to the response's first byte.
// The status the client sees: a request cut by a deadline was answered 408 by the stream.
int AnsweredStatus(const Response& res) { return CurrentRequestTimedOut() ? 408 : res.status; }

// Seconds since routing began; nullopt for a request refused before routing (unparsable, or cut
// by a deadline): no start time to measure from.
std::optional<double> SecondsSinceRouting() {
  if (current_request.start == Clock::time_point{}) return std::nullopt;
  return std::chrono::duration<double>(Clock::now() - current_request.start).count();
}

void CountRequest(DaemonContext& ctx, const Request& req, const Response& res) {
  if (current_request.counted) return;
  current_request.counted = true;
  ctx.metrics.RecordRequest(req.method, current_request.label, AnsweredStatus(res),
                            SecondsSinceRouting().value_or(0.0));
}

// Every response, errors and 304 included, just before cpp-httplib writes it.
void BeforeResponse(DaemonContext& ctx, const Request& req, Response& res) {
  AddDashboardPolicy(req, res);
  CountRequest(ctx, req, res);
}

// The access log line, once the response is sent.
void LogRequest(DaemonContext& ctx, const Request& req, const Response& res) {
  CountRequest(ctx, req, res);  // a response that skipped the post-routing step
  const int status = AnsweredStatus(res);
  if (const std::optional<double> seconds = SecondsSinceRouting()) {
    spdlog::info("{} {} {} {:.3f} ms", req.method, req.path, status, *seconds * 1e3);
  } else {
    spdlog::info("{} {} {} (not routed)", req.method, req.path, status);
  }
  current_request = RequestScope{};  // the next request on this worker starts afresh
}

}  // namespace

void RegisterRoutes(httplib::Server& server, DaemonContext& context) {
  auto routes = std::make_shared<const std::vector<Route>>(RouteTable());
  RegisterHandlers(server, context, *routes);
  auto guard = std::make_shared<const RequestGuard>(AllowedHostNames(context.config),
                                                    !context.config.tls_cert.empty());
  server.set_pre_routing_handler([routes, guard, &context](const Request& req, Response& res) {
    return PreRoute(*routes, *guard, context, req, res);
  });
  server.set_post_routing_handler(
      [&context](const Request& req, Response& res) { BeforeResponse(context, req, res); });
  server.set_error_handler(httplib::Server::HandlerWithResponse(AnswerServerError));
  server.set_exception_handler(AnswerException);
  server.set_logger(
      [&context](const Request& req, const Response& res) { LogRequest(context, req, res); });
}

}  // namespace handeye::server
