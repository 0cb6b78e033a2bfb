// The `noise` setting and the `noise_model` report (issue 13, api/noise_json.h): parsing with
// errors that name the field, units, the dataset document, `handeye solve` flags and the
// calibration document (noise_model, the 95 % radii).
#include "api/noise_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "api/calibration_json.h"
#include "api/dataset_json.h"
#include "solver/simulation.h"
#include "tools/solve_command.h"

namespace handeye {
namespace {

using nlohmann::json;

std::size_t At(NoiseComponent c) { return static_cast<std::size_t>(c); }

TEST(NoiseJson, AutoFixesNothing) {
  const Result<NoiseSpec> spec = ParseNoiseJson("auto", "/noise", LengthUnit::kMetre);
  ASSERT_TRUE(spec.ok());
  for (bool fixed : spec->fixed) EXPECT_FALSE(fixed);
  EXPECT_EQ(NoiseSpecToJson(*spec, LengthUnit::kMetre), "auto");
}

TEST(NoiseJson, ComponentsInTheDocumentsUnits) {
  const json j = {{"camera", {{"rotation_deg", 0.1}, {"translation_depth", 2.0}}},
                  {"robot", {{"translation", 0.2}}}};
  const Result<NoiseSpec> spec = ParseNoiseJson(j, "/noise", LengthUnit::kMillimetre);
  ASSERT_TRUE(spec.ok()) << spec.error().ToString();
  EXPECT_TRUE(spec->fixed[At(NoiseComponent::kCameraRotation)]);
  EXPECT_TRUE(spec->fixed[At(NoiseComponent::kCameraDepth)]);
  EXPECT_TRUE(spec->fixed[At(NoiseComponent::kRobotTranslation)]);
  EXPECT_FALSE(spec->fixed[At(NoiseComponent::kCameraTranslation)]);
  EXPECT_FALSE(spec->fixed[At(NoiseComponent::kRobotRotation)]);
  EXPECT_DOUBLE_EQ(spec->values.camera_translation_depth_m, 2e-3);
  EXPECT_DOUBLE_EQ(spec->values.robot_translation_m, 0.2e-3);
  EXPECT_DOUBLE_EQ(spec->values.camera_rotation_deg, 0.1);
  EXPECT_EQ(NoiseSpecToJson(*spec, LengthUnit::kMillimetre), j);  // round trip
  RefineOptions options;
  ApplyNoiseSpec(*spec, options);
  EXPECT_TRUE(options.noise_fixed[At(NoiseComponent::kCameraDepth)]);
  EXPECT_DOUBLE_EQ(options.noise.camera_translation_depth_m, 2e-3);
  EXPECT_DOUBLE_EQ(options.noise.camera_translation_m, NoiseModel{}.camera_translation_m);
}

TEST(NoiseJson, ErrorsNameTheField) {
  struct Case {
    json j;
    std::string path;
  };
  const Case cases[] = {
      {"fixed", "/solver/noise"},
      {json::array(), "/solver/noise"},
      {{{"lens", json::object()}}, "/solver/noise/lens"},
      {{{"camera", 0.1}}, "/solver/noise/camera"},
      {{{"camera", {{"depth", 1.0}}}}, "/solver/noise/camera/depth"},
      {{{"camera", {{"translation", -1.0}}}}, "/solver/noise/camera/translation"},
      {{{"robot", {{"rotation_deg", 0}}}}, "/solver/noise/robot/rotation_deg"},
      {{{"robot", {{"translation", "1"}}}}, "/solver/noise/robot/translation"},
      {{{"robot", {{"translation_depth", 1.0}}}}, "/solver/noise/robot/translation_depth"},
  };
  for (const Case& c : cases) {
    const Result<NoiseSpec> spec = ParseNoiseJson(c.j, "/solver/noise", LengthUnit::kMetre);
    ASSERT_FALSE(spec.ok()) << c.j.dump();
    EXPECT_EQ(spec.error().path, c.path) << c.j.dump() << ": " << spec.error().message;
  }
}

// A dataset document of a simulated cell, lengths in mm.
json Document(const SimulatedRun& run, const json& noise) {
  json pairs = json::array();
  for (const PosePair& p : run.pairs) {
    auto matrix = [](const Pose& T) {
      json rows = json::array();
      for (int r = 0; r < 4; ++r) {
        rows.push_back({T(r, 0), T(r, 1), T(r, 2), (r < 3 ? 1e3 : 1.0) * T(r, 3)});
      }
      return json{{"matrix", rows}};
    };
    pairs.push_back({{"robot", matrix(p.T_base_flange)}, {"camera", matrix(p.T_cam_target)}});
  }
  json doc = {{"configuration", "eye_in_hand"},
              {"units", {{"length", "mm"}, {"angle", "deg"}}},
              {"pairs", pairs}};
  if (!noise.is_null()) doc["noise"] = noise;
  return doc;
}

TEST(NoiseJson, DatasetDocumentCarriesTheSetting) {
  Rng rng(3);
  const SimulatedRun run = SimulateRun(NoiseModelScenarios()[1].run, rng);
  const Result<Dataset> d =
      ParseDataset(Document(run, {{"camera", {{"translation", 3.0}, {"translation_depth", 3.0}}}}));
  ASSERT_TRUE(d.ok()) << d.error().ToString();
  EXPECT_DOUBLE_EQ(d->noise.values.camera_translation_m, 3e-3);
  const Result<Dataset> bad = ParseDataset(Document(run, {{"camera", {{"translation", 0}}}}));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().path, "/noise/camera/translation");
}

json Solve(const json& doc, SolveCommandOptions options, int* status) {
  std::istringstream in(doc.dump());
  std::ostringstream out, err;
  options.input = "-";
  *status = RunSolveCommand(options, in, out, err);
  return *status == 0 ? json::parse(out.str()) : json(err.str());
}

// `handeye solve`: estimated by default; the document's and the flags' components fixed (the
// flags win), reported in the document's unit; the 95 % radius beside the 1σ figures.
TEST(NoiseJson, SolveCommandReportsTheModel) {
  Rng rng(4);
  const SimulatedRun run = SimulateRun(NoiseModelScenarios()[1].run, rng);  // 0.05° / 3 mm
  int status = 0;
  const json auto_doc = Solve(Document(run, nullptr), {}, &status);
  ASSERT_EQ(status, 0) << auto_doc;
  const json& model = auto_doc["noise_model"];
  EXPECT_EQ(model["estimated"], true);
  EXPECT_EQ(model["camera"]["unit"], "mm");
  EXPECT_GT(model["camera"]["translation"].get<double>(), 1.5);  // the cell's 3 mm
  EXPECT_EQ(model["fixed_components"], json::array());
  EXPECT_FALSE(model["notes"].empty());  // robot translation held: said so
  const json& u = auto_doc["uncertainty"];
  EXPECT_GT(u["translation"]["radius_95"].get<double>(), u["translation"]["total"].get<double>());
  EXPECT_GT(u["rotation_deg"]["radius_95"].get<double>(), u["rotation_deg"]["total"].get<double>());

  SolveCommandOptions flags;
  flags.camera_rotation_deg = 0.07;
  const json fixed_doc =
      Solve(Document(run, {{"camera", {{"rotation_deg", 0.5}}}, {"robot", {{"translation", 0.3}}}}),
            flags, &status);
  ASSERT_EQ(status, 0) << fixed_doc;
  const json& fixed = fixed_doc["noise_model"];
  EXPECT_DOUBLE_EQ(fixed["camera"]["rotation_deg"].get<double>(), 0.07);
  EXPECT_NEAR(fixed["robot"]["translation"].get<double>(), 0.3, 1e-12);
  EXPECT_EQ(fixed["fixed_components"], json::array({"camera.rotation_deg", "robot.translation"}));

  flags.camera_rotation_deg = -1;
  const json refused = Solve(Document(run, nullptr), flags, &status);
  EXPECT_EQ(status, kExitBadInput);
  EXPECT_NE(refused.get<std::string>().find("--camera-rotation-deg"), std::string::npos);
}

}  // namespace
}  // namespace handeye
