#include <cstdint>
#include <cstdio>

#include "server/handlers.h"
#include "server/http_util.h"
#include "server/session_json.h"

namespace handeye::server {

using nlohmann::json;

std::optional<storage::Session> SessionOr404(DaemonContext& ctx, const Request& req,
                                             Response& res) {
  auto session = ctx.store->GetSession(req.matches[1]);
  if (!session) {
    WriteStorageError(res, session.status());
    return std::nullopt;
  }
  return *session;
}

std::optional<json> SessionDocument(DaemonContext& ctx, const storage::Session& session,
                                    Response& res) {
  auto status = ctx.status_cache.Get(*ctx.store, session);
  if (!status) {
    WriteStorageError(res, status.status());
    return std::nullopt;
  }
  return SessionToJson(session, *status);
}

void CreateSession(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<json> body = ParseJsonBody(req, res);
  if (!body) return;
  Result<storage::SessionSpec> spec = ParseSessionSpec(*body);
  if (!spec) return WriteError(res, spec.error());
  auto session = ctx.store->CreateSession(*spec);
  if (!session) return WriteStorageError(res, session.status());
  const std::optional<json> doc = SessionDocument(ctx, *session, res);
  if (!doc) return;
  res.set_header("Location", "/v1/sessions/" + session->id);
  res.set_header("ETag", "\"" + std::to_string(session->revision) + "\"");
  WriteJson(res, 201, *doc);
}

namespace {

// A page's strong ETag: a session's document changes only with its revision, so the ids and
// revisions on the page and where it continues fix the body (FNV-1a, stable across restarts).
std::string PageEtag(const storage::Page<storage::Session>& page) {
  std::uint64_t hash = 14695981039346656037ull;
  const auto mix = [&hash](const std::string& text) {
    for (const unsigned char c : text + '\0') {
      hash ^= c;
      hash *= 1099511628211ull;
    }
  };
  for (const storage::Session& session : page.items) {
    mix(session.id);
    mix(std::to_string(session.revision));
  }
  mix(page.next_cursor.value_or(""));
  char text[24];
  std::snprintf(text, sizeof text, "\"%016llx\"", static_cast<unsigned long long>(hash));
  return text;
}

}  // namespace

void ListSessions(DaemonContext& ctx, const Request& req, Response& res) {
  int limit = 0;
  std::string cursor;
  if (!ReadPageParams(req, res, &limit, &cursor)) return;
  auto page = ctx.store->ListSessions(limit, cursor);
  if (!page) return WriteStorageError(res, page.status());
  // Dashboards poll the list: an unchanged page costs one small read and no body.
  if (AnswerNotModified(req, res, PageEtag(*page))) return;
  json sessions = json::array();
  for (const storage::Session& session : page->items) {
    const std::optional<json> doc = SessionDocument(ctx, session, res);
    if (!doc) return;
    sessions.push_back(*doc);
  }
  WritePage(res, "sessions", std::move(sessions), page->next_cursor);
}

void GetSession(DaemonContext& ctx, const Request& req, Response& res) {
  const std::optional<storage::Session> session = SessionOr404(ctx, req, res);
  if (!session) return;
  // Strong ETag from the revision: unchanged sessions cost one small read and no body.
  if (AnswerNotModified(req, res, "\"" + std::to_string(session->revision) + "\"")) return;
  const std::optional<json> doc = SessionDocument(ctx, *session, res);
  if (doc) WriteJson(res, 200, *doc);
}

void DeleteSession(DaemonContext& ctx, const Request& req, Response& res) {
  const storage::Status status = [&] {
    const CalibrationBodyCache::Change change(ctx.calibration_cache, req.matches[1]);
    return ctx.store->DeleteSession(req.matches[1]);
  }();
  if (!status.ok()) return WriteStorageError(res, status);
  ctx.status_cache.Forget(req.matches[1]);
  ctx.warm_starts.Forget(req.matches[1]);
  res.status = 204;
}

}  // namespace handeye::server
