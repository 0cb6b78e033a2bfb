#include "api/calibration_export.h"

#include <cstdio>
#include <sstream>

#include "api/dataset_json.h"
#include "api/frames.h"
#include "api/units.h"
#include "solver/geometry.h"
#include "solver/pose_forms.h"

namespace handeye {

namespace {

using nlohmann::json;

// 17 significant digits: any double reads back exactly.
std::string Num(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

// A few digits, for a person.
std::string Short(double v, const char* format = "%.4g") {
  char text[40];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

// What every writer needs from the document, X and Y with translations in metres.
struct Exported {
  Configuration configuration = Configuration::kEyeInHand;
  LengthUnit unit = LengthUnit::kMetre;
  Pose X = Pose::Identity();
  Pose Y = Pose::Identity();
  Frames frames;
  const json* document = nullptr;
};

Result<Pose> MatrixOf(const json& document, const char* key) {
  const json* m = document.contains(key) ? &document[key] : nullptr;
  if (m == nullptr || !m->is_object() || !m->contains("matrix") || !(*m)["matrix"].is_array() ||
      (*m)["matrix"].size() != 4) {
    return Error::InvalidInput(std::string("/") + key, "the document has no 4x4 matrix here");
  }
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    const json& row = (*m)["matrix"][static_cast<std::size_t>(r)];
    if (!row.is_array() || row.size() != 4) {
      return Error::InvalidInput(std::string("/") + key + "/matrix", "expected 4 rows of 4");
    }
    for (int c = 0; c < 4; ++c) {
      if (!row[static_cast<std::size_t>(c)].is_number()) {
        return Error::InvalidInput(std::string("/") + key + "/matrix", "expected numbers");
      }
      T.matrix()(r, c) = row[static_cast<std::size_t>(c)].get<double>();
    }
  }
  return T;
}

Result<Exported> Read(const json& document) {
  Exported e;
  e.document = &document;
  if (!document.is_object()) return Error::InvalidInput("", "not a calibration document");
  if (auto c = ParseConfiguration(document.value("configuration", ""))) e.configuration = *c;
  const json& X = document.contains("X") ? document["X"] : json();
  if (X.is_object()) {
    if (auto u = ParseLengthUnit(X.value("length_unit", "m"))) e.unit = *u;
  }
  auto x = MatrixOf(document, "X");
  if (!x) return x.error();
  auto y = MatrixOf(document, "Y");
  if (!y) return y.error();
  const double metres = MetresPer(e.unit);
  e.X = MakePose(x->linear(), x->translation() * metres);
  e.Y = MakePose(y->linear(), y->translation() * metres);
  e.frames = FramesOfDocument(document);
  return e;
}

double Figure(const json& document, const char* group, const char* key = "rms") {
  const json& residuals = document.contains("residuals") ? document["residuals"] : json();
  if (!residuals.is_object() || !residuals.contains(group) || !residuals[group].is_object())
    return 0.0;
  const json& g = residuals[group];
  return g.contains(key) && g[key].is_number() ? g[key].get<double>() : 0.0;
}

// An OpenCV FileStorage matrix node of `rows` x `cols` doubles, row by row.
void OpenCvMatrix(std::ostream& out, const char* name, const Eigen::MatrixXd& M) {
  out << name << ": !!opencv-matrix\n   rows: " << M.rows() << "\n   cols: " << M.cols()
      << "\n   dt: d\n   data: [ ";
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      out << Num(M(r, c)) << (r + 1 == M.rows() && c + 1 == M.cols() ? " ]\n" : ", ");
    }
  }
}

Eigen::Matrix4d InUnit(const Pose& T, LengthUnit unit) {
  Eigen::Matrix4d M = T.matrix();
  M.topRightCorner<3, 1>() /= MetresPer(unit);
  return M;
}

std::string OpenCv(const Exported& e) {
  std::ostringstream out;
  out << "%YAML:1.0\n---\n";
  OpenCvMatrix(out, "X", InUnit(e.X, e.unit));
  OpenCvMatrix(out, "Y", InUnit(e.Y, e.unit));
  OpenCvMatrix(out, "R_X", e.X.linear());
  OpenCvMatrix(out, "t_X", e.X.translation() / MetresPer(e.unit));
  out << "configuration: \"" << ConfigurationName(e.configuration) << "\"\n"
      << "length_unit: \"" << LengthUnitName(e.unit) << "\"\n"
      << "parent_frame: \"" << ParentFrameOfX(e.frames, e.configuration) << "\"\n"
      << "child_frame: \"" << e.frames.camera << "\"\n"
      << "rotation_rms_deg: " << Num(Figure(*e.document, "rotation_deg")) << "\n"
      << "translation_rms: " << Num(Figure(*e.document, "translation")) << "\n";
  return out.str();
}

std::string Ros(const Exported& e) {
  const std::string& parent = ParentFrameOfX(e.frames, e.configuration);
  const Eigen::Vector3d t = e.X.translation();
  const QuatWxyz q = QuatFromRotation(e.X.linear());
  std::ostringstream out;
  out << "# X = T_" << parent << "_" << e.frames.camera << " ("
      << ConfigurationName(e.configuration) << "), translation in metres, rotation a unit "
      << "quaternion; published as a static transform by:\n"
      << "# ros2 run tf2_ros static_transform_publisher --x " << Num(t.x()) << " --y " << Num(t.y())
      << " --z " << Num(t.z()) << " --qx " << Num(q(1)) << " --qy " << Num(q(2)) << " --qz "
      << Num(q(3)) << " --qw " << Num(q(0)) << " --frame-id " << parent << " --child-frame-id "
      << e.frames.camera << "\n"
      << "parent_frame: " << parent << "\n"
      << "child_frame: " << e.frames.camera << "\n"
      << "translation:\n  x: " << Num(t.x()) << "\n  y: " << Num(t.y()) << "\n  z: " << Num(t.z())
      << "\nrotation:\n  x: " << Num(q(1)) << "\n  y: " << Num(q(2)) << "\n  z: " << Num(q(3))
      << "\n  w: " << Num(q(0)) << "\n";
  return out.str();
}

std::string Urdf(const Exported& e) {
  const std::string& parent = ParentFrameOfX(e.frames, e.configuration);
  const Eigen::Vector3d t = e.X.translation();
  // Intrinsic ZYX = Rz(yaw) Ry(pitch) Rx(roll) = URDF's fixed-axis roll, pitch, yaw.
  const Eigen::Vector3d ypr = EulerFromRotation(*ParseEulerSequence("ZYX"), e.X.linear());
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n"
      << "<!-- handeye: X = T_" << parent << "_" << e.frames.camera << " ("
      << ConfigurationName(e.configuration) << "); xyz in metres, rpy in radians -->\n"
      << "<robot name=\"handeye_calibration\">\n"
      << "  <link name=\"" << parent << "\"/>\n"
      << "  <link name=\"" << e.frames.camera << "\"/>\n"
      << "  <joint name=\"" << parent << "_to_" << e.frames.camera << "\" type=\"fixed\">\n"
      << "    <parent link=\"" << parent << "\"/>\n"
      << "    <child link=\"" << e.frames.camera << "\"/>\n"
      << "    <origin xyz=\"" << Num(t.x()) << " " << Num(t.y()) << " " << Num(t.z()) << "\" rpy=\""
      << Num(ypr(2)) << " " << Num(ypr(1)) << " " << Num(ypr(0)) << "\"/>\n"
      << "  </joint>\n"
      << "</robot>\n";
  return out.str();
}

std::string SummaryText(const Exported& e) {
  const json& d = *e.document;
  const double mm_per_unit = MetresPer(e.unit) * 1e3;
  const std::string& parent = ParentFrameOfX(e.frames, e.configuration);
  std::ostringstream out;
  out << "handeye calibration, " << ConfigurationName(e.configuration) << ", method "
      << d.value("method", "?") << (d.value("refined", false) ? " (refined)" : "") << ": "
      << d.value("pose_count", 0) << " stops, " << d.value("motions_used", 0) << " of "
      << d.value("motion_count", 0) << " motions used\n";
  out << "X = T_" << parent << "_" << e.frames.camera << " (translations in mm):\n";
  for (int r = 0; r < 4; ++r) {
    out << "  [";
    for (int c = 0; c < 4; ++c) {
      const double v = c == 3 && r < 3 ? e.X(r, c) * 1e3 : e.X(r, c);
      out << (c ? " " : "") << Short(v, c == 3 ? "%10.3f" : "%9.6f");
    }
    out << " ]\n";
  }
  const QuatWxyz q = QuatFromRotation(e.X.linear());
  const Eigen::Vector3d t_mm = e.X.translation() * 1e3;
  out << "  quaternion (w, x, y, z): " << Short(q(0), "%.6f") << ", " << Short(q(1), "%.6f") << ", "
      << Short(q(2), "%.6f") << ", " << Short(q(3), "%.6f") << "\n"
      << "  translation: " << Short(t_mm.x(), "%.3f") << ", " << Short(t_mm.y(), "%.3f") << ", "
      << Short(t_mm.z(), "%.3f") << " mm\n";
  out << "Residual RMS per motion: " << Short(Figure(d, "rotation_deg"), "%.3f") << "°, "
      << Short(Figure(d, "translation") * mm_per_unit, "%.3f")
      << " mm; per stop: " << Short(Figure(d, "pose_rotation_deg"), "%.3f") << "°, "
      << Short(Figure(d, "pose_translation") * mm_per_unit, "%.3f") << " mm\n";
  // The flagged stops' translations are in the document's unit.
  std::string flagged;
  int count = 0;
  if (d.contains("residuals") && d["residuals"].contains("per_pose")) {
    for (const json& pose : d["residuals"]["per_pose"]) {
      if (!pose.value("outlier", false)) continue;
      ++count;
      flagged += "\n  stop " + std::to_string(pose.value("index", -1));
      if (pose.contains("id") && pose["id"].is_string()) {
        flagged += " (" + pose["id"].get<std::string>() + ")";
      }
      flagged += ": " + Short(pose.value("rotation_deg", 0.0), "%.3f") + "°, " +
                 Short(pose.value("translation", 0.0) * mm_per_unit, "%.3f") + " mm";
    }
  }
  out << "Flagged stops:" << (count == 0 ? " none" : flagged) << "\n";
  out << "Warnings:";
  const json warnings =
      d.contains("diagnostics") ? d["diagnostics"].value("warnings", json::array()) : json::array();
  if (warnings.empty()) out << " none";
  for (const json& w : warnings) out << "\n  " << (w.is_string() ? w.get<std::string>() : w.dump());
  out << "\nUncertainty (1 sigma): ";
  const json& u = d.contains("uncertainty") ? d["uncertainty"] : json();
  if (u.is_object() && u.contains("rotation_deg") && u.contains("translation")) {
    out << Short(u["rotation_deg"].value("total", 0.0), "%.3f") << "°, "
        << Short(u["translation"].value("total", 0.0) * mm_per_unit, "%.3f") << " mm\n";
  } else {
    out << "not available (no refinement)\n";
  }
  return out.str();
}

}  // namespace

