// The route handlers. Each stays thin: parse with api/, call the store and the solver, write a
// document. Registered in server/routes.cc.
#pragma once

#include "server/daemon.h"
#include "server/httplib_include.h"

namespace handeye::server {

using Request = httplib::Request;
using Response = httplib::Response;

// Sessions (handlers_sessions.cc)
void CreateSession(DaemonContext& ctx, const Request& req, Response& res);
void ListSessions(DaemonContext& ctx, const Request& req, Response& res);
void GetSession(DaemonContext& ctx, const Request& req, Response& res);
void DeleteSession(DaemonContext& ctx, const Request& req, Response& res);

// Poses (handlers_poses.cc)
void PostPoses(DaemonContext& ctx, const Request& req, Response& res,
               const httplib::ContentReader& content);
void ListPoses(DaemonContext& ctx, const Request& req, Response& res);
void PatchPose(DaemonContext& ctx, const Request& req, Response& res);

// Streams of stream sessions (handlers_streams.cc); the stream is the route's second match.
void PostStreamSamples(DaemonContext& ctx, const Request& req, Response& res,
                       const httplib::ContentReader& content);
void ListStreamSamples(DaemonContext& ctx, const Request& req, Response& res);
void GetStreams(DaemonContext& ctx, const Request& req, Response& res);

// Solves (handlers_solves.cc)
void PostSolve(DaemonContext& ctx, const Request& req, Response& res);
void GetCalibration(DaemonContext& ctx, const Request& req, Response& res);
void ListSolves(DaemonContext& ctx, const Request& req, Response& res);
void GetSolve(DaemonContext& ctx, const Request& req, Response& res);

// Verifications (handlers_verifications.cc)
void PostVerification(DaemonContext& ctx, const Request& req, Response& res);
void ListVerifications(DaemonContext& ctx, const Request& req, Response& res);

// Suggestions (handlers_suggestions.cc)
void GetSuggestions(DaemonContext& ctx, const Request& req, Response& res);
void PostSuggestions(DaemonContext& ctx, const Request& req, Response& res);

// Operations (handlers_ops.cc)
// Prometheus text computed from the stored sessions at scrape time (session_gauges.cc):
// handeye_sessions{state="..."} for every state, and handeye_session_drifted{session="ID"} 1 for
// every session whose drift state is "drifted".
std::string SessionGaugesMetrics(DaemonContext& ctx);
void Healthz(DaemonContext& ctx, const Request& req, Response& res);
void Readyz(DaemonContext& ctx, const Request& req, Response& res);
void MetricsText(DaemonContext& ctx, const Request& req, Response& res);
void OpenApi(DaemonContext& ctx, const Request& req, Response& res);
void Dashboard(DaemonContext& ctx, const Request& req, Response& res);
void UiFile(DaemonContext& ctx, const Request& req, Response& res);  // GET /ui/{file}

// Shared by the handlers: the session of the {id} path parameter, or a 404 written.
std::optional<storage::Session> SessionOr404(DaemonContext& ctx, const Request& req, Response& res);
// The session document with its live status, or the failure written.
std::optional<nlohmann::json> SessionDocument(DaemonContext& ctx, const storage::Session& session,
                                              Response& res);

}  // namespace handeye::server
