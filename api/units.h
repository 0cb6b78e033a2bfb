// Length and angle units at the API boundary. Inside the solver everything is metres and radians;
// a session (or a single pose) may declare millimetres and/or degrees, converted on the way in/out.
#pragma once

#include <string>
#include <string_view>

#include "solver/status.h"
#include "solver/units.h"

namespace handeye {

// Parse "m" / "mm" and "rad" / "deg" (exact, lower case; solver/setting_names.h). Errors are
// InvalidInput with an empty path; callers fill in the JSON path of the field.
Result<LengthUnit> ParseLengthUnit(std::string_view name);
Result<AngleUnit> ParseAngleUnit(std::string_view name);
std::string LengthUnitName(LengthUnit unit);
std::string AngleUnitName(AngleUnit unit);

// Metres in one of `unit`: 1 for m, 1e-3 for mm. A length L in `unit` is L * MetresPer(unit) m.
double MetresPer(LengthUnit unit);
// Radians in one of `unit`: 1 for rad, pi/180 for deg.
double RadiansPer(AngleUnit unit);

}  // namespace handeye
