// GET and POST /v1/sessions/{id}/suggestions (issue 15): where to stop next.
#include <charconv>

#include "api/pose_json.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/suggestions.h"

namespace handeye::server {

namespace {

using nlohmann::json;

constexpr int kDefaultCount = 3, kMaxCount = 10;

// The stops the session holds (excluded ones left out), for the default plan.
std::optional<std::vector<PosePair>> IncludedStops(DaemonContext& ctx, const std::string& id,
                                                   Response& res) {
  auto pairs = ctx.store->GetPairs(id);
  if (!pairs) {
    WriteStorageError(res, pairs.status());
    return std::nullopt;
  }
  std::vector<PosePair> stops;
  for (const storage::PairRecord& r : *pairs) {
    if (!r.excluded) stops.push_back({r.T_base_flange, r.T_cam_target, static_cast<int>(r.index)});
  }
  return stops;
}

void Answer(DaemonContext& ctx, const storage::Session& session,
            const std::optional<std::vector<Pose>>& candidates, int count, Response& res) {
  auto model = LoadSolvedModel(*ctx.store, session);
  if (!model) return WriteStorageError(res, model.status());
  const std::optional<std::vector<PosePair>> stops = IncludedStops(ctx, session.id, res);
  if (!stops) return;
  Result<json> doc = SuggestionsDocument(session, *model, *stops, candidates, count);
  if (!doc) return WriteProblem(res, Problem::kNoSuggestions, doc.error().message);
  WriteJson(res, 200, *doc);
}

std::optional<Error> ReadCount(const json& value, const std::string& path, int* count) {
  if (!value.is_number_integer() || value.get<std::int64_t>() < 1 ||
      value.get<std::int64_t>() > kMaxCount) {
    return Error::InvalidInput(path, "must be an integer from 1 to 10");
  }
  *count = static_cast<int>(value.get<std::int64_t>());
  return std::nullopt;
}

}  // namespace

void GetSuggestions(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return;
  int count = kDefaultCount;
  if (req.has_param("count")) {
    const std::string text = req.get_param_value("count");
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || value < 1 || value > kMaxCount) {
      return WriteProblem(res, Problem::kBadRequest, "count must be an integer from 1 to 10");
    }
    count = value;
  }
  Answer(ctx, *session, std::nullopt, count, res);
}

void PostSuggestions(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return;
  const std::optional<json> body = ParseJsonBody(req, res);
  if (!body) return;
  if (!body->is_object()) return WriteError(res, TypeError("", "object", *body));
  for (const auto& [key, value] : body->items()) {
    if (key != "candidates" && key != "count") {
      return WriteError(
          res, Error::InvalidInput(JsonPointerChild("", key), "unknown field '" + key + "'"));
    }
  }
  int count = kDefaultCount;
  if (body->contains("count")) {
    if (auto e = ReadCount((*body)["count"], "/count", &count)) return WriteError(res, *e);
  }
  const json& list = body->value("candidates", json());
  if (!list.is_array() || list.empty()) {
    return WriteError(res,
                      Error::InvalidInput("/candidates", "must be a non-empty array of poses"));
  }
  if (list.size() > 10000) {
    return WriteError(res, Error::InvalidInput("/candidates", "at most 10000 candidates"));
  }
  const Units units = SessionUnits(*session);
  std::vector<Pose> candidates;
  for (std::size_t k = 0; k < list.size(); ++k) {
    Result<Pose> pose = ParsePose(list[k], units, "/candidates/" + std::to_string(k));
    if (!pose) return WriteError(res, pose.error());
    candidates.push_back(*pose);
  }
  Answer(ctx, *session, candidates, count, res);
}

}  // namespace handeye::server
