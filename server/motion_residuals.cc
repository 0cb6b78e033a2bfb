#include "server/motion_residuals.h"

#include <cmath>
#include <limits>
#include <vector>

#include "api/calibration_json.h"
#include "api/units.h"
#include "server/session_solver.h"
#include "server/solved_model.h"

namespace handeye::server {

namespace {

using nlohmann::json;

const json& PerPoseRows(const json& document) {
  static const json kNone;
  if (!document.is_object() || !document.contains("residuals")) return kNone;
  const json& residuals = document["residuals"];
  if (!residuals.is_object() || !residuals.contains("per_pose")) return kNone;
  return residuals["per_pose"];
}

// The pairs the per-pose rows name, in their order (the solve's order: arrival order), or
// std::nullopt with *why when a row names no stored pair or a pair with another client id.
std::optional<std::vector<PosePair>> SolvePairs(std::span<const storage::PairRecord> pairs,
                                                const json& rows, std::string* why) {
  std::vector<PosePair> used;
  used.reserve(rows.size());
  for (const json& row : rows) {
    const json index = row.is_object() ? row.value("index", json()) : json();
    if (!index.is_number_unsigned() || index.get<std::size_t>() >= pairs.size() ||
        pairs[index.get<std::size_t>()].index != index.get<std::int64_t>()) {
      *why = "pair " + index.dump() + " of the solve is not stored any more";
      return std::nullopt;
    }
    const storage::PairRecord& pair = pairs[index.get<std::size_t>()];
    const json id = row.value("id", json());
    if (id != (pair.client_id ? json(*pair.client_id) : json(nullptr))) {
      *why = "pair " + index.dump() + " has another id than the solve's (" + id.dump() + ")";
      return std::nullopt;
    }
    used.push_back({pair.T_base_flange, pair.T_cam_target, static_cast<int>(pair.index)});
  }
  return used;
}

bool Close(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)) + 1e-12;
}

// Whether `values` summarise as the stored summary {"rms", "mean", "max"} (to rounding: X's
// translation comes back from the document's unit).
bool SummarisesAs(const std::vector<double>& values, const json& stored) {
  if (!stored.is_object()) return false;
  constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();  // never Close
  const Summary s = Summarize(values);
  return Close(s.rms, stored.value("rms", kMissing)) &&
         Close(s.mean, stored.value("mean", kMissing)) &&
         Close(s.max, stored.value("max", kMissing));
}

// Whether the rebuilt rows are the solve's: as many as it used, with its summary figures.
bool MatchesDocument(const std::vector<MotionResidual>& rows, const json& document,
                     double per_metre) {
  if (document.value("motions_used", json()) != json(rows.size())) return false;
  std::vector<double> rotations, translations;
  for (const MotionResidual& r : rows) {
    rotations.push_back(r.rotation_deg);
    translations.push_back(r.translation_m * per_metre);
  }
  const json& residuals = document["residuals"];
  return SummarisesAs(rotations, residuals.value("rotation_deg", json())) &&
         SummarisesAs(translations, residuals.value("translation", json()));
}

}  // namespace

bool NeedsMotionResiduals(const json& document) {
  return PerPoseRows(document).is_array() && !document["residuals"].contains("per_motion");
}

std::string StoredCalibrationText(json& document, storage::Intake intake) {
  const auto dump = [&] { return document.dump(-1, ' ', false, json::error_handler_t::replace); };
  if (intake != storage::Intake::kPairs || !document.contains("residuals")) return dump();
  json& residuals = document["residuals"];
  if (!residuals.is_object() || !residuals.contains("per_motion")) return dump();
  // Moved out and back rather than copied: the rows are most of a large document.
  json rows = std::move(residuals["per_motion"]);
  residuals.erase("per_motion");
  std::string text = dump();
  residuals["per_motion"] = std::move(rows);
  return text;
}

std::optional<json> RebuildMotionResiduals(const storage::Session& session,
                                           std::span<const storage::PairRecord> pairs,
                                           const json& document, std::string* why) {
  const json& rows = PerPoseRows(document);
  if (!rows.is_array()) {
    *why = "the solve's document does not list the pairs it was solved on";
    return std::nullopt;
  }
  const double metres_per = SessionMetresPer(session);
  const std::optional<Pose> X = StoredPose(document.value("X", json()), metres_per);
  if (!X) {
    *why = "the solve's document has no X";
    return std::nullopt;
  }
  const std::optional<std::vector<PosePair>> used = SolvePairs(pairs, rows, why);
  if (!used) return std::nullopt;
  const CalibrationOptions options = OptionsFor(session, session.spec.solver);
  const std::vector<Motion> motions =
      UsableMotions(CalibrationMotions(*used, options), options.thresholds);
  const std::vector<MotionResidual> residuals = MotionResiduals(motions, *used, *X);
  if (!MatchesDocument(residuals, document, 1.0 / metres_per)) {
    *why =
        "the motions formed again from the solve's pairs do not reproduce its residuals (its "
        "pairs or this version's motion selection differ from the solve's)";
    return std::nullopt;
  }
  return MotionResidualsToJson(residuals, session.spec.length_unit);
}

}  // namespace handeye::server
