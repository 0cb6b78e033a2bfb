// How the calibration routes answer: `?include=motions` adds the per-motion residuals (left out
// by default: a controller reads X, not 14 000 rows), `?format=opencv|ros|urdf|summary` writes the
// document for another tool (api/calibration_export.h) with that format's Content-Type.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "api/calibration_export.h"
#include "server/httplib_include.h"

namespace handeye::server {

struct CalibrationView {
  bool include_motions = false;
  ExportFormat format = ExportFormat::kJson;
};

// The view the query asks for; on an unknown value writes 400 naming the parameter and returns
// nullopt. Without `allow_format`, ?format= is refused (a route that answers only JSON).
std::optional<CalibrationView> ReadCalibrationView(const httplib::Request& req,
                                                   httplib::Response& res, bool allow_format);

// A name of the view for caches: one per include and format.
std::string ViewKey(const CalibrationView& view);

// A stored document (its text as stored) as the view's JSON: without the per-motion residuals
// unless included (they are never built then).
nlohmann::json CalibrationJsonForView(std::string_view stored, const CalibrationView& view);

// 200 with the document in the view's format.
void WriteCalibration(httplib::Response& res, nlohmann::json document, const CalibrationView& view);

}  // namespace handeye::server
