#include <cstring>
#include <functional>

#include "api/dataset_json.h"
#include "api/json_text.h"
#include "api/pose_json.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/pair_refusals.h"
#include "server/session_json.h"
#include "server/solved_model.h"
#include "server/stored_repairs.h"

namespace handeye::server {

namespace {

using nlohmann::json;

// Invalid pairs (or NDJSON lines) listed with their errors in one response; the rest are counted.
// A body of 8 MiB holds 4 million invalid pairs like `1,`: listing them all would answer with
// hundreds of megabytes, built in gigabytes of memory.
constexpr std::size_t kMaxListedRejections = 100;

PoseParseOptions IntakeOptions(const DaemonContext& ctx) {
  PoseParseOptions options;
  options.tolerance = ctx.config.pose_tolerance;
  return options;
}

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

// The light status a POST answers with: polling clients read the full one from GET.
json BriefSession(DaemonContext& ctx, const std::string& id) {
  auto session = ctx.store->GetSession(id);
  if (!session) return nullptr;
  return {{"id", session->id},
          {"pose_count", session->pair_count},
          {"state", storage::SessionStateName(session->state)},
          {"state_reason", session->state_reason},
          {"revision", session->revision}};
}

// After an early answer: reads the body away so that a keep-alive connection stays usable, or
// closes the connection when the body is too large to bother. (A declared Content-Length beyond
// the limit never gets here: the pre-routing step refuses it.)
void DiscardBody(const DaemonContext& ctx, const Request& req,
                 const httplib::ContentReader& content, Response& res) {
  if (!HasBody(req)) return;
  std::size_t received = 0;
  const bool read = content([&](const char*, std::size_t length) {
    received += length;
    return received <= ctx.config.body_limit_bytes;
  });
  if (!read) CloseAfterResponse(res);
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

void PostPosesJson(DaemonContext& ctx, const storage::Session& session, const json& body,
                   Response& res) {
  const Units units = SessionUnits(session);
  const bool batch = body.is_object() && body.contains("pairs");
  if (batch && body.size() != 1) {
    return WriteValidationErrors(
        res, json::array({{{"path", ""}, {"message", "a batch holds only \"pairs\""}}}));
  }
  if (batch && !body["pairs"].is_array()) {
    return WriteValidationError(res, TypeError("/pairs", "array", body["pairs"]));
  }
  std::vector<storage::NewPair> pairs;
  json errors = json::array();
  std::size_t invalid = 0;
  auto add = [&](const json& pair, const std::string& path) {
    Result<storage::NewPair> parsed = ToNewPair(pair, units, path, IntakeOptions(ctx));
    if (parsed) {
      pairs.push_back(std::move(*parsed));
    } else if (++invalid <= kMaxListedRejections) {
      errors.push_back({{"path", parsed.error().path}, {"message", parsed.error().message}});
    }
  };
  if (batch) {
    for (std::size_t k = 0; k < body["pairs"].size(); ++k)
      add(body["pairs"][k], "/pairs/" + std::to_string(k));
  } else {
    add(body, "");
  }
  if (invalid > kMaxListedRejections) {  // atomic: nothing stored
    return WriteProblem(res, 422, "invalid-input", "Invalid input",
                        std::to_string(invalid) + " invalid pairs; the first " +
                            std::to_string(kMaxListedRejections) + " are listed",
                        errors);
  }
  if (!errors.empty()) return WriteValidationErrors(res, errors);  // atomic: nothing stored
  const auto locate = [batch](std::size_t k) -> PairLocation {
    return {{"path", batch ? "/pairs/" + std::to_string(k) : std::string()}};
  };
  const std::optional<storage::AppendOutcome> outcome = Append(ctx, session.id, pairs, res, locate);
  if (!outcome) return;
  json indices = json::array();
  for (const auto& item : outcome->items) indices.push_back(item.index);
  WriteJson(res, 201,
            {{"accepted", outcome->accepted},
             {"duplicates", outcome->duplicates},
             {"indices", indices},
             {"session", BriefSession(ctx, session.id)}});
}

// NDJSON: one pair per line, possibly streamed in chunks. Valid lines are stored as each chunk
// completes (one transaction per chunk); every line is answered with its index or its errors.
void PostPosesNdjson(DaemonContext& ctx, const storage::Session& session, const Request& req,
                     const httplib::ContentReader& content, Response& res) {
  const Units units = SessionUnits(session);
  json results = json::array();
  int accepted = 0, duplicates = 0, rejected = 0;
  std::size_t unlisted = 0;  // rejected lines beyond kMaxListedRejections
  std::string pending;
  std::int64_t line_number = 0;
  std::size_t received = 0;
  bool failed = false, too_large = false;

  auto flush = [&](std::vector<storage::NewPair>& batch, std::vector<std::size_t>& slots) {
    if (batch.empty()) return true;
    const auto locate = [&](std::size_t k) -> PairLocation {
      return {{"path", ""}, {"line", results[slots[k]]["line"]}};
    };
    const std::optional<storage::AppendOutcome> outcome =
        Append(ctx, session.id, batch, res, locate);
    if (!outcome) return false;
    for (std::size_t k = 0; k < slots.size(); ++k) {
      results[slots[k]]["index"] = outcome->items[k].index;
      if (outcome->items[k].duplicate) results[slots[k]]["duplicate"] = true;
    }
    accepted += outcome->accepted;
    duplicates += outcome->duplicates;
    batch.clear();
    slots.clear();
    return true;
  };
  auto take_lines = [&](bool final_chunk) {
    std::vector<storage::NewPair> batch;
    std::vector<std::size_t> slots;
    std::size_t start = 0;
    for (;;) {
      std::size_t end = pending.find('\n', start);
      if (end == std::string::npos) {
        if (!final_chunk || start >= pending.size()) break;
        end = pending.size();
      }
      std::string line = pending.substr(start, end - start);
      start = end + 1;
      ++line_number;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;  // blank lines
      const Result<json> pair = ParseJsonText(line);
      Result<storage::NewPair> parsed =
          pair ? ToNewPair(*pair, units, "", IntakeOptions(ctx)) : pair.error();
      if (!parsed) {
        if (static_cast<std::size_t>(++rejected) > kMaxListedRejections) {
          ++unlisted;
          continue;
        }
        results.push_back({{"line", line_number},
                           {"errors", json::array({{{"path", parsed.error().path},
                                                    {"message", parsed.error().message}}})}});
        continue;
      }
      results.push_back({{"line", line_number}});
      batch.push_back(std::move(*parsed));
      slots.push_back(results.size() - 1);
    }
    pending.erase(0, std::min(start, pending.size()));
    return flush(batch, slots);
  };

  // No Content-Length and no chunked coding: no body (cpp-httplib would wait for the close).
  const bool read = !HasBody(req) || content([&](const char* data, std::size_t length) {
    // cpp-httplib checks the limit against Content-Length only: a chunked stream is counted here.
    received += length;
    if (received > ctx.config.body_limit_bytes) {
      too_large = true;
      return false;
    }
    pending.append(data, length);
    // Without a newline the chunk completes no line; searching would rescan all of `pending`
    // (quadratic in a long line).
    if (std::memchr(data, '\n', length) != nullptr && !take_lines(false)) failed = true;
    return !failed;
  });
  // After a problem: the lines of earlier chunks are stored; say which, so that the client
  // resends only the rest. The rest of the stream is not read. (cpp-httplib sets 400 when the
  // content reader stops early: the problem's own status is restored.)
  const auto with_lines_so_far = [&] {
    json problem = json::parse(res.body);
    res.status = problem.value("status", res.status);
    problem["accepted"] = accepted;
    problem["duplicates"] = duplicates;
    problem["lines"] = results;
    if (unlisted > 0) problem["rejected_unlisted"] = unlisted;
    res.set_content(problem.dump(-1, ' ', false, json::error_handler_t::replace), kProblemJson);
    CloseAfterResponse(res);
  };
  if (failed) return with_lines_so_far();  // a conflict, a full session or a storage error
  if (too_large) {
    WriteBodyTooLarge(res, ctx.config.body_limit_bytes);
    return with_lines_so_far();
  }
  if (!read) {
    WriteProblem(res, 400, "bad-request", "Bad request",
                 "the body ended early or its chunked framing is malformed");
    return CloseAfterResponse(res);
  }
  if (!take_lines(true)) return with_lines_so_far();
  const int status = accepted + duplicates == 0 && rejected > 0 ? 422 : 201;
  json outcome = {{"accepted", accepted},
                  {"duplicates", duplicates},
                  {"rejected", rejected},
                  {"lines", results},
                  {"session", BriefSession(ctx, session.id)}};
  if (unlisted > 0) outcome["rejected_unlisted"] = unlisted;
  WriteJson(res, status, outcome);
}

}  // namespace

void PostPoses(DaemonContext& ctx, const Request& req, Response& res,
               const httplib::ContentReader& content) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return DiscardBody(ctx, req, content, res);
  const std::string type = MediaType(req);
  if (type == kNdjson) return PostPosesNdjson(ctx, *session, req, content, res);
  if (type != kJson) {
    WriteProblem(res, 415, "unsupported-media-type", "Unsupported media type",
                 "send application/json (one pair or {\"pairs\": [...]}) or "
                 "application/x-ndjson (one pair per line)");
    return DiscardBody(ctx, req, content, res);
  }
  std::string body;
  if (!ReadBody(req, content, ctx.config.body_limit_bytes, res, &body)) return;
  const std::optional<json> parsed = ParseJsonOr400(body, res);
  if (parsed) PostPosesJson(ctx, *session, *parsed, res);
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
    return WriteProblem(res, 404, "not-found", "Not found", "no such pose index");
  }
  auto pair = ctx.store->SetExcluded(req.matches[1], index, (*body)["excluded"].get<bool>());
  if (!pair) return WriteStorageError(res, pair.status());
  ctx.OnPairsChanged(req.matches[1]);
  WriteJson(res, 200, PairToJson(*pair));
}

}  // namespace handeye::server
