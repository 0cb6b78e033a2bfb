#include "api/openapi_document.h"
#include "server/handlers.h"
#include "server/http_util.h"
#include "server/ui_assets.h"

namespace handeye::server {

void Healthz(DaemonContext&, const Request&, Response& res) {
  WriteJson(res, 200, {{"status", "ok"}});
}

void Readyz(DaemonContext& ctx, const Request&, Response& res) {
  const storage::Status status = ctx.store->Ping();
  if (!status.ok()) {
    return WriteProblem(res, Problem::kDatabaseNotReady, status.ToString());
  }
  if (const std::string failure = ctx.IntegrityFailure(); !failure.empty()) {
    return WriteProblem(res, Problem::kDatabaseDamaged, failure);
  }
  WriteJson(res, 200, {{"status", "ready"}});
}

void MetricsText(DaemonContext& ctx, const Request&, Response& res) {
  res.status = 200;
  res.set_content(ctx.metrics.Render() + SessionGaugesMetrics(ctx),
                  "text/plain; version=0.0.4; charset=utf-8");
}

void OpenApi(DaemonContext&, const Request&, Response& res) {
  res.status = 200;
  res.set_content(std::string(OpenApiYaml()), "application/yaml");
}

namespace {

// An embedded dashboard file, revalidated by ETag on every use (no-cache): the page is small and
// a rebuilt daemon must never be paired with a stale cached script.
void WriteUiAsset(const UiAsset& asset, const Request& req, Response& res) {
  res.set_header("X-Content-Type-Options", "nosniff");
  if (AnswerNotModified(req, res, std::string(asset.etag))) return;
  res.status = 200;
  res.set_content(std::string(asset.bytes), std::string(asset.content_type));
}

}  // namespace

void Dashboard(DaemonContext&, const Request& req, Response& res) {
  const UiAsset* page = FindUiAsset("index.html");
  if (!page) {
    return WriteProblem(res, Problem::kNotFound, "the dashboard is not built in");
  }
  // Its Content-Security-Policy is set for every dashboard response (server/routes.cc).
  WriteUiAsset(*page, req, res);
}

void UiFile(DaemonContext&, const Request& req, Response& res) {
  const std::string name = req.matches[1];
  const UiAsset* asset = FindUiAsset(name);
  if (!asset) return WriteProblem(res, Problem::kNotFound, "no dashboard file " + name);
  WriteUiAsset(*asset, req, res);
}

}  // namespace handeye::server
