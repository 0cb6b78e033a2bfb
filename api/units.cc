#include "api/units.h"

#include "solver/geometry.h"

namespace handeye {

Result<LengthUnit> ParseLengthUnit(std::string_view name) {
  if (name == "m") return LengthUnit::kMetre;
  if (name == "mm") return LengthUnit::kMillimetre;
  return Error::InvalidInput(
      "", "unknown length unit '" + std::string(name) + "': expected \"m\" or \"mm\"");
}

Result<AngleUnit> ParseAngleUnit(std::string_view name) {
  if (name == "rad") return AngleUnit::kRadian;
  if (name == "deg") return AngleUnit::kDegree;
  return Error::InvalidInput(
      "", "unknown angle unit '" + std::string(name) + "': expected \"rad\" or \"deg\"");
}

std::string LengthUnitName(LengthUnit unit) { return unit == LengthUnit::kMetre ? "m" : "mm"; }

std::string AngleUnitName(AngleUnit unit) { return unit == AngleUnit::kRadian ? "rad" : "deg"; }

double MetresPer(LengthUnit unit) { return unit == LengthUnit::kMetre ? 1.0 : 1e-3; }

double RadiansPer(AngleUnit unit) { return unit == AngleUnit::kRadian ? 1.0 : kPi / 180.0; }

}  // namespace handeye
