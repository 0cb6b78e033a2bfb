#include "server/intake.h"

#include <cstring>
#include <vector>

#include "api/json_text.h"
#include "server/http_util.h"

namespace handeye::server {

using nlohmann::json;

PoseParseOptions IntakeOptions(const DaemonContext& ctx) {
  PoseParseOptions options;
  options.tolerance = ctx.config.pose_tolerance;
  return options;
}

json BriefSession(DaemonContext& ctx, const std::string& id) {
  auto session = ctx.store->GetSession(id);
  if (!session) return nullptr;
  json brief = {{"id", session->id},
                {"pose_count", session->pair_count},
                {"state", storage::SessionStateName(session->state)},
                {"state_reason", session->state_reason},
                {"revision", session->revision}};
  if (session->spec.intake == storage::Intake::kStream) {
    brief["robot_samples"] = session->robot_sample_count;
    brief["camera_samples"] = session->camera_sample_count;
  }
  return brief;
}

void DiscardBody(const DaemonContext& ctx, const httplib::Request& req,
                 const httplib::ContentReader& content, httplib::Response& res) {
  if (!HasBody(req)) return;
  std::size_t received = 0;
  const bool read = content([&](const char*, std::size_t length) {
    received += length;
    return received <= ctx.config.body_limit_bytes;
  });
  if (!read) CloseAfterResponse(res);
}

void IngestJson(DaemonContext& ctx, const std::string& session_id, const json& body,
                const char* key, httplib::Response& res, IntakeBatch& batch) {
  const bool many = body.is_object() && body.contains(key);
  const std::string list = std::string("/") + key;
  if (many && body.size() != 1) {
    return WriteValidationErrors(
        res, json::array(
                 {{{"path", ""}, {"message", "a batch holds only \"" + std::string(key) + "\""}}}));
  }
  if (many && !body[key].is_array()) {
    return WriteError(res, TypeError(list, "array", body[key]));
  }
  json errors = json::array();
  std::size_t invalid = 0;
  const auto add = [&](const json& item, const std::string& path) {
    std::optional<Error> error = batch.Add(item, path);
    if (error && ++invalid <= kMaxListedRejections) {
      errors.push_back({{"path", error->path}, {"message", error->message}});
    }
  };
  if (many) {
    for (std::size_t k = 0; k < body[key].size(); ++k) add(body[key][k], JsonPointerChild(list, k));
  } else {
    add(body, "");
  }
  if (invalid > kMaxListedRejections) {  // atomic: nothing stored
    return WriteProblem(res, Problem::kInvalidInput,
                        std::to_string(invalid) + " invalid " + key + "; the first " +
                            std::to_string(kMaxListedRejections) + " are listed",
                        errors);
  }
  if (!errors.empty()) return WriteValidationErrors(res, errors);  // atomic: nothing stored
  const auto locate = [&](std::size_t k) -> PairLocation {
    return {{"path", many ? JsonPointerChild(list, k) : std::string()}};
  };
  const std::optional<storage::AppendOutcome> outcome = batch.Store(res, locate);
  if (!outcome) return;
  json indices = json::array();
  for (const auto& item : outcome->items) indices.push_back(item.index);
  WriteJson(res, 201,
            {{"accepted", outcome->accepted},
             {"duplicates", outcome->duplicates},
             {"indices", indices},
             {"session", BriefSession(ctx, session_id)}});
}

namespace {

// The state of one NDJSON body being read: the lines answered so far and the counts.
class NdjsonReader {
 public:
  NdjsonReader(DaemonContext& ctx, httplib::Response& res, IntakeBatch& batch)
      : ctx_(ctx), res_(res), batch_(batch) {}

  // Appends a chunk; takes and stores the lines it completes. False after a problem.
  bool Chunk(const char* data, std::size_t length) {
    pending_.append(data, length);
    // Without a newline the chunk completes no line; searching would rescan all of `pending_`
    // (quadratic in a long line).
    return std::memchr(data, '\n', length) == nullptr || TakeLines(false);
  }
  // The rest after the body ended.
  bool Finish() { return TakeLines(true); }

  // After a problem: the lines of earlier chunks are stored; say which, so that the client
  // resends only the rest. (cpp-httplib sets 400 when the content reader stops early: the
  // problem's own status is restored.)
  void AnswerProblemWithLinesSoFar() {
    json problem = json::parse(res_.body);
    res_.status = problem.value("status", res_.status);
    problem["accepted"] = accepted_;
    problem["duplicates"] = duplicates_;
    problem["lines"] = results_;
    if (unlisted_ > 0) problem["rejected_unlisted"] = unlisted_;
    res_.set_content(problem.dump(-1, ' ', false, json::error_handler_t::replace), kProblemJson);
    CloseAfterResponse(res_);
  }

