#include "api/openapi_document.h"
#include "server/handlers.h"
#include "server/http_util.h"

namespace handeye::server {

void Healthz(DaemonContext&, const Request&, Response& res) {
  WriteJson(res, 200, {{"status", "ok"}});
}

void Readyz(DaemonContext& ctx, const Request&, Response& res) {
  const storage::Status status = ctx.store->Ping();
  if (!status.ok()) {
    return WriteProblem(res, 503, "not-ready", "Database not answering", status.ToString());
  }
  WriteJson(res, 200, {{"status", "ready"}});
}

void MetricsText(DaemonContext& ctx, const Request&, Response& res) {
  res.status = 200;
  res.set_content(ctx.metrics.Render(), "text/plain; version=0.0.4; charset=utf-8");
}

void OpenApi(DaemonContext&, const Request&, Response& res) {
  res.status = 200;
  res.set_content(std::string(OpenApiYaml()), "application/yaml");
}

void Dashboard(DaemonContext&, const Request&, Response& res) {
  res.status = 200;
  res.set_content(
      "<!doctype html><html><head><meta charset=\"utf-8\"><title>handeye</title></head><body>"
      "<h1>handeye</h1><p>The dashboard is not built yet. The API is at <a href=\"/v1/sessions\">"
      "/v1/sessions</a>; its description at <a href=\"/v1/openapi.yaml\">/v1/openapi.yaml</a>."
      "</p></body></html>",
      "text/html; charset=utf-8");
}

}  // namespace handeye::server
