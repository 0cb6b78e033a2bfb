#include "api/units.h"

#include "solver/geometry.h"
#include "solver/setting_names.h"

namespace handeye {

Result<LengthUnit> ParseLengthUnit(std::string_view name) { return kLengthUnitNames.Parse(name); }

Result<AngleUnit> ParseAngleUnit(std::string_view name) { return kAngleUnitNames.Parse(name); }

std::string LengthUnitName(LengthUnit unit) { return std::string(kLengthUnitNames.Name(unit)); }

std::string AngleUnitName(AngleUnit unit) { return std::string(kAngleUnitNames.Name(unit)); }

double MetresPer(LengthUnit unit) { return unit == LengthUnit::kMetre ? 1.0 : 1e-3; }

double RadiansPer(AngleUnit unit) { return unit == AngleUnit::kRadian ? 1.0 : kPi / 180.0; }

}  // namespace handeye
