#include "api/calibration_json.h"

#include <cmath>

#include "api/dataset_json.h"
#include "api/pose_json.h"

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
  json per_motion = json::array();
  for (const MotionResidual& r : c.residuals.per_motion) {
    per_motion.push_back({{"i", r.i},
                          {"j", r.j},
                          {"rotation_deg", r.rotation_deg},
                          {"translation", r.translation_m * per_metre}});
  }
  j["per_motion"] = std::move(per_motion);
  return j;
}

// Standard deviations of X (refine.h's error coordinates) in degrees and the session's unit.
json UncertaintyJson(const Calibration& c, LengthUnit unit) {
  if (!c.refinement || !c.refinement->uncertainty) return nullptr;
  const PoseUncertainty& u = *c.refinement->uncertainty;
  const Eigen::Vector3d r = u.rotation_std_rad(), t = u.translation_std_m() / MetresPer(unit);
  return {{"rotation_deg",
           {{"x", RadToDeg(r.x())},
            {"y", RadToDeg(r.y())},
            {"z", RadToDeg(r.z())},
            {"total", RadToDeg(u.rotation_total_rad())}}},
          {"translation",
           {{"x", t.x()},
            {"y", t.y()},
            {"z", t.z()},
            {"total", u.translation_total_m() / MetresPer(unit)},
            {"unit", LengthUnitName(unit)}}}};
}

json DiagnosticsJson(const Diagnostics& d) {
  return {{"conditioning", d.conditioning},
          {"max_axis_angle_deg", d.max_axis_angle_deg},
          {"translation_rank_sv", d.translation_rank_sv},
          {"usable_motion_count", d.usable_motion_count},
          {"warnings", d.warnings}};
}

}  // namespace

Result<Method> ParseMethod(std::string_view name) {
  for (Method m : {Method::kIdq, Method::kCdq, Method::kTsaiLenz, Method::kParkMartin}) {
    if (name == MethodName(m)) return m;
  }
  return Error::InvalidInput(
      "", "unknown method '" + std::string(name) + "' (expected idq, cdq, tsai or park)");
}

Result<TranslationNorm> ParseTranslationNorm(std::string_view name) {
  if (name == "linf") return TranslationNorm::kLinf;
  if (name == "l2") return TranslationNorm::kL2;
  return Error::InvalidInput(
      "", "unknown translation norm '" + std::string(name) + "' (expected linf or l2)");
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
          {"diagnostics", DiagnosticsJson(c.diagnostics)},
          {"estimates", std::move(estimates)},
          {"uncertainty", UncertaintyJson(c, unit)},
          {"duration_ms", c.duration_ms}};
}

}  // namespace handeye
