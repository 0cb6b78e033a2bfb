// What the pair intake (POST .../poses) and the stream intake (POST .../streams/{robot,camera})
// share: the pose parsing options, the brief session status a POST answers with, discarding an
// unread body, and NDJSON ingest - one item per line, stored chunk by chunk.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "api/pose_json.h"
#include "server/daemon.h"
#include "server/httplib_include.h"
#include "server/pair_refusals.h"
#include "storage/records.h"

namespace handeye::server {

// Invalid items (or NDJSON lines) listed with their errors in one response; the rest are counted.
// A body of 8 MiB holds 4 million invalid items like `1,`: listing them all would answer with
// hundreds of megabytes, built in gigabytes of memory.
inline constexpr std::size_t kMaxListedRejections = 100;

PoseParseOptions IntakeOptions(const DaemonContext& ctx);

// The light status a POST answers with: polling clients read the full one from GET.
nlohmann::json BriefSession(DaemonContext& ctx, const std::string& id);

// After an early answer: reads the body away so that a keep-alive connection stays usable, or
// closes the connection when the body is too large to bother.
void DiscardBody(const DaemonContext& ctx, const httplib::Request& req,
                 const httplib::ContentReader& content, httplib::Response& res);

// What the items of one body (pairs, or one stream's samples) become and how a batch of them is
// stored.
class IntakeBatch {
 public:
  virtual ~IntakeBatch() = default;
  // Parses one item (`path`: its JSON pointer in the body, "" for an NDJSON line or a lone item)
  // and keeps it; the error otherwise.
  virtual std::optional<Error> Add(const nlohmann::json& item, const std::string& path) = 0;
  virtual bool Empty() const = 0;
  // Stores the items kept so far and forgets them. On a conflict or a storage failure writes the
  // problem to `res` (`locate` gives where the item at a batch position came from) and returns
  // nullopt: nothing of the batch was stored.
  virtual std::optional<storage::AppendOutcome> Store(
      httplib::Response& res, const std::function<PairLocation(std::size_t)>& locate) = 0;
};

// application/json: one item, or {"<key>": [items]} (`key`: "pairs", "samples"). Atomic: any
// invalid item is 422 listing the errors, and nothing is stored. 201 {"accepted", "duplicates",
// "indices", "session"}.
void IngestJson(DaemonContext& ctx, const std::string& session_id, const nlohmann::json& body,
                const char* key, httplib::Response& res, IntakeBatch& batch);

// NDJSON: one item per line, possibly streamed in chunks. Valid lines are stored as each chunk
// completes (one transaction per chunk); every line is answered with its index or its errors.
// 201 {"accepted", "duplicates", "rejected", "lines", "session"}, or 422 when every line was
// refused; after a problem mid-stream its problem+json says which lines were stored.
void IngestNdjson(DaemonContext& ctx, const std::string& session_id, const httplib::Request& req,
                  const httplib::ContentReader& content, httplib::Response& res,
                  IntakeBatch& batch);

}  // namespace handeye::server
