// A pruned solve document (server/solve_pruning.h) still gives the solve history the summary the
// whole document gave, and holds none of the document's rows.
#include "server/solve_pruning.h"

#include <gtest/gtest.h>

#include "server/session_json.h"

namespace handeye::server {
namespace {

using nlohmann::json;

// A calibration document with the shape the daemon stores: summaries beside per-pose rows.
json StoredDocument() {
  const json matrix = {{1, 0, 0, 0.1}, {0, 1, 0, 0.2}, {0, 0, 1, 0.3}, {0, 0, 0, 1}};
  return {{"X", {{"matrix", matrix}}},
          {"Y", {{"matrix", matrix}}},
          {"configuration", "eye_in_hand"},
          {"method", "idq"},
          {"translation_norm", "linf"},
          {"pairing", "pairs"},
          {"pose_count", 14},
          {"motion_count", 91},
          {"motions_used", 91},
          {"refined", true},
          {"duration_ms", 12.5},
          {"solve_number", 3},
          {"uncertainty", {{"rotation_deg", {0.01, 0.02, 0.03}}}},
          {"diagnostics", {{"warm_start", true}}},
          {"residuals",
           {{"rotation_deg", {{"rms", 0.1}, {"max", 0.3}}},
            {"translation", {{"rms", 0.001}, {"max", 0.002}}},
            {"pose_rotation_deg", {{"rms", 0.05}}},
            {"pose_translation", {{"rms", 0.0005}}},
            {"linf", 0.0021},
            {"per_pose", json::array({{{"index", 0}}, {{"index", 1}}})}}}};
}

storage::SolveRecord Record(const json& document) {
  storage::SolveRecord record;
  record.number = 3;
  record.trigger = storage::SolveTrigger::kAuto;
  record.calibration_json = document.dump();
  record.created_at_ms = 1766620800000;
  record.read_revision = 42;
  return record;
}

TEST(SolvePruning, APrunedDocumentListsAsTheWholeDocumentDid) {
  const json whole = StoredDocument();
  const json pruned = PrunedDocument(whole);
  EXPECT_TRUE(IsPrunedDocument(pruned));
  EXPECT_FALSE(IsPrunedDocument(whole));
  const json listed = SolveSummaryJson(Record(whole));
  for (const char* key : kSolveSummaryFields) EXPECT_TRUE(listed.contains(key)) << key;
  for (const char* key : kSolveSummaryResidualFields) {
    EXPECT_TRUE(listed["residuals"].contains(key)) << key;
  }
  EXPECT_EQ(SolveSummaryJson(Record(pruned)), listed);
}

TEST(SolvePruning, APrunedDocumentKeepsTheSummariesAndDropsTheRows) {
  const json pruned = PrunedDocument(StoredDocument());
  EXPECT_FALSE(pruned["residuals"].contains("per_pose"));
  EXPECT_FALSE(pruned.contains("uncertainty"));
  EXPECT_FALSE(pruned.contains("diagnostics"));
  for (const char* key : {"Y", "configuration", "method", "motion_count", "refined"}) {
    EXPECT_EQ(pruned[key], StoredDocument()[key]) << key;
  }
  EXPECT_EQ(pruned["residuals"]["linf"], 0.0021);
}

}  // namespace
}  // namespace handeye::server
