#include "solver/view.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace handeye {

namespace {

Eigen::Matrix3d AxisAngleX(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d AxisAngleZ(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace

ViewGeometry ViewOf(const Pose& T_cam_target) {
  ViewGeometry g;
  const Eigen::Vector3d t = T_cam_target.translation();
  g.distance_m = t.norm();
  g.off_axis_deg =
      g.distance_m > 0 ? RadToDeg(std::acos(std::clamp(t.z() / g.distance_m, -1.0, 1.0))) : 0.0;
  const Eigen::Vector3d target_z = T_cam_target.linear().col(2);
  g.tilt_deg = RadToDeg(std::acos(std::clamp(std::abs(target_z.z()), 0.0, 1.0)));
  const Eigen::Vector3d target_x = T_cam_target.linear().col(0);
  g.roll_deg = RadToDeg(std::atan2(target_x.y(), target_x.x()));
  return g;
}

DistanceRange ResolveDistance(const ViewSettings& view, std::span<const Pose> cameras) {
  std::vector<double> d;
  for (const Pose& C : cameras) d.push_back(C.translation().norm());
  double median = 0.0;
  if (!d.empty()) {
    std::sort(d.begin(), d.end());
    median = d.size() % 2 == 1 ? d[d.size() / 2] : 0.5 * (d[d.size() / 2 - 1] + d[d.size() / 2]);
  }
  return {view.min_distance_m.value_or(0.8 * median), view.max_distance_m.value_or(1.25 * median)};
}

bool InView(const Pose& T_cam_target, const ViewSettings& view, const DistanceRange& distance,
            double reference_roll_deg) {
  const ViewGeometry g = ViewOf(T_cam_target);
  if (g.off_axis_deg > view.max_off_axis_deg || g.tilt_deg > view.max_tilt_deg) return false;
  if (g.distance_m < distance.min_m || g.distance_m > distance.max_m) return false;
  if (view.max_roll_deg) {
    double roll = std::remainder(g.roll_deg - reference_roll_deg, 360.0);
    if (std::abs(roll) > *view.max_roll_deg) return false;
  }
  return true;
}

bool InWorkspace(const Pose& T_base_flange, const Workspace& workspace) {
  const Eigen::Vector3d p = T_base_flange.translation();
  return (p.array() >= workspace.min.array()).all() && (p.array() <= workspace.max.array()).all();
}

int TargetZSign(const Pose& T_cam_target) { return T_cam_target.linear()(2, 2) >= 0 ? 1 : -1; }

namespace {

// A unit vector within `max_angle_rad` of +z, uniform over the spherical cap.
Eigen::Vector3d InCone(double max_angle_rad, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double cos_theta = 1.0 - unit(rng) * (1.0 - std::cos(max_angle_rad));
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  const double phi = 2 * kPi * unit(rng);
  return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}

}  // namespace

Pose SampleView(const ViewSettings& view, const DistanceRange& distance, double reference_roll_deg,
                int z_sign, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double d = distance.min_m + unit(rng) * (distance.max_m - distance.min_m);
  const Eigen::Vector3d ray = InCone(DegToRad(view.max_off_axis_deg), rng);
  // The target's z axis within the tilt cone about ±z; then the roll about the optical axis.
  const Eigen::Vector3d z = InCone(DegToRad(view.max_tilt_deg), rng);
  const Eigen::Matrix3d tilt =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), z).toRotationMatrix();
  const double half = view.max_roll_deg ? *view.max_roll_deg : 180.0;
  const double roll = DegToRad(reference_roll_deg + (2 * unit(rng) - 1) * half);
  const Eigen::Matrix3d flip =
      z_sign >= 0 ? Eigen::Matrix3d::Identity() : Eigen::Matrix3d(AxisAngleX(kPi));
  const Eigen::Matrix3d R = AxisAngleZ(roll) * tilt * flip;
  return MakePose(R, d * ray);
}

}  // namespace handeye
