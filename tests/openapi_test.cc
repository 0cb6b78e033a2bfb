// The embedded OpenAPI document (api/openapi_document.h): it is api/openapi.yaml byte for byte,
// an OpenAPI 3.1 document, it describes every route of the HTTP contract (the README's API
// overview) and method, and its Diagnostics schema every key a calibration document's diagnostics
// carry.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "api/calibration_json.h"
#include "api/openapi_document.h"
#include "solver/calibrate.h"
#include "solver/simulation.h"

namespace handeye {
namespace {

struct Route {
  std::string_view path;
  std::vector<std::string_view> methods;
};

// Every route of the HTTP contract, with the methods it answers.
const std::vector<Route> kRoutes = {
    {"/v1/sessions", {"get", "post"}},
    {"/v1/sessions/{id}", {"get", "delete"}},
    {"/v1/sessions/{id}/poses", {"get", "post"}},
    {"/v1/sessions/{id}/poses/{index}", {"patch"}},
    {"/v1/sessions/{id}/streams/{stream}", {"get", "post"}},
    {"/v1/sessions/{id}/streams", {"get"}},
    {"/v1/sessions/{id}/solve", {"post"}},
    {"/v1/sessions/{id}/calibration", {"get"}},
    {"/v1/sessions/{id}/solves", {"get"}},
    {"/v1/sessions/{id}/solves/{n}", {"get"}},
    {"/v1/sessions/{id}/verifications", {"get", "post"}},
    {"/v1/sessions/{id}/suggestions", {"get", "post"}},
    {"/healthz", {"get"}},
    {"/readyz", {"get"}},
    {"/metrics", {"get"}},
    {"/v1/openapi.yaml", {"get"}},
    {"/", {"get"}},
    {"/ui/{file}", {"get"}},
};

// The YAML block under `key` at `indent` spaces: its key line and the lines after it indented
// deeper (blank lines included), or "" when the document has no such key.
std::string_view YamlBlock(std::string_view doc, std::size_t indent, std::string_view key) {
  const std::string key_line = "\n" + std::string(indent, ' ') + std::string(key) + ":\n";
  const std::string inner(indent + 2, ' ');
  const std::size_t begin = doc.find(key_line);
  if (begin == std::string_view::npos) return {};
  std::size_t end = begin + key_line.size();
  while (end < doc.size()) {
    const std::string_view line = doc.substr(end, doc.find('\n', end) - end);
    if (!line.empty() && !line.starts_with(inner)) break;
    end += line.size() + 1;
  }
  return doc.substr(begin, end - begin);
}

// One path item under `paths:`.
std::string_view PathItem(std::string_view doc, std::string_view path) {
  return YamlBlock(doc, 2, path);
}

// One schema under `components: schemas:`.
std::string_view Schema(std::string_view doc, std::string_view name) {
  return YamlBlock(doc, 4, name);
}

TEST(OpenApiTest, IsAnOpenApi31Document) {
  const std::string_view doc = OpenApiYaml();
  EXPECT_TRUE(doc.starts_with("openapi: 3.1")) << doc.substr(0, 40);
  EXPECT_NE(doc.find("\npaths:\n"), std::string_view::npos);
  EXPECT_NE(doc.find("\ncomponents:\n"), std::string_view::npos);
  EXPECT_EQ(kOpenApiYaml[doc.size()], '\0');
}

TEST(OpenApiTest, IsTheSourceFileByteForByte) {
  std::ifstream in(HANDEYE_TEST_DATA_DIR "/../../api/openapi.yaml", std::ios::binary);
  ASSERT_TRUE(in) << "cannot open api/openapi.yaml";
  std::ostringstream source;
  source << in.rdbuf();
  EXPECT_EQ(OpenApiYaml(), source.str());
}

TEST(OpenApiTest, DescribesEveryRouteWithItsMethods) {
  const std::string_view doc = OpenApiYaml();
  for (const Route& route : kRoutes) {
    const std::string_view item = PathItem(doc, route.path);
    ASSERT_FALSE(item.empty()) << "no path item for " << route.path;
    for (std::string_view method : route.methods) {
      EXPECT_NE(item.find("\n    " + std::string(method) + ":\n"), std::string_view::npos)
          << route.path << " has no " << method << " operation";
    }
  }
}

TEST(OpenApiTest, DescribesTheSharedShapes) {
  const std::string_view doc = OpenApiYaml();
  for (std::string_view schema :
       {"Pose", "Pair", "SessionCreate", "Session", "Calibration", "Problem", "StoredPair",
        "SolveSummary", "Solve", "IngestResult", "NdjsonIngestResult"}) {
    EXPECT_NE(doc.find("\n    " + std::string(schema) + ":\n"), std::string_view::npos) << schema;
  }
  EXPECT_NE(doc.find("scheme: bearer"), std::string_view::npos);
  EXPECT_NE(doc.find("application/problem+json"), std::string_view::npos);
  EXPECT_NE(doc.find("application/x-ndjson"), std::string_view::npos);
}

// A refined solve's diagnostics, as the daemon serves them (pose repairs added).
TEST(OpenApiTest, DiagnosticsSchemaNamesEveryKeyOfTheDocument) {
  Rng rng(5);
  const SimulatedRun run = SimulateRun(RealisticCellScenario(Configuration::kEyeInHand, 12), rng);
  const Result<Calibration> solved = Calibrate(run.pairs, CalibrationOptions{});
  ASSERT_TRUE(solved.ok()) << solved.error().ToString();
  nlohmann::json document = CalibrationToJson(*solved, LengthUnit::kMetre);
  AddPoseRepairs(document, PoseRepairs{});
  const std::string_view schema = Schema(OpenApiYaml(), "Diagnostics");
  ASSERT_FALSE(schema.empty());
  for (const auto& [key, value] : document["diagnostics"].items()) {
    EXPECT_NE(schema.find("\n        " + key + ":"), std::string_view::npos)
        << "diagnostics." << key << " is not in the Diagnostics schema";
  }
}

}  // namespace
}  // namespace handeye
