#include "server/guidance_settings.h"

#include <cmath>

#include "api/pose_json.h"

namespace handeye::server {

namespace {

using nlohmann::json;

Error Invalid(const std::string& path, const std::string& message) {
  return Error::InvalidInput(path, message);
}

std::optional<Error> OnlyKeys(const json& object, const std::string& path,
                              std::initializer_list<const char*> allowed) {
  if (!object.is_object()) return TypeError(path, "object", object);
  return RejectUnknownKeys(object, path, allowed);
}

// A finite number in (low, high] (or [low, high] with `closed`).
std::optional<Error> ReadNumber(const json& object, const std::string& path, const char* key,
                                double low, double high, bool closed, double* out) {
  if (!object.contains(key)) return std::nullopt;
  const json& v = object[key];
  const std::string at = JsonPointerChild(path, key);
  if (!v.is_number() || !std::isfinite(v.get<double>())) return TypeError(at, "number", v);
  const double x = v.get<double>();
  if (x > high || x < low || (!closed && x == low)) {
    return Invalid(at, "must be " + std::string(closed ? "from " : "above ") + json(low).dump() +
                           (closed ? " to " : " and at most ") + json(high).dump());
  }
  *out = x;
  return std::nullopt;
}

std::optional<Error> ReadVector3(const json& v, const std::string& path, double scale,
                                 Eigen::Vector3d* out) {
  if (!v.is_array() || v.size() != 3) return TypeError(path, "array of 3 numbers", v);
  for (std::size_t k = 0; k < 3; ++k) {
    if (!v[k].is_number() || !std::isfinite(v[k].get<double>()))
      return TypeError(JsonPointerChild(path, k), "number", v[k]);
    (*out)(static_cast<int>(k)) = v[k].get<double>() * scale;
  }
  return std::nullopt;
}

std::optional<Error> ReadView(const json& v, double per_unit, ViewSettings* view) {
  if (auto e =
          OnlyKeys(v, "/view", {"max_off_axis_deg", "max_tilt_deg", "distance", "max_roll_deg"}))
    return e;
  if (auto e = ReadNumber(v, "/view", "max_off_axis_deg", 0, 90, false, &view->max_off_axis_deg))
    return e;
  if (auto e = ReadNumber(v, "/view", "max_tilt_deg", 0, 90, false, &view->max_tilt_deg)) return e;
  if (v.contains("max_roll_deg") && !v["max_roll_deg"].is_null()) {
    double roll = 0;
    if (auto e = ReadNumber(v, "/view", "max_roll_deg", 0, 180, false, &roll)) return e;
    view->max_roll_deg = roll;
  }
  if (v.contains("distance") && !v["distance"].is_null()) {
    const json& d = v["distance"];
    if (!d.is_array() || d.size() != 2 || !d[0].is_number() || !d[1].is_number() ||
        !std::isfinite(d[0].get<double>()) || !std::isfinite(d[1].get<double>())) {
      return TypeError("/view/distance", "array of 2 numbers [min, max]", d);
    }
    if (!(d[0].get<double>() > 0 && d[1].get<double>() > d[0].get<double>())) {
      return Invalid("/view/distance", "must be [min, max] with 0 < min < max");
    }
    view->min_distance_m = d[0].get<double>() * per_unit;
    view->max_distance_m = d[1].get<double>() * per_unit;
  }
  return std::nullopt;
}

}  // namespace

std::optional<Error> RejectUnknownKeys(const json& object, const std::string& path,
                                       std::initializer_list<const char*> allowed) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (!known) return Invalid(JsonPointerChild(path, key), "unknown field '" + key + "'");
  }
  return std::nullopt;
}

