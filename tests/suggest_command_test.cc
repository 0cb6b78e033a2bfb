// `handeye suggest` in-process: ranked suggestions on a solvable dataset (both configurations,
// lengths in the document's unit, the vendor form when asked), the default plan on one stop, and
// the exit statuses of bad input.
#include "tools/suggest_command.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "guided_cell.h"
#include "test_support.h"
#include "tools/solve_command.h"

namespace handeye::testing {
namespace {

using nlohmann::json;

json MatrixMm(const Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3) * (r < 3 ? 1e3 : 1.0)});
  }
  return {{"matrix", rows}};
}

// A matrix in millimetres as a pose in metres.
Pose PoseFromMatrix(const json& rows) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c)
      T.matrix()(r, c) = rows.at(r).at(c).get<double>() * (c == 3 ? 1e-3 : 1.0);
  }
  return T;
}

std::string Dataset(GuidedCell& cell, int stops) {
  json pairs = json::array();
  for (int k = 0; k < stops; ++k) {
    const PosePair p = cell.Measure(cell.RandomViewRobot(), k);
    pairs.push_back({{"robot", MatrixMm(p.T_base_flange)}, {"camera", MatrixMm(p.T_cam_target)}});
  }
  return json{{"configuration",
               cell.configuration == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand"},
              {"units", {{"length", "mm"}, {"angle", "deg"}}},
              {"pairs", pairs}}
      .dump();
}

int RunSuggest(const SuggestCommandOptions& options, const std::string& input, json* doc,
               std::string* err_text = nullptr) {
  std::istringstream in(input);
  std::ostringstream out, err;
  const int status = RunSuggestCommand(options, in, out, err);
  *doc = json::parse(out.str(), nullptr, false);
  if (err_text) *err_text = err.str();
  return status;
}

class SuggestCommandTest : public ::testing::TestWithParam<Configuration> {};

TEST_P(SuggestCommandTest, RanksStopsThatKeepTheTargetInView) {
  GuidedCell cell = MakeGuidedCell(GetParam(), 11);
  SuggestCommandOptions options;
  options.count = 4;
  options.robot_format = VendorFormat::kKuka;
  json doc;
  ASSERT_EQ(RunSuggest(options, Dataset(cell, 8), &doc), kExitOk);
  EXPECT_EQ(doc["plan"], "ranked");
  ASSERT_EQ(doc["suggestions"].size(), 4u);
  const double current = doc["current_uncertainty"]["translation"]["total"].get<double>();
  EXPECT_EQ(doc["current_uncertainty"]["translation"]["unit"], "mm");
  for (const json& s : doc["suggestions"]) {
    const double after = s["predicted_uncertainty"]["translation"]["total"].get<double>();
    EXPECT_LT(after, current);
    EXPECT_TRUE(s["robot"]["kuka"].is_array());
    // The expected camera pose is the one the true cell gives there, to the calibration's error.
    const Pose G = PoseFromMatrix(s["robot"]["matrix"]);
    const Pose expected = PoseFromMatrix(s["camera_expected"]["matrix"]);
    const Pose truth = PredictCamera(cell.configuration, cell.X, cell.Y, G);
    EXPECT_TRUE(PosesNear(expected, truth, DegToRad(0.5), 5e-3));
    const ViewGeometry g = ViewOf(truth);
    EXPECT_LE(g.off_axis_deg, 21.0);
    EXPECT_LE(g.tilt_deg, 41.0);
  }
}

TEST_P(SuggestCommandTest, OneStopGivesTheDefaultPlan) {
  GuidedCell cell = MakeGuidedCell(GetParam(), 12);
  SuggestCommandOptions options;
  json doc;
  ASSERT_EQ(RunSuggest(options, Dataset(cell, 1), &doc), kExitOk);
  EXPECT_EQ(doc["plan"], "default");
  EXPECT_EQ(doc["suggestions"].size(), 3u);
  EXPECT_TRUE(doc["current_uncertainty"].is_null());
}

TEST(SuggestCommand, RefusesBadInput) {
  SuggestCommandOptions options;
  json doc;
  std::string err;
  options.count = 0;
  EXPECT_EQ(RunSuggest(options, "{}", &doc, &err), kExitBadInput);
  EXPECT_NE(err.find("--count"), std::string::npos);
  options.count = 3;
  EXPECT_EQ(RunSuggest(options, R"({"pairs": []})", &doc, &err), kExitBadInput);
  EXPECT_NE(err.find("/configuration"), std::string::npos) << err;
  options.input = "/nonexistent/dataset.json";
  EXPECT_EQ(RunSuggest(options, "", &doc, &err), kExitBadInput);
}

INSTANTIATE_TEST_SUITE_P(Configurations, SuggestCommandTest,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         ConfigurationName());

}  // namespace
}  // namespace handeye::testing
