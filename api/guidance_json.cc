#include "api/guidance_json.h"

#include "api/pose_json.h"

namespace handeye {

using nlohmann::json;

json MatrixOnlyJson(const Pose& T, LengthUnit unit) {
  const double per = MetresPer(unit);
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    json row = json::array();
    for (int c = 0; c < 4; ++c) row.push_back(c == 3 && r < 3 ? T(r, c) / per : T(r, c));
    rows.push_back(row);
  }
  return {{"matrix", rows}};
}

json UncertaintyTotalsJson(const std::optional<UncertaintyTotals>& totals, LengthUnit unit) {
  if (!totals) return nullptr;
  return {{"rotation_deg", {{"total", RadToDeg(totals->rotation_rad)}}},
          {"translation",
           {{"total", totals->translation_m / MetresPer(unit)}, {"unit", LengthUnitName(unit)}}}};
}

json SuggestionJson(const Suggestion& s, LengthUnit unit,
                    const std::optional<VendorFormat>& robot_format) {
  json robot = MatrixOnlyJson(s.robot, unit);
  if (robot_format) {
    const std::string name = VendorFormatName(*robot_format);
    robot[name] = VendorFormsJson(s.robot)[name];
  }
  return {{"robot", robot},
          {"camera_expected", MatrixOnlyJson(s.camera_expected, unit)},
          {"predicted_uncertainty", UncertaintyTotalsJson(s.predicted, unit)}};
}

}  // namespace handeye
