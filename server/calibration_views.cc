#include "server/calibration_views.h"

#include "api/calibration_json.h"
#include "server/http_util.h"

namespace handeye::server {

using nlohmann::json;

std::optional<CalibrationView> ReadCalibrationView(const httplib::Request& req,
                                                   httplib::Response& res, bool allow_format) {
  CalibrationView view;
  if (req.has_param("include")) {
    const std::string include = req.get_param_value("include");
    if (include != "motions") {
      WriteProblem(res, Problem::kBadRequest, "include must be 'motions', got '" + include + "'",
                   json::array({{{"path", "?include"}, {"message", "must be motions"}}}));
      return std::nullopt;
    }
    view.include_motions = true;
  }
  if (req.has_param("format")) {
    const std::string name = req.get_param_value("format");
    Result<ExportFormat> format = ParseExportFormat(name);
    if (!format || (!allow_format && *format != ExportFormat::kJson)) {
      const std::string expected =
          allow_format ? "json, summary, opencv, ros or urdf" : "json (this route answers JSON)";
      WriteProblem(res, Problem::kBadRequest, "format must be " + expected + ", got '" + name + "'",
                   json::array({{{"path", "?format"}, {"message", "must be " + expected}}}));
      return std::nullopt;
    }
    view.format = *format;
  }
  return view;
}

std::string ViewKey(const CalibrationView& view) {
  return (view.include_motions ? "motions/" : "") + std::to_string(static_cast<int>(view.format));
}

json CalibrationJsonForView(std::string_view stored, const CalibrationView& view) {
  if (view.include_motions) return json::parse(stored, nullptr, false);
  return LeanCalibrationJson(stored);
}

void WriteCalibration(httplib::Response& res, json document, const CalibrationView& view) {
  if (!view.include_motions) DropMotionResiduals(document);
  if (view.format == ExportFormat::kJson) return WriteJson(res, 200, document);
  Result<std::string> text = ExportCalibration(document, view.format);
  if (!text) {
    return WriteProblem(res, Problem::kExportFailed, text.error().ToString());
  }
  res.status = 200;
  res.set_content(*text, ExportContentType(view.format));
}

}  // namespace handeye::server
