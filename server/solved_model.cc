#include "server/solved_model.h"

#include <nlohmann/json.hpp>
#include <set>

#include "api/units.h"

namespace handeye::server {

namespace {

using nlohmann::json;

std::optional<Pose> MatrixPose(const json& pose, double metres_per) {
  if (!pose.is_object() || !pose.contains("matrix")) return std::nullopt;
  const json& m = pose["matrix"];
  if (!m.is_array() || m.size() != 4) return std::nullopt;
  Pose T = Pose::Identity();
  for (std::size_t r = 0; r < 3; ++r) {
    if (!m[r].is_array() || m[r].size() != 4) return std::nullopt;
    for (std::size_t c = 0; c < 4; ++c) {
      if (!m[r][c].is_number()) return std::nullopt;
      T.matrix()(static_cast<int>(r), static_cast<int>(c)) =
          m[r][c].get<double>() * (c == 3 ? metres_per : 1.0);
    }
  }
  return T;
}

}  // namespace

Units SessionUnits(const storage::Session& session) {
  Units units;
  if (auto length = ParseLengthUnit(session.spec.length_unit)) units.length = *length;
  if (auto angle = ParseAngleUnit(session.spec.angle_unit)) units.angle = *angle;
  return units;
}

double SessionMetresPer(const storage::Session& session) {
  return MetresPer(SessionUnits(session).length);
}

storage::StoreResult<std::optional<SolvedModel>> LoadSolvedModel(storage::Store& store,
                                                                 const storage::Session& session) {
  auto latest = store.LatestSolve(session.id);
  if (!latest) return latest.status();
  if (!*latest) return std::optional<SolvedModel>();
  const json doc = json::parse((*latest)->calibration_json, nullptr, false);
  if (!doc.is_object()) return std::optional<SolvedModel>();
  const double metres_per = SessionMetresPer(session);
  const std::optional<Pose> X = MatrixPose(doc.value("X", json()), metres_per);
  const std::optional<Pose> Y = MatrixPose(doc.value("Y", json()), metres_per);
  if (!X || !Y) return std::optional<SolvedModel>();

  SolvedModel model;
  model.solve_number = (*latest)->number;
  model.X = *X;
  model.Y = *Y;
  // The stops of that solve: its per-pose list, outliers left out (later pairs are not in it).
  std::set<std::int64_t> used;
  const json residuals = doc.value("residuals", json::object());
  for (const json& p : residuals.value("per_pose", json::array())) {
    if (p.is_object() && p.value("index", json()).is_number_integer() &&
        !p.value("outlier", false)) {
      used.insert(p["index"].get<std::int64_t>());
    }
  }
  auto pairs = store.GetPairs(session.id);
  if (!pairs) return pairs.status();
  for (const storage::PairRecord& r : *pairs) {
    if (used.count(r.index) != 0) {
      model.pairs.push_back({r.T_base_flange, r.T_cam_target, static_cast<int>(r.index)});
    }
  }
  model.information =
      StopsInformation(model.pairs, session.spec.configuration, model.X, model.Y, model.noise);
  model.covariance = CovarianceOf(model.information.matrix, model.information.noise_scale2);
  const json u = doc.value("uncertainty", json());
  if (u.is_object()) {
    const json r = u.value("rotation_deg", json::object()),
               t = u.value("translation", json::object());
    if (r.value("total", json()).is_number())
      model.reported_rotation_rad = DegToRad(r["total"].get<double>());
    if (t.value("total", json()).is_number())
      model.reported_translation_m = t["total"].get<double>() * metres_per;
  }
  return std::optional<SolvedModel>(std::move(model));
}

}  // namespace handeye::server