Result<GuidanceSettings> ParseGuidance(const json& body, LengthUnit unit) {
  GuidanceSettings s;
  const double per_unit = MetresPer(unit);
  if (body.contains("target") && !body["target"].is_null()) {
    const json& t = body["target"];
    if (auto e = OnlyKeys(t, "/target", {"rotation_deg", "translation"})) return *e;
    for (const char* key : {"rotation_deg", "translation"}) {
      if (!t.contains(key)) return Invalid(JsonPointerChild("/target", key), "is required");
    }
    AccuracyTarget target;
    double translation = 0;
    if (auto e = ReadNumber(t, "/target", "rotation_deg", 0, 180, false, &target.rotation_deg))
      return *e;
    if (auto e = ReadNumber(t, "/target", "translation", 0, 1e4 / per_unit, false, &translation))
      return *e;
    target.translation_m = translation * per_unit;
    s.target = target;
  }
  if (body.contains("view")) {
    if (auto e = ReadView(body["view"], per_unit, &s.view)) return *e;
  }
  if (body.contains("workspace") && !body["workspace"].is_null()) {
    const json& w = body["workspace"];
    if (auto e = OnlyKeys(w, "/workspace", {"min", "max"})) return *e;
    Workspace box;
    for (const char* key : {"min", "max"}) {
      if (!w.contains(key)) return Invalid(JsonPointerChild("/workspace", key), "is required");
    }
    if (auto e = ReadVector3(w["min"], "/workspace/min", per_unit, &box.min)) return *e;
    if (auto e = ReadVector3(w["max"], "/workspace/max", per_unit, &box.max)) return *e;
    if (!(box.min.array() < box.max.array()).all())
      return Invalid("/workspace", "min must be below max on every axis");
    s.workspace = box;
  }
  if (body.contains("robot_format") && !body["robot_format"].is_null()) {
    const json& f = body["robot_format"];
    if (!f.is_string()) return TypeError("/robot_format", "string", f);
    Result<VendorFormat> format = ParseVendorFormat(f.get<std::string>());
    if (!format) return Invalid("/robot_format", format.error().message);
    s.robot_format = *format;
  }
  if (auto e = ReadNumber(body, "", "verification_alpha", 0, 0.5, false, &s.verification_alpha))
    return *e;
  return s;
}

json GuidanceJson(const GuidanceSettings& s, LengthUnit unit) {
  const double per_unit = MetresPer(unit);
  json view = {{"max_off_axis_deg", s.view.max_off_axis_deg},
               {"max_tilt_deg", s.view.max_tilt_deg},
               {"distance", nullptr},
               {"max_roll_deg", s.view.max_roll_deg ? json(*s.view.max_roll_deg) : json()}};
  if (s.view.min_distance_m && s.view.max_distance_m) {
    view["distance"] = {*s.view.min_distance_m / per_unit, *s.view.max_distance_m / per_unit};
  }
  json out = {{"target", nullptr},
              {"view", view},
              {"workspace", nullptr},
              {"robot_format", s.robot_format ? json(VendorFormatName(*s.robot_format)) : json()},
              {"verification_alpha", s.verification_alpha}};
  if (s.target) {
    out["target"] = {{"rotation_deg", s.target->rotation_deg},
                     {"translation", s.target->translation_m / per_unit}};
  }
  if (s.workspace) {
    const Eigen::Vector3d lo = s.workspace->min / per_unit, hi = s.workspace->max / per_unit;
    out["workspace"] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
  }
  return out;
}

GuidanceSettings GuidanceFromOptions(const std::string& options_json, LengthUnit unit) {
  const json options = json::parse(options_json, nullptr, false);
  if (!options.is_object() || !options.contains("guidance")) return {};
  Result<GuidanceSettings> parsed = ParseGuidance(options["guidance"], unit);
  return parsed ? *parsed : GuidanceSettings{};
}

std::string OptionsWithGuidance(const std::string& options_json, const GuidanceSettings& settings,
                                LengthUnit unit) {
  json options = json::parse(options_json, nullptr, false);
  if (!options.is_object()) options = json::object();
  options["guidance"] = GuidanceJson(settings, unit);
  return options.dump();
}

}  // namespace handeye::server
