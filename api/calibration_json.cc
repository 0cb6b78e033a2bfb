#include "api/calibration_json.h"

#include <algorithm>
#include <cmath>

#include "api/dataset_json.h"
#include "api/noise_json.h"
#include "api/pose_json.h"
#include "solver/setting_names.h"

namespace handeye {

namespace {

using nlohmann::json;

json SummaryJson(const Summary& s, double scale) {
  return {{"rms", s.rms * scale}, {"mean", s.mean * scale}, {"max", s.max * scale}};
}

json LengthSummaryJson(const Summary& s, LengthUnit unit) {
  json j = SummaryJson(s, 1.0 / MetresPer(unit));
  j["unit"] = LengthUnitName(unit);
  return j;
}

// NaN (a figure a method does not have) becomes null.
json NumberOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json ResidualsJson(const Calibration& c, LengthUnit unit, const std::vector<std::string>& ids) {
  const double per_metre = 1.0 / MetresPer(unit);
  json j = ResidualSummaryToJson(c.residuals.summary, unit);
  j["linf"] = NumberOrNull(c.estimate.tau);
  json per_pose = json::array();
  for (const PoseResidual& r : c.residuals.per_pose) {
    const auto k = static_cast<std::size_t>(r.index);
    per_pose.push_back({{"index", r.index},
                        {"id", k < ids.size() && !ids[k].empty() ? json(ids[k]) : json(nullptr)},
                        {"rotation_deg", r.rotation_deg},
                        {"translation", r.translation_m * per_metre},
                        {"outlier", r.outlier}});
  }
  j["per_pose"] = std::move(per_pose);
  j["per_motion"] = MotionResidualsToJson(c.residuals.per_motion, unit);
  return j;
}

// Standard deviations of X (refine.h's error coordinates) in degrees and the session's unit.
// Four-axis data without a constraint: X's translation along the axis is not determined, so every
// translation figure that has a component along it is null (unknown, not a large number).
// Beside them, the radius holding the error with probability 0.95 (per axis, 95 % is 1.96 σ).
json UncertaintyJson(const Calibration& c, LengthUnit unit) {
  if (!c.refinement || !c.refinement->uncertainty) return nullptr;
  const PoseUncertainty& u = *c.refinement->uncertainty;
  const Eigen::Vector3d r = u.rotation_std_rad(), t = u.translation_std_m() / MetresPer(unit);
  const Observability& o = c.observability;
  const Eigen::Vector3d k = o.geometry.axis_x;
  // An axis within ~0.6° of orthogonal to k is unaffected by the free translation along k.
  auto component = [&](int i) {
    return !o.complete && std::abs(k(i)) > 0.01 ? json(nullptr) : json(t(i));
  };
  json translation = {
      {"x", component(0)},
      {"y", component(1)},
      {"z", component(2)},
      {"total", o.complete ? json(u.translation_total_m() / MetresPer(unit)) : json(nullptr)},
      {"radius_95",
       o.complete ? json(u.translation_radius95_m() / MetresPer(unit)) : json(nullptr)},
      {"unit", LengthUnitName(unit)}};
  if (o.one_axis) {
    const Eigen::Matrix3d block = u.covariance.block<3, 3>(3, 3);
    const double along = std::sqrt(std::max(0.0, k.dot(block * k))) / MetresPer(unit);
    const double across =
        std::sqrt(std::max(0.0, block.trace() - k.dot(block * k))) / MetresPer(unit);
    translation["along_axis"] = o.complete ? json(along) : json(nullptr);
    translation["orthogonal_to_axis"] = across;
  }
  return {{"rotation_deg",
           {{"x", RadToDeg(r.x())},
            {"y", RadToDeg(r.y())},
            {"z", RadToDeg(r.z())},
            {"total", RadToDeg(u.rotation_total_rad())},
            {"radius_95", RadToDeg(u.rotation_radius95_rad())}}},
          {"translation", std::move(translation)}};
}

json VectorJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// What the data determine of X (issue 14); lengths in the document's unit.
json ObservabilityJson(const Calibration& c, LengthUnit unit) {
  const Observability& o = c.observability;
  if (!o.one_axis) return {{"complete", true}};
  json j = {{"complete", o.complete},
            {"axis", VectorJson(o.geometry.axis_x)},
            {"y_axis", VectorJson(o.geometry.axis_y)}};
  if (o.complete) {
    const bool of_y = o.constraint.kind == AxisConstraint::Kind::kYAlongAxis;
    j["constraint"] = {{of_y ? "y_translation_along_axis" : "x_translation_along_axis",
                        o.constraint.value_m / MetresPer(unit)}};
  } else {
    j["unobservable"] = json::array({"X.translation_along_axis"});
    j["reason"] =
        "every robot rotation is about one axis (a four-axis robot): the data determine X except "
        "its translation along that axis, set to 0; give constraints.x_translation_along_axis or "
        "constraints.y_translation_along_axis to complete X";
  }
  return j;
}

// The motions' diagnostics, and whether the refinement began at a warm start (the previous
// solve's estimate): only a start, the document describes the pairs it was solved on.
json DiagnosticsJson(const Calibration& c) {
  const Diagnostics& d = c.diagnostics;
  return {{"conditioning", d.conditioning},
          {"max_axis_angle_deg", d.max_axis_angle_deg},
          {"translation_rank_sv", d.translation_rank_sv},
          {"usable_motion_count", d.usable_motion_count},
          {"warm_start", c.refinement && c.refinement->warm_started},
          {"warnings", d.warnings}};
}

}  // namespace

Result<Method> ParseMethod(std::string_view name) { return kMethodNames.Parse(name); }

Result<TranslationNorm> ParseTranslationNorm(std::string_view name) {
  return kTranslationNormNames.Parse(name);
}

json MotionResidualsToJson(std::span<const MotionResidual> rows, LengthUnit unit) {
  const double per_metre = 1.0 / MetresPer(unit);
  json per_motion = json::array();
  for (const MotionResidual& r : rows) {
    per_motion.push_back({{"i", r.i},
                          {"j", r.j},
                          {"rotation_deg", r.rotation_deg},
                          {"translation", r.translation_m * per_metre}});
  }
  return per_motion;
}

void DropMotionResiduals(json& document) {
  if (document.contains("residuals") && document["residuals"].is_object()) {
    document["residuals"].erase("per_motion");
  }
}

json LeanCalibrationJson(std::string_view document_text) {
  // Discards the value of every "per_motion" key of the residuals (depth 2) while parsing.
  const json::parser_callback_t skip_motions = [](int depth, json::parse_event_t event,
                                                  json& parsed) {
    return !(event == json::parse_event_t::key && depth == 2 && parsed == "per_motion");
  };
  return json::parse(document_text, skip_motions, false);
}

void AddPoseRepairs(json& document, const PoseRepairs& repairs) {
  json& diagnostics = document["diagnostics"];
  diagnostics["repaired_poses"] = PoseRepairsJson(repairs);
  if (repairs.count > 0) diagnostics["warnings"].push_back(PoseRepairWarning(repairs));
}

namespace {

// X or Y of a calibration document: its matrix in its own length unit.
Result<Pose> DocumentPose(const json& document, const std::string& key) {
  const std::string path = "/" + key;
  if (!document.contains(key) || !document[key].is_object()) {
    return Error::InvalidInput(path, "missing: not a calibration document");
  }
  const json& pose = document[key];
  if (!pose.contains("matrix")) return Error::InvalidInput(path + "/matrix", "missing");
  json matrix = {{"matrix", pose["matrix"]}};
  if (pose.contains("length_unit")) matrix["length_unit"] = pose["length_unit"];
  return ParsePose(matrix, Units{}, path);
}

// The σ's of a document's "noise_model" (each side in its own "unit"), std::nullopt when null.
Result<std::optional<NoiseModel>> DocumentNoise(const json& document) {
  const json model = document.value("noise_model", json());
  if (model.is_null()) return std::optional<NoiseModel>();
  if (!model.is_object()) return TypeError("/noise_model", "object or null", model);
  json sides = json::object();
  std::string unit = "m";
  for (const char* side : {"camera", "robot"}) {
    sides[side] = model.value(side, json::object());
    if (sides[side].is_object() && sides[side].contains("unit")) {
      unit = sides[side]["unit"].is_string() ? sides[side]["unit"].get<std::string>() : "";
      sides[side].erase("unit");
    }
  }
  const Result<LengthUnit> length = ParseLengthUnit(unit);
  if (!length) return Error::InvalidInput("/noise_model/camera/unit", length.error().message);
  const Result<NoiseSpec> spec = ParseNoiseJson(sides, "/noise_model", *length);
  if (!spec) return spec.error();
  return std::optional<NoiseModel>(spec->values);
}

}  // namespace

Result<WarmStart> WarmStartFromJson(const json& document) {
  if (!document.is_object()) return TypeError("", "calibration document (object)", document);
  const Result<Pose> X = DocumentPose(document, "X");
  if (!X) return X.error();
  const Result<Pose> Y = DocumentPose(document, "Y");
  if (!Y) return Y.error();
  const Result<std::optional<NoiseModel>> noise = DocumentNoise(document);
  if (!noise) return noise.error();
  return WarmStart{*X, *Y, *noise};
}

json ResidualSummaryToJson(const ResidualSummary& summary, LengthUnit unit) {
  return {{"rotation_deg", SummaryJson(summary.motion_rotation_deg, 1.0)},
          {"translation", LengthSummaryJson(summary.motion_translation_m, unit)},
          {"pose_rotation_deg", SummaryJson(summary.pose_rotation_deg, 1.0)},
          {"pose_translation", LengthSummaryJson(summary.pose_translation_m, unit)}};
}

json CalibrationToJson(const Calibration& c, LengthUnit unit, const std::vector<std::string>& ids) {
  json estimates = json::object();
  for (const auto& [name, stage] : c.estimates) {
    estimates[name] = {{"X", PoseToJson(stage.X, unit)},
                       {"residuals", ResidualSummaryToJson(stage.residuals, unit)}};
  }
  const bool idq = c.options.method == Method::kIdq;
  return {{"method", MethodName(c.options.method)},
          {"translation_norm", idq ? json(NormName(c.options.translation_norm)) : json(nullptr)},
          {"refined", c.refinement.has_value()},
          {"configuration", ConfigurationName(c.options.configuration)},
          {"pairing", PairingName(c.options.pairing)},
          {"pose_count", c.pose_count},
          {"motion_count", c.motion_count},
          {"motions_used", c.motions_used},
          {"X", PoseToJson(c.estimate.X, unit)},
          {"Y", PoseToJson(c.Y, unit)},
          {"residuals", ResidualsJson(c, unit, ids)},
          {"diagnostics", DiagnosticsJson(c)},
          {"estimates", std::move(estimates)},
          {"observability", ObservabilityJson(c, unit)},
          {"uncertainty", UncertaintyJson(c, unit)},
          {"noise_model", NoiseModelJson(c, unit)},
          {"duration_ms", c.duration_ms}};
}

}  // namespace handeye
