// The dataset document (api/dataset_json.h): a small valid document, its optional parts, and
// errors that name the JSON path of the offending field.
#include "api/dataset_json.h"

#include <gtest/gtest.h>

#include <fstream>
#include <ostream>
#include <set>
#include <string>

#include "api/calibration_json.h"
#include "solver/pose_forms.h"
#include "solver/setting_names.h"
#include "test_support.h"

namespace handeye {
namespace {

using nlohmann::json;

constexpr const char* kDocument = R"({
  "name": "three stops",
  "description": "hand-written test data",
  "configuration": "eye_to_hand",
  "units": {"length": "mm", "angle": "deg"},
  "pairing": "consecutive",
  "reference_X": {"anything": ["goes", "here"]},
  "pairs": [
    {"id": "stop-a", "timestamp": "2024-05-01T10:00:00Z",
     "robot": {"translation": [100, 0, 0], "rotation_vector": [0, 0, 90]},
     "camera": {"matrix": [[1, 0, 0, 10], [0, 1, 0, 20], [0, 0, 1, 30], [0, 0, 0, 1]]}},
    {"timestamp": 1714557600.5,
     "robot": {"format": "kuka", "values": [0, 200, 0, 0, 90, 0]},
     "camera": {"translation": [0.01, 0.02, 0.03], "quaternion_wxyz": [1, 0, 0, 0],
                "length_unit": "m"}},
    {"id": "stop-c",
     "robot": {"translation": [0, 0, 300], "euler": {"sequence": "ZYX", "angles": [0, 0, 45]}},
     "camera": {"format": "ur", "values": [0.1, 0.2, 0.3, 0, 0, 0]}}
  ]
})";

TEST(DatasetJsonTest, ParsesASmallDocument) {
  auto parsed = ParseDatasetText(kDocument);
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString();
  const Dataset& d = *parsed;
  EXPECT_EQ(d.configuration, Configuration::kEyeToHand);
  EXPECT_EQ(d.pairing, Pairing::kConsecutive);
  EXPECT_EQ(d.units.length, LengthUnit::kMillimetre);
  EXPECT_EQ(d.units.angle, AngleUnit::kDegree);
  ASSERT_EQ(d.pairs.size(), 3u);
  ASSERT_EQ(d.ids, (std::vector<std::string>{"stop-a", "", "stop-c"}));
  for (int i = 0; i < 3; ++i) EXPECT_EQ(d.pairs[i].index, i);

  // Session units (mm, deg) apply to pose 0; the vendor format and the pose's own unit override.
  const Pose robot0 = MakePose(AxisRotation(2, kPi / 2), {0.1, 0, 0});
  EXPECT_TRUE(testing::PosesNear(d.pairs[0].T_base_flange, robot0, 1e-12, 1e-12));
  EXPECT_TRUE(testing::PosesNear(d.pairs[0].T_cam_target,
                                 MakePose(Eigen::Matrix3d::Identity(), {0.01, 0.02, 0.03}), 1e-12,
                                 1e-12));
  const Pose robot1 = MakePose(AxisRotation(1, kPi / 2), {0, 0.2, 0});
  EXPECT_TRUE(testing::PosesNear(d.pairs[1].T_base_flange, robot1, 1e-12, 1e-12));
  EXPECT_TRUE(testing::PosesNear(d.pairs[1].T_cam_target, d.pairs[0].T_cam_target, 1e-12, 1e-12));
  const Pose robot2 = MakePose(AxisRotation(0, kPi / 4), {0, 0, 0.3});
  EXPECT_TRUE(testing::PosesNear(d.pairs[2].T_base_flange, robot2, 1e-12, 1e-12));
  EXPECT_NEAR(d.pairs[2].T_cam_target.translation().z(), 0.3, 1e-15);
}

