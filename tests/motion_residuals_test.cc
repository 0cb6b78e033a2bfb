// Per-motion residuals formed again on request (server/motion_residuals.h, issue 18): the daemon
// stores a pose session's solve without its per-motion rows, and the rows rebuilt from the stored
// document and pairs are the ones the solve itself wrote, whatever happened to the session's pairs
// since; a document whose data cannot be reconstructed is refused with the reason, never answered
// with other rows.
#include "server/motion_residuals.h"

#include <gtest/gtest.h>

#include <functional>

#include "server/session_solver.h"
#include "server/solve_pruning.h"
#include "solver/simulation.h"
#include "storage_test_support.h"

namespace handeye::server {
namespace {

using nlohmann::json;
using storage::testing::MustOpen;
using storage::testing::TempDir;

struct Case {
  const char* name;
  Configuration configuration;
  LengthUnit unit;
  int stops;  // beyond 60: the informative motion selection instead of all pairs
};

const Case kCases[] = {
    {"eye_in_hand_m", Configuration::kEyeInHand, LengthUnit::kMetre, 14},
    {"eye_to_hand_mm", Configuration::kEyeToHand, LengthUnit::kMillimetre, 14},
    {"eye_in_hand_mm_selected", Configuration::kEyeInHand, LengthUnit::kMillimetre, 70},
    {"eye_to_hand_m_selected", Configuration::kEyeToHand, LengthUnit::kMetre, 70},
};

std::vector<storage::NewPair> Pairs(const std::vector<PosePair>& run, std::size_t from,
                                    std::size_t to) {
  std::vector<storage::NewPair> pairs;
  for (std::size_t k = from; k < to; ++k) {
    // Every other pair with a client id: the per-pose rows name both kinds.
    std::optional<std::string> id;
    if (k % 2 == 0) id = "stop-" + std::to_string(k);
    pairs.push_back({id, "{}", run[k].T_base_flange, run[k].T_cam_target});
  }
  return pairs;
}

// Rows equal to rounding: X's translation comes back from the document's length unit.
void ExpectSameRows(const json& rebuilt, const json& written) {
  ASSERT_TRUE(written.is_array());
  ASSERT_FALSE(written.empty());
  ASSERT_EQ(rebuilt.size(), written.size());
  for (std::size_t k = 0; k < written.size(); ++k) {
    EXPECT_EQ(rebuilt[k]["i"], written[k]["i"]) << k;
    EXPECT_EQ(rebuilt[k]["j"], written[k]["j"]) << k;
    for (const char* key : {"rotation_deg", "translation"}) {
      const double a = rebuilt[k][key].get<double>(), b = written[k][key].get<double>();
      EXPECT_NEAR(a, b, 1e-12 * std::abs(b) + 1e-15) << key << " of motion " << k;
    }
  }
}

class MotionResidualsTest : public ::testing::TestWithParam<Case> {
 protected:
  // A session of the case's stops, solved (refined) and stored; `written_` is the solve's full
  // document as it came out of the solver, per-motion rows included.
  void SetUp() override {
    store_ = MustOpen(dir_.File("handeye.db"));
    ASSERT_NE(store_, nullptr);
    storage::SessionSpec spec;
    spec.name = GetParam().name;
    spec.configuration = GetParam().configuration;
    spec.length_unit = GetParam().unit;
    id_ = store_->CreateSession(spec).value().id;
    Rng rng(5);
    run_ = SimulateRun(RealisticCellScenario(GetParam().configuration, GetParam().stops + 4), rng)
               .pairs;
    const auto stops = static_cast<std::size_t>(GetParam().stops);
    ASSERT_TRUE(store_->AppendPairs(id_, Pairs(run_, 0, stops)).ok());
    ASSERT_TRUE(store_->SetExcluded(id_, 3, true).ok());  // left out of the solve
    const auto outcome = SolveAndRecord(*store_, id_, storage::SolveTrigger::kAuto, std::nullopt);
    ASSERT_TRUE(outcome.ok()) << outcome.status().ToString();
    ASSERT_EQ(outcome->state, storage::SessionState::kSolved) << outcome->reason;
    written_ = outcome->calibration;
    stored_ = json::parse(store_->LatestSolve(id_).value().value().calibration_json);
  }

  std::optional<json> Rebuild(const json& document, std::string* why) {
    const storage::Session session = store_->GetSession(id_).value();
    const std::vector<storage::PairRecord> pairs = store_->GetPairs(id_).value();
    return RebuildMotionResiduals(session, pairs, document, why);
  }

