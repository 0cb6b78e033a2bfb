// `constraints` (issue 14): the measured translation along the rotation axis that completes X for
// four-axis (SCARA, palletiser) data, in the dataset document, the session and the solve request:
//
//   {"x_translation_along_axis": v}   X's translation along the axis k (solver/four_axis.h), or
//   {"y_translation_along_axis": v}   Y's along k (eye-in-hand the target's height in the base
//                                     frame, eye-to-hand the target's offset on the flange)
//
// v in the document's (session's) length unit; at most one of the two; {} means none.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "api/units.h"
#include "solver/four_axis.h"
#include "solver/status.h"

namespace handeye {

// Errors name the field under `path`, e.g. "/constraints/x_translation_along_axis".
Result<AxisConstraint> ParseConstraints(const nlohmann::json& j, const std::string& path,
                                        LengthUnit unit);

// The object above ({} for none), v in `unit`.
nlohmann::json ConstraintsToJson(const AxisConstraint& constraint, LengthUnit unit);

}  // namespace handeye
