// The checks a request passes before it is routed, run by server/routes.cc in this order: the
// framing of its body, its Host and Origin (probes exempt), its path against the route labels, its
// bearer token. A check that refuses writes the problem+json answer and returns true.
#pragma once

#include <string>
#include <string_view>

#include "server/config.h"
#include "server/daemon.h"
#include "server/handlers.h"
#include "server/request_guard.h"

namespace handeye::server {

// A request whose body cannot be delimited safely is answered before anything reads it, and its
// connection closed (RFC 9112 section 6): a Transfer-Encoding other than chunked, Transfer-Encoding
// together with Content-Length, a Content-Length that is not one decimal number (the forms of
// request smuggling: a proxy and the daemon would disagree on where the next request starts);
// more header fields than any client sends; a declared body beyond the limit (413 at once, where
// cpp-httplib would first read, say, 10 GB and throw them away). True when refused.
bool RefusedFraming(const DaemonContext& ctx, const Request& req, Response& res);

// 421 for a Host that does not name the daemon, 403 for a state-changing request from another
// origin (server/request_guard.h); the body is left unread, so the connection closes.
bool RefusedByGuard(const RequestGuard& guard, const Request& req, Response& res);

// Liveness and readiness reveal nothing and are asked by probes that send whatever Host they
// like (a container's address): exempt from the Host check as from tokens.
bool IsProbe(const std::string& path);

// A request path against a route label (a path template such as /v1/sessions/{id}/poses/{index}),
// segment by segment: a literal, or a parameter with the same character rules as the route's regex
// ({id}: [A-Za-z0-9_-]{1,64}; {index}, {n}: 1 to 18 digits; {stream}: robot or camera; {file}:
// name.ext). Hand-written so the per-request check costs no regex.
bool PathMatchesLabel(std::string_view path, std::string_view label);

// 401 / 403 written and true when the request may not proceed on the route `method` `label`,
// which needs at least `role`. Public routes (probes, the dashboard) and a daemon without tokens
// let every request through.
bool Unauthorized(const DaemonContext& ctx, const char* method, const char* label, Role role,
                  const Request& req, Response& res);

}  // namespace handeye::server