  void AnswerOutcome(const std::string& session_id) {
    const int status = accepted_ + duplicates_ == 0 && rejected_ > 0 ? 422 : 201;
    json outcome = {{"accepted", accepted_},
                    {"duplicates", duplicates_},
                    {"rejected", rejected_},
                    {"lines", results_},
                    {"session", BriefSession(ctx_, session_id)}};
    if (unlisted_ > 0) outcome["rejected_unlisted"] = unlisted_;
    WriteJson(res_, status, outcome);
  }

 private:
  bool TakeLines(bool final_chunk) {
    std::size_t start = 0;
    for (;;) {
      std::size_t end = pending_.find('\n', start);
      if (end == std::string::npos) {
        if (!final_chunk || start >= pending_.size()) break;
        end = pending_.size();
      }
      std::string line = pending_.substr(start, end - start);
      start = end + 1;
      ++line_number_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;  // blank lines
      TakeLine(line);
    }
    pending_.erase(0, std::min(start, pending_.size()));
    return Store();
  }

  void TakeLine(const std::string& line) {
    const Result<json> parsed = ParseJsonText(line);
    std::optional<Error> error = parsed ? batch_.Add(*parsed, "") : parsed.error();
    if (error) {
      if (static_cast<std::size_t>(++rejected_) > kMaxListedRejections) {
        ++unlisted_;
        return;
      }
      results_.push_back(
          {{"line", line_number_},
           {"errors", json::array({{{"path", error->path}, {"message", error->message}}})}});
      return;
    }
    results_.push_back({{"line", line_number_}});
    slots_.push_back(results_.size() - 1);
  }

  bool Store() {
    if (batch_.Empty()) return true;
    const auto locate = [&](std::size_t k) -> PairLocation {
      return {{"path", ""}, {"line", results_[slots_[k]]["line"]}};
    };
    const std::optional<storage::AppendOutcome> outcome = batch_.Store(res_, locate);
    if (!outcome) return false;
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      results_[slots_[k]]["index"] = outcome->items[k].index;
      if (outcome->items[k].duplicate) results_[slots_[k]]["duplicate"] = true;
    }
    accepted_ += outcome->accepted;
    duplicates_ += outcome->duplicates;
    slots_.clear();
    return true;
  }

  DaemonContext& ctx_;
  httplib::Response& res_;
  IntakeBatch& batch_;
  json results_ = json::array();
  std::vector<std::size_t> slots_;  // the results_ of the lines kept in the batch, in order
  int accepted_ = 0, duplicates_ = 0, rejected_ = 0;
  std::size_t unlisted_ = 0;  // rejected lines beyond kMaxListedRejections
  std::string pending_;
  std::int64_t line_number_ = 0;
};

}  // namespace

void IngestNdjson(DaemonContext& ctx, const std::string& session_id, const httplib::Request& req,
                  const httplib::ContentReader& content, httplib::Response& res,
                  IntakeBatch& batch) {
  NdjsonReader reader(ctx, res, batch);
  std::size_t received = 0;
  bool failed = false, too_large = false;
  // No Content-Length and no chunked coding: no body (cpp-httplib would wait for the close).
  const bool read = !HasBody(req) || content([&](const char* data, std::size_t length) {
    // cpp-httplib checks the limit against Content-Length only: a chunked stream is counted here.
    received += length;
    if (received > ctx.config.body_limit_bytes) {
      too_large = true;
      return false;
    }
    failed = !reader.Chunk(data, length);
    return !failed;
  });
  if (failed) return reader.AnswerProblemWithLinesSoFar();  // a conflict, full, storage error
  if (too_large) {
    WriteBodyTooLarge(res, ctx.config.body_limit_bytes);
    return reader.AnswerProblemWithLinesSoFar();
  }
  if (!read) {
    WriteProblem(res, Problem::kBadRequest,
                 "the body ended early or its chunked framing is malformed");
    return CloseAfterResponse(res);
  }
  if (!reader.Finish()) return reader.AnswerProblemWithLinesSoFar();
  reader.AnswerOutcome(session_id);
}

}  // namespace handeye::server