// The README's dataset snippet (its quaternion has norm 1.00025, as printed by a controller) is
// accepted, with its "..." line dropped.
TEST(DatasetJsonTest, ReadmeDatasetSnippetIsAccepted) {
  std::ifstream readme(HANDEYE_EXAMPLES_DIR "/../README.md");
  ASSERT_TRUE(readme) << "README.md not found";
  std::string line, snippet;
  bool inside = false;
  while (std::getline(readme, line)) {
    if (line.rfind("{\"configuration\": \"eye_in_hand\",", 0) == 0) inside = true;
    if (!inside) continue;
    if (line.find_first_not_of(' ') != std::string::npos &&
        line.substr(line.find_first_not_of(' ')) == "...") {
      continue;
    }
    snippet += line + "\n";
    if (line.rfind(" ]}", 0) == 0) break;
  }
  const std::size_t last_comma = snippet.rfind("}},");
  ASSERT_NE(last_comma, std::string::npos) << snippet;
  snippet.erase(last_comma + 2, 1);
  auto parsed = ParseDatasetText(snippet);
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString() << "\n" << snippet;
  EXPECT_EQ(parsed->pairs.size(), 2u);
  EXPECT_EQ(parsed->repairs.count, 1);  // the first camera quaternion
  EXPECT_NEAR(parsed->repairs.max_deviation, QuatWxyz(0.98, 0.01, 0.2, 0.0).norm() - 1.0, 1e-15);
}

TEST(DatasetJsonTest, DefaultsWhenOptionalPartsAreAbsent) {
  auto parsed = ParseDataset(json::parse(R"({"configuration": "eye_in_hand", "pairs": [
      {"robot": {"translation": [1, 2, 3], "quaternion_wxyz": [1, 0, 0, 0]},
       "camera": {"translation": [0, 0, 1], "rotation_vector": [0, 0, 0]}}]})"));
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString();
  EXPECT_EQ(parsed->configuration, Configuration::kEyeInHand);
  EXPECT_EQ(parsed->pairing, Pairing::kAll);
  EXPECT_EQ(parsed->units.length, LengthUnit::kMetre);
  EXPECT_EQ(parsed->units.angle, AngleUnit::kRadian);
  EXPECT_EQ(parsed->ids, std::vector<std::string>{""});
  EXPECT_DOUBLE_EQ(parsed->pairs[0].T_base_flange.translation().z(), 3.0);  // metres
}

TEST(DatasetJsonTest, NameHelpersRoundTrip) {
  for (Configuration c : {Configuration::kEyeInHand, Configuration::kEyeToHand}) {
    EXPECT_EQ(*ParseConfiguration(ConfigurationName(c)), c);
  }
  for (Pairing p : {Pairing::kAll, Pairing::kConsecutive}) {
    EXPECT_EQ(*ParsePairing(PairingName(p)), p);
  }
  for (Method m : {Method::kIdq, Method::kCdq, Method::kTsaiLenz, Method::kParkMartin}) {
    EXPECT_EQ(*ParseMethod(MethodName(m)), m);
  }
  for (TranslationNorm n : {TranslationNorm::kLinf, TranslationNorm::kL2}) {
    EXPECT_EQ(*ParseTranslationNorm(NormName(n)), n);
  }
  for (LengthUnit u : {LengthUnit::kMetre, LengthUnit::kMillimetre}) {
    EXPECT_EQ(*ParseLengthUnit(LengthUnitName(u)), u);
  }
  for (AngleUnit u : {AngleUnit::kRadian, AngleUnit::kDegree}) {
    EXPECT_EQ(*ParseAngleUnit(AngleUnitName(u)), u);
  }
  EXPECT_FALSE(ParseConfiguration("eye-in-hand").ok());
  EXPECT_FALSE(ParsePairing("every").ok());
}