Result<ExportFormat> ParseExportFormat(std::string_view name) {
  if (name == "json") return ExportFormat::kJson;
  if (name == "summary") return ExportFormat::kSummary;
  if (name == "opencv") return ExportFormat::kOpenCv;
  if (name == "ros") return ExportFormat::kRos;
  if (name == "urdf") return ExportFormat::kUrdf;
  return Error::InvalidInput("", "unknown format '" + std::string(name) +
                                     "' (expected json, summary, opencv, ros or urdf)");
}

const char* ExportContentType(ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson:
      return "application/json";
    case ExportFormat::kSummary:
      return "text/plain; charset=utf-8";
    case ExportFormat::kOpenCv:
    case ExportFormat::kRos:
      return "application/yaml";
    case ExportFormat::kUrdf:
      return "application/xml";
  }
  return "application/octet-stream";
}

Result<std::string> ExportCalibration(const json& document, ExportFormat format) {
  Result<Exported> e = Read(document);
  if (!e) return e.error();
  switch (format) {
    case ExportFormat::kSummary:
      return SummaryText(*e);
    case ExportFormat::kOpenCv:
      return OpenCv(*e);
    case ExportFormat::kRos:
      return Ros(*e);
    case ExportFormat::kUrdf:
      return Urdf(*e);
    case ExportFormat::kJson:
      break;
  }
  return document.dump(2);
}

}  // namespace handeye