  TempDir dir_;
  std::unique_ptr<storage::Store> store_;
  std::string id_;
  std::vector<PosePair> run_;
  json written_, stored_;
};

TEST_P(MotionResidualsTest, TheStoredDocumentLeavesOutOnlyTheMotionRows) {
  ASSERT_TRUE(written_["residuals"].contains("per_motion"));
  EXPECT_FALSE(stored_["residuals"].contains("per_motion"));
  EXPECT_TRUE(NeedsMotionResiduals(stored_));
  json lean = written_;
  lean["residuals"].erase("per_motion");
  lean.erase("solve_number");  // set on the outcome after storing
  EXPECT_EQ(stored_, lean);
}

TEST_P(MotionResidualsTest, RebuiltRowsAreTheSolvesOwn) {
  std::string why;
  const std::optional<json> rebuilt = Rebuild(stored_, &why);
  ASSERT_TRUE(rebuilt.has_value()) << why;
  ExpectSameRows(*rebuilt, written_["residuals"]["per_motion"]);
}

// The pairs a solve used are the ones its document lists, not the session's current ones.
TEST_P(MotionResidualsTest, RebuiltRowsAreTheSolvesOwnAfterThePairsChanged) {
  const auto stops = static_cast<std::size_t>(GetParam().stops);
  ASSERT_TRUE(store_->AppendPairs(id_, Pairs(run_, stops, stops + 4)).ok());
  ASSERT_TRUE(store_->SetExcluded(id_, 5, true).ok());
  ASSERT_TRUE(store_->SetExcluded(id_, 3, false).ok());
  std::string why;
  const std::optional<json> rebuilt = Rebuild(stored_, &why);
  ASSERT_TRUE(rebuilt.has_value()) << why;
  ExpectSameRows(*rebuilt, written_["residuals"]["per_motion"]);
}

TEST_P(MotionResidualsTest, ADocumentWhoseDataCannotBeReconstructedIsRefused) {
  const struct {
    const char* what;
    std::function<void(json&)> change;
    const char* reason;
  } kRefusals[] = {
      {"a pair no longer stored", [](json& d) { d["residuals"]["per_pose"][0]["index"] = 999; },
       "pair 999 of the solve is not stored any more"},
      {"a pair of another id", [](json& d) { d["residuals"]["per_pose"][0]["id"] = "other"; },
       "has another id than the solve's"},
      {"no per-pose rows", [](json& d) { d["residuals"].erase("per_pose"); },
       "does not list the pairs"},
      {"another motion count",
       [](json& d) { d["motions_used"] = d["motions_used"].get<int>() + 1; },
       "do not reproduce its residuals"},
      {"another motion summary",
       [](json& d) {
         d["residuals"]["translation"]["rms"] =
             2 * d["residuals"]["translation"]["rms"].get<double>();
       },
       "do not reproduce its residuals"},
      {"another X",
       [](json& d) { d["X"]["matrix"][0][3] = d["X"]["matrix"][0][3].get<double>() + 0.01; },
       "do not reproduce its residuals"},
  };
  for (const auto& refusal : kRefusals) {
    json document = stored_;
    refusal.change(document);
    std::string why;
    EXPECT_FALSE(Rebuild(document, &why).has_value()) << refusal.what;
    EXPECT_NE(why.find(refusal.reason), std::string::npos) << refusal.what << ": " << why;
  }
}

// Documents stored with their rows (by older versions; stream sessions') are served as stored, and
// a pruned summary has no rows to rebuild.
TEST_P(MotionResidualsTest, DocumentsWithRowsAndPrunedSummariesNeedNone) {
  json with_rows = written_;
  with_rows.erase("solve_number");
  EXPECT_FALSE(NeedsMotionResiduals(with_rows));
  EXPECT_FALSE(NeedsMotionResiduals(PrunedDocument(written_)));
  EXPECT_FALSE(NeedsMotionResiduals(json::object()));
}

TEST_P(MotionResidualsTest, StreamSessionsStoreTheirRows) {
  json document = written_;
  const json before = document;
  EXPECT_TRUE(
      json::parse(StoredCalibrationText(document, storage::Intake::kStream))["residuals"].contains(
          "per_motion"));
  EXPECT_FALSE(
      json::parse(StoredCalibrationText(document, storage::Intake::kPairs))["residuals"].contains(
          "per_motion"));
  EXPECT_EQ(document, before);  // the caller's document keeps its rows
}

INSTANTIATE_TEST_SUITE_P(Configurations, MotionResidualsTest, ::testing::ValuesIn(kCases),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace handeye::server