// Each settings enum has one table (solver/setting_names.h): a name per enumerator, all distinct,
// read back as the enumerator; anything else refused with a message that lists the names.
template <typename Enum, std::size_t N>
void ExpectATableOfDistinctNames(const NameTable<Enum, N>& table) {
  SCOPED_TRACE(std::string(table.what));
  std::set<std::string_view> seen;
  for (std::size_t i = 0; i < N; ++i) {
    const auto value = static_cast<Enum>(i);
    EXPECT_FALSE(table.Name(value).empty());
    EXPECT_TRUE(seen.insert(table.Name(value)).second) << table.Name(value);
    EXPECT_EQ(table.Find(table.Name(value)), value);
    EXPECT_EQ(*table.Parse(table.Name(value)), value);
    EXPECT_EQ(table.Find(std::string(table.Name(value)) + " "), std::nullopt);
  }
  const Result<Enum> unknown = table.Parse("Newton");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().message,
            "unknown " + std::string(table.what) + " 'Newton': expected " + table.Choices());
}

TEST(SettingNames, EachTableRoundTripsItsNames) {
  ExpectATableOfDistinctNames(kMethodNames);
  ExpectATableOfDistinctNames(kTranslationNormNames);
  ExpectATableOfDistinctNames(kConfigurationNames);
  ExpectATableOfDistinctNames(kPairingNames);
  ExpectATableOfDistinctNames(kLengthUnitNames);
  ExpectATableOfDistinctNames(kAngleUnitNames);
  EXPECT_EQ(kMethodNames.Choices(), R"("idq", "cdq", "tsai" or "park")");
  EXPECT_EQ(kTranslationNormNames.Choices(), R"("linf" or "l2")");
  // The names the API documents and databases hold (DO NOT CHANGE).
  EXPECT_EQ(MethodName(Method::kTsaiLenz), std::string("tsai"));
  EXPECT_EQ(NormName(TranslationNorm::kLinf), std::string("linf"));
  EXPECT_EQ(LengthUnitName(LengthUnit::kMillimetre), "mm");
  EXPECT_EQ(AngleUnitName(AngleUnit::kDegree), "deg");
  EXPECT_EQ(ConfigurationName(Configuration::kEyeToHand), "eye_to_hand");
  EXPECT_EQ(PairingName(Pairing::kConsecutive), "consecutive");
}

// A valid two-pair document in which one field is then replaced (by JSON pointer) or removed.
json BaseDocument() {
  const json pose = {{"translation", {0, 0, 0}}, {"rotation_vector", {0, 0, 0}}};
  return {
      {"configuration", "eye_in_hand"},
      {"pairs",
       {{{"robot", pose}, {"camera", pose}, {"id", "a"}}, {{"robot", pose}, {"camera", pose}}}}};
}

struct DocumentError {
  std::string name;
  std::string pointer;  // field to change; "" for none
  json value;           // new value; null with remove = true deletes the field
  bool remove;
  std::string path;     // expected error path
  std::string message;  // expected substring
};

// gtest prints the parameter in test listings (and CTest test names): show the case name only.
void PrintTo(const DocumentError& c, std::ostream* os) { *os << c.name; }

class DatasetErrorTest : public ::testing::TestWithParam<DocumentError> {};

