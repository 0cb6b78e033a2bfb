// The `noise` setting (issue 13) of the session's `solver`, the dataset document and `handeye
// solve`, and the calibration document's `noise_model`. Rotations in degrees, lengths in the
// session's (or document's) unit:
//
//   "auto"  (the default: every σ estimated from the data, solver/noise_estimation.h)
//   {"camera": {"rotation_deg"?, "translation"?, "translation_depth"?},
//    "robot": {"rotation_deg"?, "translation"?}}   the components given are fixed, the rest
//                                                   estimated (all five given: a fixed model)
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "api/units.h"
#include "solver/calibrate.h"
#include "solver/noise_model.h"
#include "solver/status.h"

namespace handeye {

struct NoiseSpec {
  NoiseModel values;   // the fixed components' values (the others: the defaults)
  NoiseFlags fixed{};  // which components were given
};

// "auto" or the object above at `path`; every value a positive finite number. Errors name the
// field, e.g. "/solver/noise/camera/translation: must be a positive number".
Result<NoiseSpec> ParseNoiseJson(const nlohmann::json& j, const std::string& path, LengthUnit unit);
// The inverse: "auto" when nothing is fixed.
nlohmann::json NoiseSpecToJson(const NoiseSpec& spec, LengthUnit unit);
// Sets the refinement's prior and fixed components from `spec`.
void ApplyNoiseSpec(const NoiseSpec& spec, RefineOptions& options);

// The calibration document's "noise_model": the σ's the refinement used, which were estimated,
// fixed or held, the a-posteriori variance factor and whether the uncertainty was scaled by it;
// null without a refinement.
nlohmann::json NoiseModelJson(const Calibration& c, LengthUnit unit);

}  // namespace handeye
