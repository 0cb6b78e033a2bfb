#include "api/pose_json.h"

#include <array>
#include <cmath>
#include <exception>
#include <optional>
#include <sstream>
#include <vector>

#include "solver/pose_forms.h"
#include "solver/setting_names.h"

namespace handeye {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 6> kRotationFields = {
    "matrix", "quaternion", "quaternion_wxyz", "quaternion_xyzw", "rotation_vector", "euler"};
constexpr std::array<const char*, 11> kPoseFields = {
    "matrix",      "quaternion", "quaternion_wxyz", "quaternion_xyzw", "rotation_vector", "euler",
    "translation", "format",     "values",          "length_unit",     "angle_unit"};

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The largest translation component accepted, in metres after unit conversion. Robot cells span
// metres to tens of metres; 1e4 m (10 km) leaves room for any of them in any frame, while a value
// beyond it is garbage or a unit mix-up, and one like 1e308 would overflow the solver's squares
// and products to infinity.
constexpr double kMaxTranslationMetres = 1e4;

// The pose (R, t_m), t_m in metres, or an error at component_path(i) for the first translation
// component beyond kMaxTranslationMetres.
template <typename ComponentPath>
Result<Pose> PoseWithinReach(const Eigen::Matrix3d& R, const Eigen::Vector3d& t_m,
                             ComponentPath component_path) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(t_m(i)) > kMaxTranslationMetres) {
      return Error::InvalidInput(component_path(i),
                                 "translation " + Num(t_m(i)) + " m is beyond the " +
                                     Num(kMaxTranslationMetres) +
                                     " m any robot cell spans (a wrong length unit?)");
    }
  }
  return MakePose(R, t_m);
}

// The largest angle accepted, in degrees: a pose states a few turns at most; beyond 1e4° a value
// is garbage or a unit mix-up, and at 1e300° not one digit of the rotation is left.
constexpr double kMaxAngleDeg = 1e4;

// An error at angle_path(i) for the first of `radians` beyond kMaxAngleDeg.
template <typename AnglePath>
std::optional<Error> CheckAngles(const Eigen::Vector3d& radians, AnglePath angle_path) {
  for (int i = 0; i < 3; ++i) {
    const double degrees = RadToDeg(radians(i));
    if (std::abs(degrees) > kMaxAngleDeg) {
      const std::string angle = std::isfinite(degrees) ? "angle " + Num(degrees) + "°" : "angle";
      return Error::InvalidInput(
          angle_path(i), angle + " is beyond ±" + Num(kMaxAngleDeg) + "° (a wrong angle unit?)");
    }
  }
  return std::nullopt;
}

// A rotation vector's matrix is NaN when its norm overflows (components near 1e308).
std::optional<Error> CheckFinite(const Eigen::Matrix3d& R, const std::string& path) {
  if (R.allFinite()) return std::nullopt;
  return Error::InvalidInput(path, "rotation too large to evaluate (its angle overflows)");
}

// The first key of `j` (an object) not in `allowed`, as an error at its own path.
template <std::size_t N>
std::optional<Error> CheckFields(const json& j, const std::string& path,
                                 const std::array<const char*, N>& allowed) {
  for (const auto& [key, value] : j.items()) {
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (!known) {
      return Error::InvalidInput(JsonPointerChild(path, key), "unknown field '" + key + "'");
    }
  }
  return std::nullopt;
}

Result<double> ReadNumber(const json& j, const std::string& path) {
  if (!j.is_number()) return TypeError(path, "finite number", j);
  const double v = j.get<double>();
  if (std::isnan(v)) return Error::InvalidInput(path, "must be a finite number, got NaN");
  if (!std::isfinite(v)) return Error::InvalidInput(path, "must be a finite number, got infinity");
  return v;
}

