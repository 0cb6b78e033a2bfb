#include "server/solved_model.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "api/units.h"
#include "solver/pose_interpolation.h"

namespace handeye::server {

namespace {

using nlohmann::json;

// The camera time of a stream solve's per-pose row: its id "t=<camera time>".
std::optional<double> RowTime(const json& row) {
  const json id = row.value("id", json());
  if (!id.is_string() || id.get<std::string>().rfind("t=", 0) != 0) return std::nullopt;
  try {
    return std::stod(id.get<std::string>().substr(2));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// A stream solve's pairs (issue 16): each used camera sample, found by its time, with the robot
// pose interpolated at its time + δ, as the solve formed them.
storage::StoreResult<std::vector<PosePair>> StreamPairs(storage::Store& store,
                                                        const storage::Session& session,
                                                        const json& doc,
                                                        const std::vector<json>& rows) {
  auto streams = store.GetSessionStreams(session.id);
  if (!streams) return streams.status();
  std::vector<PosePair> pairs;
  if (streams->robot.size() < 2 || streams->camera.empty()) return pairs;
  const double reference = streams->robot.front().t_s;
  std::vector<double> robot_t;
  std::vector<Pose> robot_poses;
  for (const storage::StreamSampleRecord& r : streams->robot) {
    robot_t.push_back(r.t_s - reference);
    robot_poses.push_back(r.pose);
  }
  const PoseTrajectory trajectory(std::move(robot_t), std::move(robot_poses));
  const double offset_s = doc.value("time_offset", json::object()).value("seconds", 0.0);
  for (const json& row : rows) {
    const std::optional<double> t = RowTime(row);
    if (!t) continue;
    const auto& camera = streams->camera;  // in time order
    auto it =
        std::lower_bound(camera.begin(), camera.end(), *t,
                         [](const storage::StreamSampleRecord& c, double v) { return c.t_s < v; });
    // The id keeps 15 significant digits: 10 µs of an epoch time.
    const auto nearer = [&](auto a, auto b) {
      return std::abs(a->t_s - *t) <= std::abs(b->t_s - *t) ? a : b;
    };
    if (it == camera.end() || (it != camera.begin() && nearer(it - 1, it) != it)) --it;
    if (std::abs(it->t_s - *t) > 1e-4) continue;
    pairs.push_back(
        {trajectory.At(it->t_s + offset_s - reference), it->pose, row["index"].get<int>()});
  }
  return pairs;
}

}  // namespace

std::optional<Pose> StoredPose(const json& pose, double metres_per) {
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

Units SessionUnits(const storage::Session& session) {
  return {session.spec.length_unit, session.spec.angle_unit};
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
  const std::optional<Pose> X = StoredPose(doc.value("X", json()), metres_per);
  const std::optional<Pose> Y = StoredPose(doc.value("Y", json()), metres_per);
  if (!X || !Y) return std::optional<SolvedModel>();

  SolvedModel model;
  model.solve_number = (*latest)->number;
  model.X = *X;
  model.Y = *Y;
  // The stops of that solve: its per-pose list, outliers left out (later pairs are not in it).
  std::set<std::int64_t> used;
  std::vector<json> used_rows;
  const json residuals = doc.value("residuals", json::object());
  for (const json& p : residuals.value("per_pose", json::array())) {
    if (p.is_object() && p.value("index", json()).is_number_integer() &&
        !p.value("outlier", false)) {
      used.insert(p["index"].get<std::int64_t>());
      used_rows.push_back(p);
    }
  }
  if (session.spec.intake == storage::Intake::kStream) {
    auto pairs = StreamPairs(store, session, doc, used_rows);
    if (!pairs) return pairs.status();
    model.pairs = std::move(*pairs);
  } else {
    auto pairs = store.GetPairs(session.id);
    if (!pairs) return pairs.status();
    for (const storage::PairRecord& r : *pairs) {
      if (used.count(r.index) != 0) {
        model.pairs.push_back({r.T_base_flange, r.T_cam_target, static_cast<int>(r.index)});
      }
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
