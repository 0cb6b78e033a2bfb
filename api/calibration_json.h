// The calibration document (schema Calibration in api/openapi.yaml): the output of `handeye solve`
// and the body of GET .../calibration. Lengths in the caller's length unit, rotations in degrees.
#pragma once

#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "api/pose_repairs.h"
#include "api/units.h"
#include "solver/calibrate.h"

namespace handeye {

// "idq" | "cdq" | "tsai" | "park"; "linf" | "l2". Errors have an empty path (the caller knows it).
Result<Method> ParseMethod(std::string_view name);
Result<TranslationNorm> ParseTranslationNorm(std::string_view name);

// `ids[k]` is the client id of the pair with arrival index k ("" or missing: none).
nlohmann::json CalibrationToJson(const Calibration& calibration, LengthUnit unit,
                                 const std::vector<std::string>& ids = {});

// The calibration document leaves the per-motion residuals ("residuals.per_motion", one row per
// motion: 13 732 rows, 1.2 MB for the bundled 169-stop example) out unless asked for; the per-pose
// residuals stay. DropMotionResiduals removes them from a document; LeanCalibrationJson parses a
// stored document's text without them (their rows are never built).
void DropMotionResiduals(nlohmann::json& document);
// The rows of "residuals.per_motion": {i, j, rotation_deg, translation} per motion, translations
// in `unit`.
nlohmann::json MotionResidualsToJson(std::span<const MotionResidual> rows, LengthUnit unit);
nlohmann::json LeanCalibrationJson(std::string_view document_text);

// Adds the intake's repairs to a calibration document: "diagnostics.repaired_poses" {count,
// max_deviation} and, when any pose was repaired, a line in "diagnostics.warnings".
void AddPoseRepairs(nlohmann::json& document, const PoseRepairs& repairs);

// The start a calibration document leaves for the next solve of the same cell (solver/refine.h
// WarmStart): its X and Y (from "matrix" in each pose's "length_unit") and, when it was refined,
// the σ's of its "noise_model". Errors name the field (`handeye solve --warm-start`).
Result<WarmStart> WarmStartFromJson(const nlohmann::json& document);

// {"rotation_deg": {"rms","mean","max"}, "translation": {"rms","mean","max","unit"}, ...}: the
// summary of one estimate's residuals (motion and pose figures).
nlohmann::json ResidualSummaryToJson(const ResidualSummary& summary, LengthUnit unit);

}  // namespace handeye
