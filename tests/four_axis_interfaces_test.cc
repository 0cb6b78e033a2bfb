// Four-axis (SCARA) data through the interfaces (issue 14): the dataset document's `constraints`
// and `handeye solve`'s flags, in the document's length unit, both configurations.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "api/dataset_json.h"
#include "solver/scara_simulation.h"
#include "test_support.h"
#include "tools/solve_command.h"

namespace handeye {
namespace {

using nlohmann::json;

// The simulated cell's axis (flange z down): k_X = +z in X's parent frame, k_Y = -z in Y's.
const Eigen::Vector3d kAxisX(0, 0, 1), kAxisY(0, 0, -1);

// Matrices in millimetres.
json MatrixMm(const Pose& T) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3) * (r < 3 ? 1e3 : 1.0)});
  }
  return {{"matrix", rows}};
}

json DocumentMm(const SimulatedRun& run, Configuration configuration) {
  json pairs = json::array();
  for (const PosePair& p : run.pairs) {
    pairs.push_back({{"robot", MatrixMm(p.T_base_flange)}, {"camera", MatrixMm(p.T_cam_target)}});
  }
  return {
      {"configuration", configuration == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand"},
      {"units", {{"length", "mm"}}},
      {"pairs", pairs}};
}

struct CommandRun {
  int status;
  json document;
  std::string err;
};

CommandRun RunSolve(const json& doc, const SolveCommandOptions& options = {}) {
  std::istringstream in(doc.dump());
  std::ostringstream out, err;
  const int status = RunSolveCommand(options, in, out, err);
  return {status, status == 0 ? json::parse(out.str()) : json(), err.str()};
}

Pose XOf(const json& document) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      T(r, c) = document["X"]["matrix"][r][c].get<double>() * (c == 3 ? 1e-3 : 1.0);
    }
  return T;
}

class FourAxisInterfaces : public ::testing::TestWithParam<Configuration> {};

TEST_P(FourAxisInterfaces, DocumentConstraintAndFlagsCompleteX) {
  Rng rng(21);
  ScaraScenario scenario;
  scenario.configuration = GetParam();
  scenario.stops = 8;
  const SimulatedRun run = SimulateScaraRun(scenario, rng);
  const double x_mm = 1e3 * kAxisX.dot(run.X.translation());
  const double y_mm = 1e3 * kAxisY.dot(run.Y.translation());
  json doc = DocumentMm(run, GetParam());

  const CommandRun bare = RunSolve(doc);
  ASSERT_EQ(bare.status, 0) << bare.err;
  EXPECT_EQ(bare.document["observability"]["complete"], false);
  EXPECT_EQ(bare.document["observability"]["unobservable"][0], "X.translation_along_axis");
  EXPECT_FALSE(testing::PosesNear(XOf(bare.document), run.X, 1e-6, 1e-6));

  doc["constraints"] = {{"x_translation_along_axis", x_mm}};
  const CommandRun from_document = RunSolve(doc);
  ASSERT_EQ(from_document.status, 0) << from_document.err;
  EXPECT_EQ(from_document.document["observability"]["complete"], true);
  EXPECT_TRUE(testing::PosesNear(XOf(from_document.document), run.X, 1e-8, 1e-8));

  SolveCommandOptions flag;
  flag.y_translation_along_axis = y_mm;  // overrides the document's constraint
  const CommandRun from_flag = RunSolve(doc, flag);
  ASSERT_EQ(from_flag.status, 0) << from_flag.err;
  EXPECT_NEAR(
      from_flag.document["observability"]["constraint"]["y_translation_along_axis"].get<double>(),
      y_mm, 1e-9);
  EXPECT_TRUE(testing::PosesNear(XOf(from_flag.document), run.X, 1e-8, 1e-8));

  flag.x_translation_along_axis = x_mm;
  const CommandRun both = RunSolve(doc, flag);
  EXPECT_EQ(both.status, kExitBadInput);
  EXPECT_NE(both.err.find("only one"), std::string::npos) << both.err;
}

INSTANTIATE_TEST_SUITE_P(BothConfigurations, FourAxisInterfaces,
                         ::testing::Values(Configuration::kEyeInHand, Configuration::kEyeToHand),
                         testing::ConfigurationName());

TEST(DatasetConstraints, BadConstraintsNameTheField) {
  const json base = {{"configuration", "eye_in_hand"}, {"pairs", json::array()}};
  struct Case {
    json constraints;
    const char* path;
    const char* message;
  };
  const Case cases[] = {
      {json::array(), "/constraints", "object"},
      {{{"z_translation", 1.0}}, "/constraints/z_translation", "unknown field"},
      {{{"x_translation_along_axis", "high"}}, "/constraints/x_translation_along_axis", "number"},
      {{{"x_translation_along_axis", 1e9}}, "/constraints/x_translation_along_axis", "1e4 m"},
      {{{"x_translation_along_axis", 1.0}, {"y_translation_along_axis", 2.0}},
       "/constraints/y_translation_along_axis",
       "only one"},
  };
  for (const Case& c : cases) {
    json doc = base;
    doc["constraints"] = c.constraints;
    const Result<Dataset> parsed = ParseDataset(doc);
    ASSERT_FALSE(parsed.ok()) << c.constraints.dump();
    EXPECT_EQ(parsed.error().path, c.path);
    EXPECT_NE(parsed.error().message.find(c.message), std::string::npos) << parsed.error().message;
  }
  json mm = base;
  mm["units"] = {{"length", "mm"}};
  mm["constraints"] = {{"y_translation_along_axis", -250.0}};
  const Result<Dataset> parsed = ParseDataset(mm);
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString();
  EXPECT_EQ(parsed->constraint.kind, AxisConstraint::Kind::kYAlongAxis);
  EXPECT_DOUBLE_EQ(parsed->constraint.value_m, -0.25);
}

}  // namespace
}  // namespace handeye
