#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "server/calibration_views.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/motion_residuals.h"
#include "server/session_json.h"
#include "server/session_solver.h"
#include "server/solve_pruning.h"

namespace handeye::server {

namespace {

using nlohmann::json;

// A manual solve takes the session's solve claim as a background one does, so that no two solves
// of a session run at once, on this daemon or another one on the same database. A solve in
// progress is waited for (up to `wait`): it ends in seconds. False after the wait, with the
// problem written.
bool ClaimForManualSolve(DaemonContext& ctx, const std::string& id, Response& res,
                         std::chrono::milliseconds wait = std::chrono::seconds(20)) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  for (;;) {
    const auto claimed =
        ctx.store->ClaimSolve(id, std::chrono::seconds(ctx.config.solve_claim_lease_s));
    if (!claimed) {
      WriteStorageError(res, claimed.status());
      return false;
    }
    if (*claimed) return true;
    if (std::chrono::steady_clock::now() > deadline) {
      WriteProblem(res, Problem::kSolving,
                   "another solve of this session is still running; ask again when it has ended");
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace

void PostSolve(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return;
  const std::optional<CalibrationView> view = ReadCalibrationView(req, res, false);
  if (!view) return;
  json body = nullptr;
  if (!req.body.empty()) {
    const std::optional<json> parsed = ParseJsonBody(req, res);
    if (!parsed) return;
    body = *parsed;
  }
  Result<storage::SolverSettings> settings =
      ParseSolveRequest(body, session->spec.solver, session->spec.length_unit);
  if (!settings) return WriteError(res, settings.error());
  if (!ClaimForManualSolve(ctx, session->id, res)) return;
  auto outcome = [&] {
    const CalibrationBodyCache::Change change(ctx.calibration_cache, session->id);
    return SolveAndRecord(*ctx.store, session->id, storage::SolveTrigger::kManual, *settings,
                          &ctx.warm_starts);
  }();
  if (auto released = ctx.store->ReleaseSolve(session->id); !released.ok()) {
    spdlog::warn("session {}: claim not released (it expires with its lease): {}", session->id,
                 released.ToString());
  }
  if (!outcome) return WriteStorageError(res, outcome.status());
  PruneAfterSolve(*ctx.store, session->id, *outcome, ctx.config.keep_solve_documents);
  // Its pairs changed while it ran: the document (marked stale) is not the latest calibration,
  // and the session is evaluated again on its current pairs.
  if (outcome->stale) ctx.OnPairsChanged(session->id);
  ctx.metrics.RecordSolve("manual", std::string(storage::SessionStateName(outcome->state)),
                          outcome->seconds);
  if (outcome->state != storage::SessionState::kSolved) {
    return WriteProblem(res, ProblemForSolveState(outcome->state), outcome->reason);
  }
  WriteCalibration(res, outcome->calibration, *view);
}

namespace {

// Adds the per-motion rows to a document stored without them, formed again from the session's
// pairs (server/motion_residuals.h); false with the problem written when they cannot be.
bool AddMotionResiduals(DaemonContext& ctx, const storage::Session& session, json& document,
                        Response& res) {
  if (!NeedsMotionResiduals(document)) return true;
  auto pairs = ctx.store->GetPairs(session.id);
  if (!pairs) {
    WriteStorageError(res, pairs.status());
    return false;
  }
  std::string why;
  std::optional<json> rows = RebuildMotionResiduals(session, *pairs, document, &why);
  if (!rows) {
    WriteProblem(res, Problem::kMotionsUnavailable,
                 "the per-motion residuals of this solve cannot be formed again: " + why);
    return false;
  }
  document["residuals"]["per_motion"] = std::move(*rows);
  return true;
}

// The latest calibration of `session` in the view, or the problem (409 while there is none).
void RenderCalibration(DaemonContext& ctx, const storage::Session& session,
                       const CalibrationView& view, Response& res) {
  auto latest = ctx.store->LatestSolve(session.id);
  if (!latest) return WriteStorageError(res, latest.status());
  if (!*latest) {
    auto status = ctx.status_cache.Get(*ctx.store, session);
    if (!status) return WriteStorageError(res, status.status());
    const std::string reason = !session.state_reason.empty() ? session.state_reason
                               : status->diagnostics.ready ? "ready: the solve is queued or running"
                                                           : status->diagnostics.reason;
    return WriteProblem(res, Problem::kNotReady, reason);
  }
  json document = CalibrationJsonForView((*latest)->calibration_json, view);
  if (view.include_motions && !AddMotionResiduals(ctx, session, document, res)) return;
  WriteCalibration(res, std::move(document), view);
}

void WriteKept(Response& res, const CalibrationBodyCache::Body& body) {
  res.status = 200;
  res.set_header("ETag", body.etag);
  res.set_content(body.text, body.content_type);
}

}  // namespace

// A kept body is served without reading the store, unless other processes write it (their solves
// are not seen here: the body must then be of the session's current revision).
void GetCalibration(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<CalibrationView> view = ReadCalibrationView(req, res, true);
  if (!view) return;
  const std::string id = req.matches[1], key = ViewKey(*view);
  const bool shared = ctx.store->SharedByProcesses();
  if (!shared) {
    if (auto kept = ctx.calibration_cache.Find(id, key)) return WriteKept(res, *kept);
  }
  const CalibrationBodyCache::Ticket ticket = ctx.calibration_cache.Start();
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return;
  if (shared) {
    auto kept = ctx.calibration_cache.Find(id, key, session->revision);
    if (kept) return WriteKept(res, *kept);
  }
  RenderCalibration(ctx, *session, *view, res);
  if (res.status != 200) return;
  const std::string etag = "\"" + std::to_string(session->revision) + "\"";
  res.set_header("ETag", etag);
  ctx.calibration_cache.Keep(id, key, ticket, session->revision,
                             {res.body, res.get_header_value("Content-Type"), etag});
}

void ListSolves(DaemonContext& ctx, const Request& req, Response& res) {
  int limit = 0;
  std::string cursor;
  if (!ReadPageParams(req, res, &limit, &cursor)) return;
  auto page = ctx.store->ListSolves(req.matches[1], limit, cursor);
  if (!page) return WriteStorageError(res, page.status());
  json solves = json::array();
  for (const storage::SolveRecord& solve : page->items) solves.push_back(SolveSummaryJson(solve));
  WritePage(res, "solves", std::move(solves), page->next_cursor);
}

void GetSolve(DaemonContext& ctx, const Request& req, Response& res) {
  std::int64_t number = 0;
  try {
    number = std::stoll(req.matches[2]);
  } catch (const std::exception&) {
    return WriteProblem(res, Problem::kNotFound, "no such solve");
  }
  const std::optional<CalibrationView> view = ReadCalibrationView(req, res, false);
  if (!view) return;
  // The session only to form per-motion rows again (its settings and pairs).
  std::optional<storage::Session> session;
  if (view->include_motions && !(session = SessionOr404(ctx, req, res))) return;
  auto solve = ctx.store->GetSolve(req.matches[1], number);
  if (!solve) return WriteStorageError(res, solve.status());
  json doc = SolveSummaryJson(*solve);
  doc["options"] = json::parse(solve->options_json, nullptr, false);
  if (IsPrunedDocument(json::parse(solve->calibration_json, nullptr, false))) {
    doc["pruned"] = true;  // only its summary is kept (--keep-solve-documents)
  } else {
    doc["calibration"] = CalibrationJsonForView(solve->calibration_json, *view);
    if (view->include_motions && !AddMotionResiduals(ctx, *session, doc["calibration"], res)) {
      return;
    }
  }
  WriteJson(res, 200, doc);
}

}  // namespace handeye::server
