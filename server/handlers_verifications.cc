// POST and GET /v1/sessions/{id}/verifications (issue 15): a pose pair measured after a solve,
// tested against the camera pose the solve's X and Y predict; stored, never solved on.
#include "api/dataset_json.h"
#include "server/guidance_settings.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/session_json.h"
#include "server/solved_model.h"
#include "solver/verification.h"

namespace handeye::server {

namespace {

using nlohmann::json;

json VerificationJson(const storage::VerificationRecord& v) {
  json doc = json::parse(v.result_json, nullptr, false);
  if (!doc.is_object()) doc = json::object();
  doc["index"] = v.index;
  doc["created_at"] = FormatTime(v.created_at_ms);
  return doc;
}

}  // namespace

void PostVerification(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return;
  const std::optional<json> body = ParseJsonBody(req, res);
  if (!body) return;
  const Units units = SessionUnits(*session);
  std::string id;
  Result<PosePair> pair = ParsePairJson(*body, units, "", 0, &id);
  if (!pair) return WriteError(res, pair.error());
  auto model = LoadSolvedModel(*ctx.store, *session);
  if (!model) return WriteStorageError(res, model.status());
  if (!*model || !(*model)->covariance) {
    return WriteProblem(res, Problem::kNotReady, "a verification needs a solve to test against");
  }
  const SolvedModel& m = **model;
  const GuidanceSettings settings =
      GuidanceFromOptions(session->spec.solver.options_json, units.length);
  const VerificationResult result = VerifyPair(
      session->spec.configuration, m.X, m.Y, *m.covariance, m.noise, m.information.noise_scale2,
      pair->T_base_flange, pair->T_cam_target, settings.verification_alpha);
  const json outcome = {{"id", id.empty() ? json() : json(id)},
                        {"solve_number", m.solve_number},
                        {"verdict", result.drifted ? "drifted" : "consistent"},
                        {"rotation_deg", result.rotation_deg},
                        {"translation", result.translation_m / MetresPer(units.length)},
                        {"unit", LengthUnitName(units.length)},
                        {"mahalanobis", result.mahalanobis2},
                        {"p_value", result.p_value},
                        {"alpha", settings.verification_alpha}};
  storage::NewVerification verification;
  verification.solve_number = m.solve_number;
  verification.received_json = body->dump(-1, ' ', false, json::error_handler_t::replace);
  verification.result_json = outcome.dump();
  verification.drifted = result.drifted;
  auto stored = ctx.store->AddVerification(session->id, verification);
  if (!stored) return WriteStorageError(res, stored.status());
  WriteJson(res, 201, VerificationJson(*stored));
}

void ListVerifications(DaemonContext& ctx, const Request& req, Response& res) {
  int limit = 0;
  std::string cursor;
  if (!ReadPageParams(req, res, &limit, &cursor)) return;
  auto page = ctx.store->ListVerifications(req.matches[1], limit, cursor);
  if (!page) return WriteStorageError(res, page.status());
  json items = json::array();
  for (const storage::VerificationRecord& v : page->items) {
    json doc = VerificationJson(v);
    const json received = json::parse(v.received_json, nullptr, false);
    if (received.is_object()) {
      doc["robot"] = received.value("robot", json());
      doc["camera"] = received.value("camera", json());
    }
    items.push_back(std::move(doc));
  }
  WritePage(res, "verifications", std::move(items), page->next_cursor);
}

}  // namespace handeye::server
