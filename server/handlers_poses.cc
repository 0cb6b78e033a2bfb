#include <functional>

#include "api/dataset_json.h"
#include "api/json_text.h"
#include "api/pose_json.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/intake.h"
#include "server/pair_refusals.h"
#include "server/session_json.h"
#include "server/solved_model.h"
#include "server/stored_repairs.h"

namespace handeye::server {

namespace {

using nlohmann::json;

// One pair object validated into what the store takes; `path` is its JSON pointer. The store
// keeps the repaired (projected) rotations; what was repaired is re-read from received_json.
Result<storage::NewPair> ToNewPair(const json& pair, const Units& units, const std::string& path,
                                   const PoseParseOptions& options) {
  std::string id;
  Result<PosePair> parsed = ParsePairJson(pair, units, path, 0, &id, options);
  if (!parsed) return parsed.error();
  if (id.size() > storage::kMaxClientIdBytes) {
    return Error::InvalidInput(path + "/id", "at most " +
                                                 std::to_string(storage::kMaxClientIdBytes) +
                                                 " bytes, got " + std::to_string(id.size()));
  }
  storage::NewPair out;
  if (!id.empty()) out.client_id = id;
  out.received_json = pair.dump(-1, ' ', false, json::error_handler_t::replace);
  out.T_base_flange = parsed->T_base_flange;
  out.T_cam_target = parsed->T_cam_target;
  return out;
}

// Stores a validated batch; writes the storage failure or the conflict (`locate` gives where the
// pair at a batch position came from) and returns nullopt when nothing was stored.
std::optional<storage::AppendOutcome> Append(
    DaemonContext& ctx, const std::string& id, const std::vector<storage::NewPair>& pairs,
    Response& res, const std::function<PairLocation(std::size_t)>& locate) {
  auto outcome = ctx.store->AppendPairs(id, pairs);
  if (!outcome) {
    WriteStorageError(res, outcome.status());
    return std::nullopt;
  }
  if (const std::optional<storage::PairConflict>& conflict = outcome->conflict) {
    WritePairConflict(res, *conflict, locate(conflict->position),
                      locate(conflict->earlier_position));
    return std::nullopt;
  }
  ctx.metrics.RecordPosesStored(static_cast<std::size_t>(outcome->accepted));
  if (outcome->accepted > 0) ctx.OnPairsChanged(id);
  return *outcome;
}

// Pairs of a body (server/intake.h).
class PairBatch final : public IntakeBatch {
 public:
  PairBatch(DaemonContext& ctx, const storage::Session& session)
      : ctx_(ctx), session_id_(session.id), units_(SessionUnits(session)) {}
  std::optional<Error> Add(const json& pair, const std::string& path) override {
    Result<storage::NewPair> parsed = ToNewPair(pair, units_, path, IntakeOptions(ctx_));
    if (!parsed) return parsed.error();
    pairs_.push_back(std::move(*parsed));
    return std::nullopt;
  }
  bool Empty() const override { return pairs_.empty(); }
  std::optional<storage::AppendOutcome> Store(
      Response& res, const std::function<PairLocation(std::size_t)>& locate) override {
    std::optional<storage::AppendOutcome> outcome = Append(ctx_, session_id_, pairs_, res, locate);
    pairs_.clear();
    return outcome;
  }

 private:
  DaemonContext& ctx_;
  std::string session_id_;
  Units units_;
  std::vector<storage::NewPair> pairs_;
};

}  // namespace

void PostPoses(DaemonContext& ctx, const Request& req, Response& res,
               const httplib::ContentReader& content) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return DiscardBody(ctx, req, content, res);
  const std::string type = MediaType(req);
  if (session->spec.intake == storage::Intake::kStream) {
    WriteProblem(res, Problem::kConflict,
                 "session '" + session->id +
                     "' takes streams: POST its samples to .../streams/robot and "
                     ".../streams/camera");
    return DiscardBody(ctx, req, content, res);
  }
  if (type == kNdjson) {
    PairBatch batch(ctx, *session);
    return IngestNdjson(ctx, session->id, req, content, res, batch);
  }
  if (type != kJson) {
    WriteProblem(res, Problem::kUnsupportedMediaType,
                 "send application/json (one pair or {\"pairs\": [...]}) or "
                 "application/x-ndjson (one pair per line)");
    return DiscardBody(ctx, req, content, res);
  }
  std::string body;
  if (!ReadBody(req, content, ctx.config.body_limit_bytes, res, &body)) return;
  const std::optional<json> parsed = ParseJsonOr400(body, res);
  if (!parsed) return;
  PairBatch batch(ctx, *session);
  IngestJson(ctx, session->id, *parsed, "pairs", res, batch);
}

void ListPoses(DaemonContext& ctx, const Request& req, Response& res) {
  int limit = 0;
  std::string cursor;
  if (!ReadPageParams(req, res, &limit, &cursor)) return;
  auto page = ctx.store->ListPairs(req.matches[1], limit, cursor);
  if (!page) return WriteStorageError(res, page.status());
  json pairs = json::array();
  for (const storage::PairRecord& pair : page->items) pairs.push_back(PairToJson(pair));
  WritePage(res, "pairs", std::move(pairs), page->next_cursor);
}

void PatchPose(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<json> body = ParseJsonBody(req, res);
  if (!body) return;
  if (!body->is_object() || !body->contains("excluded") || !(*body)["excluded"].is_boolean() ||
      body->size() != 1) {
    return WriteValidationErrors(
        res, json::array(
                 {{{"path", "/excluded"}, {"message", "required: true or false, and only it"}}}));
  }
  std::int64_t index = 0;
  try {
    index = std::stoll(req.matches[2]);
  } catch (const std::exception&) {
    return WriteProblem(res, Problem::kNotFound, "no such pose index");
  }
  auto pair = ctx.store->SetExcluded(req.matches[1], index, (*body)["excluded"].get<bool>());
  if (!pair) return WriteStorageError(res, pair.status());
  ctx.OnPairsChanged(req.matches[1]);
  WriteJson(res, 200, PairToJson(*pair));
}

}  // namespace handeye::server