TEST_P(DatasetErrorTest, NamesTheField) {
  const DocumentError& c = GetParam();
  json doc = BaseDocument();
  if (c.remove) {
    const json::json_pointer ptr(c.pointer);
    doc[ptr.parent_pointer()].erase(ptr.back());
  } else {
    doc[json::json_pointer(c.pointer)] = c.value;
  }
  auto parsed = ParseDataset(doc);
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().code, ErrorCode::kInvalidInput);
  EXPECT_EQ(parsed.error().path, c.path) << parsed.error().message;
  EXPECT_NE(parsed.error().message.find(c.message), std::string::npos) << parsed.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    Dataset, DatasetErrorTest,
    ::testing::Values(
        DocumentError{"string_translation", "/pairs/1/camera/translation/2", "x", false,
                      "/pairs/1/camera/translation/2", "must be a finite number, got string"},
        DocumentError{"missing_configuration", "/configuration", nullptr, true, "/configuration",
                      "is required"},
        DocumentError{"bad_configuration", "/configuration", "eye_on_hand", false, "/configuration",
                      "unknown configuration 'eye_on_hand'"},
        DocumentError{"bad_pairing", "/pairing", "random", false, "/pairing",
                      "unknown pairing 'random'"},
        DocumentError{"bad_length_unit",
                      "/units",
                      {{"length", "inch"}},
                      false,
                      "/units/length",
                      "unknown length unit 'inch'"},
        DocumentError{"unknown_units_key",
                      "/units",
                      {{"time", "s"}},
                      false,
                      "/units/time",
                      "unknown field 'time'"},
        DocumentError{"missing_pairs", "/pairs", nullptr, true, "/pairs", "is required"},
        DocumentError{
            "pairs_not_array", "/pairs", {{"robot", 1}}, false, "/pairs", "must be an array"},
        DocumentError{"unknown_top_level", "/pose_pairs", json::array(), false, "/pose_pairs",
                      "unknown field 'pose_pairs'"},
        DocumentError{"missing_camera", "/pairs/1/camera", nullptr, true, "/pairs/1/camera",
                      "is required"},
        DocumentError{"unknown_pair_key", "/pairs/0/tool", "x", false, "/pairs/0/tool",
                      "unknown field 'tool'"},
        DocumentError{"id_not_string", "/pairs/1/id", 7, false, "/pairs/1/id",
                      "must be a string, got number"},
        DocumentError{"empty_id", "/pairs/0/id", "", false, "/pairs/0/id", "must not be empty"},
        DocumentError{"duplicate_id", "/pairs/1/id", "a", false, "/pairs/1/id", "duplicate id 'a'"},
        DocumentError{"bad_timestamp", "/pairs/0/timestamp", json::array(), false,
                      "/pairs/0/timestamp", "must be a string or number"},
        DocumentError{"pair_not_object", "/pairs/1", 3, false, "/pairs/1",
                      "must be a pair object"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(DatasetJsonTest, SyntaxErrorGivesTheBytePosition) {
  auto parsed = ParseDatasetText(R"({"configuration": "eye_in_hand", "pairs": [})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().path, "");
  EXPECT_NE(parsed.error().message.find("invalid JSON at byte 44"), std::string::npos)
      << parsed.error().message;
}

// nlohmann 3.11 refuses to parse a number that overflows a double (no silent inf).
TEST(DatasetJsonTest, OverflowingNumberIsRejected) {
  auto parsed = ParseDatasetText(R"({"configuration": "eye_in_hand", "pairs": [
      {"robot": {"translation": [1e400, 0, 0], "rotation_vector": [0, 0, 0]}}]})");
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().message.find("1e400"), std::string::npos) << parsed.error().message;
}

TEST(DatasetJsonTest, NotAnObject) {
  auto parsed = ParseDatasetText("[1, 2]");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.error().path, "");
  EXPECT_NE(parsed.error().message.find("must be a dataset object"), std::string::npos);
}

TEST(DatasetJsonTest, ParsePairJsonReportsItsIdAndIndex) {
  const json pair = {{"robot", {{"format", "ur"}, {"values", {0, 0, 0.5, 0, 0, 0}}}},
                     {"camera", {{"format", "fanuc"}, {"values", {0, 0, 500, 0, 0, 0}}}},
                     {"id", "p7"}};
  std::string id = "stale";
  auto parsed = ParsePairJson(pair, Units{}, "/pair", 7, &id);
  ASSERT_TRUE(parsed.ok()) << parsed.error().ToString();
  EXPECT_EQ(parsed->index, 7);
  EXPECT_EQ(id, "p7");
  EXPECT_TRUE(testing::PosesNear(parsed->T_base_flange, parsed->T_cam_target, 1e-15, 1e-15));
}

}  // namespace
}  // namespace handeye