// An array of exactly `n` finite numbers.
Result<std::vector<double>> ReadNumbers(const json& j, const std::string& path, std::size_t n) {
  if (!j.is_array()) return TypeError(path, "array of " + std::to_string(n) + " numbers", j);
  if (j.size() != n) {
    return Error::InvalidInput(
        path, "expected " + std::to_string(n) + " numbers, got " + std::to_string(j.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    auto v = ReadNumber(j[i], JsonPointerChild(path, i));
    if (!v) return v.error();
    out.push_back(*v);
  }
  return out;
}

Result<Eigen::Vector3d> ReadVector3(const json& j, const std::string& path) {
  auto v = ReadNumbers(j, path, 3);
  if (!v) return v.error();
  return Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

// Unit quaternion (w, x, y, z) from raw components, or an error at `path` if it is not unit length
// within the tolerance (or, with normalize_quaternion, zero). *deviation = | |q| - 1 |.
Result<QuatWxyz> UnitQuaternion(const QuatWxyz& q, const std::string& path,
                                const PoseParseOptions& options, double* deviation) {
  const double norm = q.norm();
  if (options.normalize_quaternion) {
    if (norm < 1e-12) return Error::InvalidInput(path, "quaternion has zero length");
  } else if (!(std::abs(norm - 1.0) <= options.tolerance)) {
    return Error::InvalidInput(path, "quaternion is not unit length: norm " + Num(norm) +
                                         ", must be within " + Num(options.tolerance) +
                                         " of 1 (the pose tolerance)");
  }
  *deviation = std::abs(norm - 1.0);
  return QuatWxyz(q / norm);
}

Result<Eigen::Matrix3d> ParseQuaternionObject(const json& j, const std::string& path,
                                              const PoseParseOptions& options, double* deviation) {
  if (!j.is_object()) return TypeError(path, "object {\"w\", \"x\", \"y\", \"z\"}", j);
  constexpr std::array<const char*, 4> kKeys = {"w", "x", "y", "z"};
  if (auto e = CheckFields(j, path, kKeys)) return *e;
  QuatWxyz q;
  for (int i = 0; i < 4; ++i) {
    const std::string child = JsonPointerChild(path, kKeys[i]);
    if (!j.contains(kKeys[i])) return Error::InvalidInput(child, "is required");
    auto v = ReadNumber(j[kKeys[i]], child);
    if (!v) return v.error();
    q(i) = *v;
  }
  auto unit = UnitQuaternion(q, path, options, deviation);
  if (!unit) return unit.error();
  return RotationFromQuat(*unit);
}

// quaternion_wxyz or quaternion_xyzw (scalar_first says which).
Result<Eigen::Matrix3d> ParseQuaternionArray(const json& j, const std::string& path,
                                             bool scalar_first, const PoseParseOptions& options,
                                             double* deviation) {
  auto v = ReadNumbers(j, path, 4);
  if (!v) return v.error();
  const std::vector<double>& c = *v;
  const QuatWxyz q =
      scalar_first ? QuatWxyz(c[0], c[1], c[2], c[3]) : QuatWxyz(c[3], c[0], c[1], c[2]);
  auto unit = UnitQuaternion(q, path, options, deviation);
  if (!unit) return unit.error();
  return RotationFromQuat(*unit);
}

Result<Eigen::Matrix3d> ParseEuler(const json& j, const std::string& path, AngleUnit angle_unit) {
  if (!j.is_object()) return TypeError(path, "object {\"sequence\", \"angles\"}", j);
  constexpr std::array<const char*, 2> kKeys = {"sequence", "angles"};
  if (auto e = CheckFields(j, path, kKeys)) return *e;
  const std::string sequence_path = JsonPointerChild(path, "sequence");
  const std::string angles_path = JsonPointerChild(path, "angles");
  if (!j.contains("sequence")) return Error::InvalidInput(sequence_path, "is required");
  if (!j["sequence"].is_string()) {
    return TypeError(sequence_path, "string such as \"ZYX\"", j["sequence"]);
  }
  auto sequence = ParseEulerSequence(j["sequence"].get<std::string>());
  if (!sequence) return Error::InvalidInput(sequence_path, sequence.error().message);
  if (!j.contains("angles")) return Error::InvalidInput(angles_path, "is required");
  auto angles = ReadVector3(j["angles"], angles_path);
  if (!angles) return angles.error();
  const Eigen::Vector3d radians = *angles * RadiansPer(angle_unit);
  if (auto e = CheckAngles(radians, [&](int i) {
        return JsonPointerChild(angles_path, static_cast<std::size_t>(i));
      })) {
    return *e;
  }
  return RotationFromEuler(*sequence, radians);
}

// {"matrix": 4x4}: translation in `length_unit`. A rotation block within the tolerance of
// orthonormal, with det > 0, is replaced by its polar factor; *deviation = max |RᵀR - I|.
Result<Pose> ParseMatrix(const json& j, const std::string& path, LengthUnit length_unit,
                         const PoseParseOptions& options, double* deviation) {
  if (!j.is_array()) return TypeError(path, "array of 4 rows", j);
  if (j.size() != 4) {
    return Error::InvalidInput(path, "expected 4 rows, got " + std::to_string(j.size()));
  }
  Eigen::Matrix4d M;
  for (std::size_t r = 0; r < 4; ++r) {
    auto row = ReadNumbers(j[r], JsonPointerChild(path, r), 4);
    if (!row) return row.error();
    for (std::size_t c = 0; c < 4; ++c) M(r, c) = (*row)[c];
  }
  for (int c = 0; c < 4; ++c) {
    const double expected = c == 3 ? 1.0 : 0.0;
    if (!(std::abs(M(3, c) - expected) <= options.tolerance)) {
      return Error::InvalidInput(JsonPointerChild(JsonPointerChild(path, 3), c),
                                 "last row must be [0, 0, 0, 1], got " + Num(M(3, c)) + " here");
    }
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double orthonormality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthonormality <= options.tolerance)) {
    return Error::InvalidInput(
        path,
        "matrix is not a rigid transform: rotation part is not orthonormal (max |RᵀR - I| = " +
            Num(orthonormality) + ", must be at most " + Num(options.tolerance) +
            ", the pose tolerance)");
  }
  if (!(R.determinant() > 0)) {
    return Error::InvalidInput(path, "matrix is not a rigid transform: det R = " +
                                         Num(R.determinant()) + " (a reflection, not a rotation)");
  }
  *deviation = orthonormality;
  return PoseWithinReach(
      ProjectToRotation(R), M.topRightCorner<3, 1>() * MetresPer(length_unit), [&](int r) {
        return JsonPointerChild(JsonPointerChild(path, static_cast<std::size_t>(r)), 3);
      });
}

// {"format", "values"}: the vendor fixes the units, so nothing else may be given.
Result<Pose> ParseVendorPose(const json& j, const std::string& path,
                             const PoseParseOptions& options, double* deviation) {
  for (const auto& [key, value] : j.items()) {
    if (key == "format" || key == "values") continue;
    return Error::InvalidInput(JsonPointerChild(path, key),
                               "'" + key +
                                   "' cannot be combined with 'format': a vendor pose "
                                   "holds its own translation, rotation and units");
  }
  const std::string format_path = JsonPointerChild(path, "format");
  const std::string values_path = JsonPointerChild(path, "values");
  if (!j.contains("format")) return Error::InvalidInput(format_path, "is required with 'values'");
  if (!j.contains("values")) return Error::InvalidInput(values_path, "is required with 'format'");
  if (!j["format"].is_string()) return TypeError(format_path, "string", j["format"]);
  auto format = ParseVendorFormat(j["format"].get<std::string>());
  if (!format) return Error::InvalidInput(format_path, format.error().message);
  auto values = ReadNumbers(j["values"], values_path, VendorValueCount(*format));
  if (!values) return values.error();
  // Every vendor format starts with x, y, z.
  auto value_path = [&](int i) {
    return JsonPointerChild(values_path, static_cast<std::size_t>(i));
  };
  if (*format == VendorFormat::kAbb) {
    const std::vector<double>& v = *values;
    auto q = UnitQuaternion(QuatWxyz(v[3], v[4], v[5], v[6]), values_path, options, deviation);
    if (!q) return q.error();
    return PoseWithinReach(RotationFromQuat(*q), Eigen::Vector3d(v[0], v[1], v[2]) * 1e-3,
                           value_path);
  }
  const std::vector<double>& v = *values;  // x, y, z, then three angles (UR: rad, else deg)
  const double radians_per = *format == VendorFormat::kUr ? 1.0 : DegToRad(1.0);
  if (auto e = CheckAngles(Eigen::Vector3d(v[3], v[4], v[5]) * radians_per,
                           [&](int i) { return value_path(i + 3); })) {
    return *e;
  }
  const Pose T = PoseFromVendorValues(*format, *values);
  if (auto e = CheckFinite(T.linear(), values_path)) return *e;
  return PoseWithinReach(T.linear(), T.translation(), value_path);
}

Result<Pose> ParsePoseUnchecked(const json& j, const Units& defaults, const std::string& path,
                                const PoseParseOptions& options, double* deviation) {
  if (!j.is_object()) return TypeError(path, "pose object", j);
  if (auto e = CheckFields(j, path, kPoseFields)) return *e;
  if (j.contains("format") || j.contains("values")) {
    return ParseVendorPose(j, path, options, deviation);
  }

  Units units = defaults;
  if (j.contains("length_unit")) {
    const std::string p = JsonPointerChild(path, "length_unit");
    if (!j["length_unit"].is_string()) {
      return TypeError(p, "string " + kLengthUnitNames.Choices(), j["length_unit"]);
    }
    auto unit = ParseLengthUnit(j["length_unit"].get<std::string>());
    if (!unit) return Error::InvalidInput(p, unit.error().message);
    units.length = *unit;
  }
  if (j.contains("angle_unit")) {
    const std::string p = JsonPointerChild(path, "angle_unit");
    if (!j["angle_unit"].is_string()) {
      return TypeError(p, "string " + kAngleUnitNames.Choices(), j["angle_unit"]);
    }
    auto unit = ParseAngleUnit(j["angle_unit"].get<std::string>());
    if (!unit) return Error::InvalidInput(p, unit.error().message);
    units.angle = *unit;
  }

  std::string rotation;
  for (const char* name : kRotationFields) {
    if (!j.contains(name)) continue;
    if (!rotation.empty()) {
      return Error::InvalidInput(
          JsonPointerChild(path, name),
          "more than one rotation field ('" + rotation + "' and '" + name + "'): give exactly one");
    }
    rotation = name;
  }
  if (rotation.empty()) {
    return Error::InvalidInput(path,
                               "missing rotation: give exactly one of matrix, quaternion, "
                               "quaternion_wxyz, quaternion_xyzw, rotation_vector, euler "
                               "(or format + values)");
  }
  const std::string rotation_path = JsonPointerChild(path, rotation);
  const std::string translation_path = JsonPointerChild(path, "translation");
  if (rotation == "matrix") {
    if (j.contains("translation")) {
      return Error::InvalidInput(translation_path,
                                 "must not be given with 'matrix' (the matrix's "
                                 "last column is the translation)");
    }
    return ParseMatrix(j["matrix"], rotation_path, units.length, options, deviation);
  }

  if (!j.contains("translation")) {
    return Error::InvalidInput(translation_path, "is required with '" + rotation + "'");
  }
  auto t = ReadVector3(j["translation"], translation_path);
  if (!t) return t.error();

  const json& r = j[rotation];
  Result<Eigen::Matrix3d> R = Eigen::Matrix3d(Eigen::Matrix3d::Identity());
  if (rotation == "quaternion") {
    R = ParseQuaternionObject(r, rotation_path, options, deviation);
  } else if (rotation == "quaternion_wxyz" || rotation == "quaternion_xyzw") {
    R = ParseQuaternionArray(r, rotation_path, rotation == "quaternion_wxyz", options, deviation);
  } else if (rotation == "rotation_vector") {
    auto v = ReadVector3(r, rotation_path);
    if (!v) return v.error();
    if (auto e = CheckAngles(*v * RadiansPer(units.angle), [&](int i) {
          return JsonPointerChild(rotation_path, static_cast<std::size_t>(i));
        })) {
      return *e;
    }
    R = RotationFromRotationVector(*v * RadiansPer(units.angle));
    if (auto e = CheckFinite(*R, rotation_path)) return *e;
  } else {  // euler
    R = ParseEuler(r, rotation_path, units.angle);
  }
  if (!R) return R.error();
  return PoseWithinReach(*R, *t * MetresPer(units.length), [&](int i) {
    return JsonPointerChild(translation_path, static_cast<std::size_t>(i));
  });
}

}  // namespace

std::string JsonPointerChild(const std::string& path, std::string_view key) {
  std::string out = path + "/";
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string JsonPointerChild(const std::string& path, std::size_t index) {
  return path + "/" + std::to_string(index);
}

Error TypeError(const std::string& path, std::string_view what, const nlohmann::json& found) {
  const bool vowel =
      !what.empty() && std::string_view("aeiou").find(what[0]) != std::string_view::npos;
  return Error::InvalidInput(path, std::string("must be ") + (vowel ? "an " : "a ") +
                                       std::string(what) + ", got " + found.type_name());
}

Result<Pose> ParsePose(const nlohmann::json& j, const Units& defaults, const std::string& path,
                       const PoseParseOptions& options, PoseRepairs* repairs) {
  try {
    double deviation = 0.0;
    Result<Pose> pose = ParsePoseUnchecked(j, defaults, path, options, &deviation);
    if (pose && repairs) repairs->Record(deviation);
    return pose;
  } catch (const std::exception& e) {  // should not happen: every access above is type-checked
    return Error::InvalidInput(path, std::string("invalid pose: ") + e.what());
  }
}

nlohmann::json PoseToJson(const Pose& T, LengthUnit unit) {
  const double scale = 1.0 / MetresPer(unit);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation() * scale;
  json matrix = json::array();
  for (int r = 0; r < 3; ++r) matrix.push_back({R(r, 0), R(r, 1), R(r, 2), t(r)});
  matrix.push_back({0.0, 0.0, 0.0, 1.0});
  const QuatWxyz q = QuatFromRotation(R);  // w >= 0
  const Eigen::Vector3d rv = RotationVectorFromRotation(R);
  return {{"matrix", matrix},
          {"translation", {t.x(), t.y(), t.z()}},
          {"quaternion", {{"w", q(0)}, {"x", q(1)}, {"y", q(2)}, {"z", q(3)}}},
          {"rotation_vector", {rv.x(), rv.y(), rv.z()}},
          {"length_unit", LengthUnitName(unit)}};
}

nlohmann::json VendorFormsJson(const Pose& T) {
  json out = json::object();
  for (VendorFormat format : kAllVendorFormats) {
    out[VendorFormatName(format)] = VendorValuesFromPose(format, T);
  }
  return out;
}

}  // namespace handeye
