// Suggested stops as JSON (issue 15), shared by the daemon's .../suggestions and `handeye suggest`:
//   {"robot": POSE, "camera_expected": POSE, "predicted_uncertainty": UNCERTAINTY | null}
// POSE is {"matrix": 4x4, lengths in `unit`} plus, for the robot and when a vendor format is
// given, that form under its name ({"kuka": [...]}, as VendorFormsJson writes it). UNCERTAINTY is
// {"rotation_deg": {"total"}, "translation": {"total", "unit"}}.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "api/units.h"
#include "solver/pose_forms.h"
#include "solver/suggest.h"

namespace handeye {

nlohmann::json MatrixOnlyJson(const Pose& T, LengthUnit unit);
nlohmann::json UncertaintyTotalsJson(const std::optional<UncertaintyTotals>& totals,
                                     LengthUnit unit);
nlohmann::json SuggestionJson(const Suggestion& suggestion, LengthUnit unit,
                              const std::optional<VendorFormat>& robot_format);

}  // namespace handeye
