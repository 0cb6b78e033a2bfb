#include "api/constraints_json.h"

#include <cmath>

#include "api/pose_json.h"

namespace handeye {

namespace {

constexpr const char* kXKey = "x_translation_along_axis";
constexpr const char* kYKey = "y_translation_along_axis";
// Beyond this (m) a value is a unit mistake, like the translations refused by the pose parser.
constexpr double kMaxMagnitudeM = 1e4;

}  // namespace

Result<AxisConstraint> ParseConstraints(const nlohmann::json& j, const std::string& path,
                                        LengthUnit unit) {
  if (!j.is_object()) return TypeError(path, "object {\"x_translation_along_axis\"}", j);
  AxisConstraint constraint;
  for (const auto& [key, value] : j.items()) {
    const std::string field = JsonPointerChild(path, key);
    if (key != kXKey && key != kYKey) {
      return Error::InvalidInput(
          field, "unknown field '" + key + "' (expected " + kXKey + " or " + kYKey + ")");
    }
    if (constraint.kind != AxisConstraint::Kind::kNone) {
      return Error::InvalidInput(field, std::string("give only one of ") + kXKey + " and " + kYKey);
    }
    if (!value.is_number()) return TypeError(field, "number (length)", value);
    const double metres = value.get<double>() * MetresPer(unit);
    if (!std::isfinite(metres) || std::abs(metres) > kMaxMagnitudeM) {
      return Error::InvalidInput(field, "must be a finite length within 1e4 m");
    }
    constraint.kind =
        key == kXKey ? AxisConstraint::Kind::kXAlongAxis : AxisConstraint::Kind::kYAlongAxis;
    constraint.value_m = metres;
  }
  return constraint;
}

nlohmann::json ConstraintsToJson(const AxisConstraint& constraint, LengthUnit unit) {
  nlohmann::json j = nlohmann::json::object();
  if (constraint.kind == AxisConstraint::Kind::kNone) return j;
  const char* key = constraint.kind == AxisConstraint::Kind::kXAlongAxis ? kXKey : kYKey;
  j[key] = constraint.value_m / MetresPer(unit);
  return j;
}

}  // namespace handeye
