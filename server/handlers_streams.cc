// Stream sessions (issue 16): the robot's and the camera's timed samples, and their summary.
#include <functional>

#include "api/stream_json.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/intake.h"
#include "server/pair_refusals.h"
#include "server/session_json.h"
#include "server/solved_model.h"
#include "server/stream_settings.h"
#include "server/stream_view.h"

namespace handeye::server {

namespace {

using nlohmann::json;

// 409 problem+json `conflict` for a sample at a stored (or earlier) time with another pose: names
// its `batch_index`, its time `t` and what it collides with.
void WriteSampleConflict(Response& res, storage::StreamKind stream,
                         const storage::PairConflict& conflict, const PairLocation& where) {
  std::string place = "sample " + std::to_string(conflict.position) + " of the batch";
  if (where.contains("line")) place += " (line " + std::to_string(where["line"].get<int>()) + ")";
  const std::string message = "t = " + conflict.client_id + " is taken in the " +
                              std::string(storage::StreamKindName(stream)) +
                              " stream: " + conflict.reason;
  WriteProblem(res, Problem::kConflict,
               place + ": " + message + ". Nothing of the batch was stored.",
               json::array({{{"path", where.value("path", "") + "/t"}, {"message", message}}}));
  json problem = json::parse(res.body);
  problem["batch_index"] = conflict.position;
  problem["t"] = std::stod(conflict.client_id);
  if (conflict.index >= 0) {
    problem["stored_index"] = conflict.index;
  } else {
    problem["earlier_batch_index"] = conflict.earlier_position;
  }
  if (where.contains("line")) problem["line"] = where["line"];
  res.set_content(problem.dump(-1, ' ', false, json::error_handler_t::replace), kProblemJson);
}

// The samples of one stream in a body (server/intake.h).
class SampleBatch final : public IntakeBatch {
 public:
  SampleBatch(DaemonContext& ctx, const storage::Session& session, storage::StreamKind stream)
      : ctx_(ctx), session_id_(session.id), units_(SessionUnits(session)), stream_(stream) {}

  std::optional<Error> Add(const json& item, const std::string& path) override {
    Result<TimedPose> parsed = ParseStreamSample(item, units_, path, IntakeOptions(ctx_));
    if (!parsed) return parsed.error();
    samples_.push_back(
        {parsed->t_s, item.dump(-1, ' ', false, json::error_handler_t::replace), parsed->pose});
    return std::nullopt;
  }
  bool Empty() const override { return samples_.empty(); }
  std::optional<storage::AppendOutcome> Store(
      Response& res, const std::function<PairLocation(std::size_t)>& locate) override {
    auto outcome = ctx_.store->AppendStreamSamples(session_id_, stream_, samples_);
    samples_.clear();
    if (!outcome) {
      WriteStorageError(res, outcome.status());
      return std::nullopt;
    }
    if (const std::optional<storage::PairConflict>& conflict = outcome->conflict) {
      WriteSampleConflict(res, stream_, *conflict, locate(conflict->position));
      return std::nullopt;
    }
    ctx_.metrics.RecordPosesStored(static_cast<std::size_t>(outcome->accepted));
    if (outcome->accepted > 0) ctx_.OnPairsChanged(session_id_);
    return *outcome;
  }

 private:
  DaemonContext& ctx_;
  std::string session_id_;
  Units units_;
  storage::StreamKind stream_;
  std::vector<storage::NewStreamSample> samples_;
};

storage::StreamKind StreamOf(const Request& req) {
  return storage::ParseStreamKind(req.matches[2].str()).value_or(storage::StreamKind::kRobot);
}

// Stream routes answer 409 for a session that takes pairs.
bool TakesStreams(const storage::Session& session, Response& res) {
  if (session.spec.intake == storage::Intake::kStream) return true;
  WriteProblem(res, Problem::kConflict,
               "session '" + session.id +
                   "' takes pose pairs (POST .../poses); create a session with \"pairing\": "
                   "\"stream\" for streams");
  return false;
}

}  // namespace

void PostStreamSamples(DaemonContext& ctx, const Request& req, Response& res,
                       const httplib::ContentReader& content) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return DiscardBody(ctx, req, content, res);
  if (!TakesStreams(*session, res)) return DiscardBody(ctx, req, content, res);
  SampleBatch batch(ctx, *session, StreamOf(req));
  const std::string type = MediaType(req);
  if (type == kNdjson) return IngestNdjson(ctx, session->id, req, content, res, batch);
  if (type != kJson) {
    WriteProblem(res, Problem::kUnsupportedMediaType,
                 "send application/json (one sample {\"t\", \"pose\"} or {\"samples\": [...]}) "
                 "or application/x-ndjson (one sample per line)");
    return DiscardBody(ctx, req, content, res);
  }
  std::string body;
  if (!ReadBody(req, content, ctx.config.body_limit_bytes, res, &body)) return;
  const std::optional<json> parsed = ParseJsonOr400(body, res);
  if (parsed) IngestJson(ctx, session->id, *parsed, "samples", res, batch);
}

void ListStreamSamples(DaemonContext& ctx, const Request& req, Response& res) {
  int limit = 0;
  std::string cursor;
  if (!ReadPageParams(req, res, &limit, &cursor)) return;
  auto page = ctx.store->ListStreamSamples(req.matches[1], StreamOf(req), limit, cursor);
  if (!page) return WriteStorageError(res, page.status());
  json samples = json::array();
  for (const storage::StreamSampleRecord& sample : page->items) {
    samples.push_back(StreamSampleRecordToJson(sample));
  }
  WritePage(res, "samples", std::move(samples), page->next_cursor);
}

void GetStreams(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session || !TakesStreams(*session, res)) return;
  auto streams = ctx.store->GetSessionStreams(session->id);
  if (!streams) return WriteStorageError(res, streams.status());
  auto latest = ctx.store->LatestSolve(session->id);
  if (!latest) return WriteStorageError(res, latest.status());
  WriteJson(res, 200, StreamViewJson(*streams, *latest));
}

}  // namespace handeye::server
