#include "api/noise_json.h"

#include <cmath>

#include "api/pose_json.h"

namespace handeye {

namespace {

using nlohmann::json;

struct Field {
  const char* side;  // "camera" | "robot"
  const char* key;
  NoiseComponent component;
};

constexpr Field kFields[] = {
    {"camera", "rotation_deg", NoiseComponent::kCameraRotation},
    {"camera", "translation", NoiseComponent::kCameraTranslation},
    {"camera", "translation_depth", NoiseComponent::kCameraDepth},
    {"robot", "rotation_deg", NoiseComponent::kRobotRotation},
    {"robot", "translation", NoiseComponent::kRobotTranslation},
};

std::size_t At(NoiseComponent c) { return static_cast<std::size_t>(c); }

// The component's σ in the document's units: degrees or `unit`.
double ToDocument(double sigma, NoiseComponent c, LengthUnit unit) {
  return IsRotation(c) ? RadToDeg(sigma) : sigma / MetresPer(unit);
}
double FromDocument(double value, NoiseComponent c, LengthUnit unit) {
  return IsRotation(c) ? DegToRad(value) : value * MetresPer(unit);
}

json SidesJson(const NoiseModel& model, LengthUnit unit) {
  json out = {{"camera", json::object()}, {"robot", json::object()}};
  for (const Field& f : kFields) {
    out[f.side][f.key] = ToDocument(NoiseSigma(model, f.component), f.component, unit);
  }
  out["camera"]["unit"] = LengthUnitName(unit);
  out["robot"]["unit"] = LengthUnitName(unit);
  return out;
}

json ComponentList(const NoiseFlags& flags) {
  json list = json::array();
  for (const Field& f : kFields) {
    if (flags[At(f.component)]) list.push_back(NoiseComponentName(f.component));
  }
  return list;
}

}  // namespace

Result<NoiseSpec> ParseNoiseJson(const json& j, const std::string& path, LengthUnit unit) {
  NoiseSpec spec;
  if (j.is_string()) {
    if (j.get<std::string>() == "auto") return spec;
    return Error::InvalidInput(path, "must be \"auto\" or an object {camera, robot}");
  }
  if (!j.is_object()) return TypeError(path, "\"auto\" or object", j);
  for (const auto& [side, fields] : j.items()) {
    const std::string side_path = JsonPointerChild(path, side);
    if (side != "camera" && side != "robot") {
      return Error::InvalidInput(side_path,
                                 "unknown field '" + side + "' (expected camera, robot)");
    }
    if (!fields.is_object()) return TypeError(side_path, "object", fields);
    for (const auto& [key, value] : fields.items()) {
      const Field* field = nullptr;
      for (const Field& f : kFields) {
        if (side == f.side && key == f.key) field = &f;
      }
      const std::string field_path = JsonPointerChild(side_path, key);
      if (field == nullptr) {
        return Error::InvalidInput(
            field_path, "unknown field '" + key +
                            (side == "camera" ? "' (expected rotation_deg, translation, "
                                                "translation_depth)"
                                              : "' (expected rotation_deg, translation)"));
      }
      if (!value.is_number() || !std::isfinite(value.get<double>()) || !(value.get<double>() > 0)) {
        return Error::InvalidInput(field_path,
                                   IsRotation(field->component)
                                       ? "must be a positive number of degrees"
                                       : "must be a positive length in " + LengthUnitName(unit));
      }
      SetNoiseSigma(spec.values, field->component,
                    FromDocument(value.get<double>(), field->component, unit));
      spec.fixed[At(field->component)] = true;
    }
  }
  return spec;
}

json NoiseSpecToJson(const NoiseSpec& spec, LengthUnit unit) {
  json out = json::object();
  for (const Field& f : kFields) {
    if (!spec.fixed[At(f.component)]) continue;
    out[f.side][f.key] = ToDocument(NoiseSigma(spec.values, f.component), f.component, unit);
  }
  return out.empty() ? json("auto") : out;
}

void ApplyNoiseSpec(const NoiseSpec& spec, RefineOptions& options) {
  for (const Field& f : kFields) {
    if (!spec.fixed[At(f.component)]) continue;
    SetNoiseSigma(options.noise, f.component, NoiseSigma(spec.values, f.component));
    options.noise_fixed[At(f.component)] = true;
  }
}

json NoiseModelJson(const Calibration& c, LengthUnit unit) {
  if (!c.refinement) return nullptr;
  const NoiseFit& n = c.refinement->noise;
  json out = SidesJson(n.model, unit);
  out["estimated"] = n.estimated;
  out["estimated_components"] = ComponentList(n.estimated_components);
  out["fixed_components"] = ComponentList(n.fixed_components);
  json notes = json::array();
  if (n.robot_translation_held) {
    notes.push_back(
        "robot.translation is not separable from camera translation noise: the data determine "
        "camera.translation² + robot.translation² and camera.translation_depth² + "
        "robot.translation²; robot.translation is held at min(its default, √(½ · the smaller "
        "sum))");
  }
  if (n.rotation_tied) {
    notes.push_back(
        "robot.rotation_deg and camera.rotation_deg estimated together in the default ratio (the "
        "data do not tell them apart)");
  }
  if (n.depth_tied) {
    notes.push_back(
        "camera.translation_depth estimated together with camera.translation in the default ratio "
        "(the data do not tell them apart)");
  }
  if (!n.estimated) {
    notes.push_back(n.fixed_components == NoiseFlags{true, true, true, true, true}
                        ? "the model is the one given, tested against the residuals"
                        : "too few stops (or estimation off): the default model, scaled by the "
                          "residuals");
  }
  if (n.scaled) notes.push_back("the uncertainty is scaled by the a-posteriori variance factor");
  out["notes"] = std::move(notes);
  out["variance_factor"] = n.variance_factor;
  out["uncertainty_scaled"] = n.scaled;
  out["serial_correlation"] = n.serial_correlation;
  return out;
}

}  // namespace handeye
