#include "solver/degeneracy.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>

#include "solver/geometry.h"
#include "solver/idq.h"
#include "solver/motion_quaternions.h"

namespace handeye {

namespace {

std::string Format(const char* format, double value) {
  char buffer[320];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// Angle between two rotation axes taken as lines (sign-free), degrees in [0, 90], from |u·v|.
double AxisAngleDeg(double abs_dot) { return RadToDeg(std::acos(std::min(1.0, abs_dot))); }

// Widest angle between two axes (the smallest |u·v|): exact for up to 1000 motions; beyond, a
// two-sweep farthest-point search (within a factor of two of the widest, O(n)), which is all a
// readiness check needs.
double MaxAxisAngleDeg(const std::vector<Eigen::Vector3d>& axes) {
  double smallest_dot = 1.0;
  if (axes.size() <= 1000) {
    for (std::size_t i = 0; i < axes.size(); ++i)
      for (std::size_t j = i + 1; j < axes.size(); ++j)
        smallest_dot = std::min(smallest_dot, std::abs(axes[i].dot(axes[j])));
    return AxisAngleDeg(smallest_dot);
  }
  std::size_t from = 0;
  for (int sweep = 0; sweep < 2; ++sweep) {
    std::size_t farthest = from;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const double abs_dot = std::abs(axes[from].dot(axes[k]));
      if (abs_dot < smallest_dot) smallest_dot = abs_dot, farthest = k;
    }
    from = farthest;
  }
  return AxisAngleDeg(smallest_dot);
}

double Conditioning(std::span<const Motion> usable) {
  const Eigen::Vector4d sigma = IdqRealPart(NormalisedMotionDualQuats(usable)).singular_values;
  return sigma(0) > 0.0 ? sigma(2) / sigma(0) : 0.0;  // σ3/σ1
}

double TranslationRankSingularValue(std::span<const Motion> usable) {
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  for (const Motion& m : usable) {
    const Eigen::Matrix3d C = m.A.linear() - Eigen::Matrix3d::Identity();
    normal += C.transpose() * C;
  }
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(normal, Eigen::EigenvaluesOnly).eigenvalues();
  return std::sqrt(std::max(0.0, eigenvalues(0)));
}

// Motions whose robot and camera rotation angles disagree by more than this are inconsistent
// (a rotation angle is invariant under conjugation by X).
constexpr double kAngleMismatchWarnDeg = 2.0;

}  // namespace

std::vector<Motion> UsableMotions(std::span<const Motion> motions,
                                  const UsabilityThresholds& thresholds) {
  std::vector<Motion> usable;
  const double min_angle = DegToRad(thresholds.min_rotation_deg);
  for (const Motion& m : motions) {
    if (RotationAngle(m.A.linear()) >= min_angle && RotationAngle(m.B.linear()) >= min_angle) {
      usable.push_back(m);
    }
  }
  return usable;
}

Diagnostics Diagnose(std::span<const Motion> usable, int motion_count, int pose_count,
                     const UsabilityThresholds& thresholds) {
  Diagnostics d;
  d.motion_count = motion_count;
  d.usable_motion_count = static_cast<int>(usable.size());

  std::vector<Eigen::Vector3d> axes;
  int mismatched = 0;
  for (const Motion& m : usable) {
    axes.push_back(RotationVectorFromRotation(m.A.linear()).normalized());
    const double mismatch =
        RadToDeg(std::abs(RotationAngle(m.A.linear()) - RotationAngle(m.B.linear())));
    if (mismatch > kAngleMismatchWarnDeg) ++mismatched;
  }
  d.max_axis_angle_deg = MaxAxisAngleDeg(axes);
  if (!usable.empty()) {
    d.conditioning = Conditioning(usable);
    d.translation_rank_sv = TranslationRankSingularValue(usable);
  }

  if (pose_count < 3) {
    d.reason = "need at least 3 stops to form two motions (have " + std::to_string(pose_count) +
               "): add more robot stops";
  } else if (usable.empty()) {
    d.reason = Format(
        "no motion rotates by %.3g° or more: the robot only translated or barely "
        "turned; rotate the tool between stops",
        thresholds.min_rotation_deg);
  } else if (usable.size() < 2 || d.max_axis_angle_deg < thresholds.min_axis_angle_deg) {
    d.reason = Format(
        "all rotations are about one axis (axes within %.3g°): rotate the tool "
        "about a second axis",
        d.max_axis_angle_deg);
  } else {
    d.ready = true;
  }

  if (motion_count > d.usable_motion_count) {
    d.warnings.push_back(std::to_string(motion_count - d.usable_motion_count) + " of " +
                         std::to_string(motion_count) + " motions rotate less than " +
                         Format("%.3g°", thresholds.min_rotation_deg) + " and were left out");
  }
  if (d.ready && d.conditioning < 0.05) {
    d.warnings.push_back(
        Format("rotation axes are nearly parallel (conditioning %.3g): rotate "
               "about more different axes for a stable X",
               d.conditioning));
  }
  if (mismatched > 0) {
    d.warnings.push_back(
        std::to_string(mismatched) + " motions rotate by a different angle on the " +
        "robot and camera sides (more than " + Format("%.3g°", kAngleMismatchWarnDeg) +
        "): check for bad stops or unsynchronised poses");
  }
  return d;
}

Diagnostics DiagnosePairs(std::span<const PosePair> pairs, std::span<const Motion> usable,
                          int motion_count, Configuration configuration,
                          const UsabilityThresholds& thresholds) {
  Diagnostics d = Diagnose(usable, motion_count, static_cast<int>(pairs.size()), thresholds);
  const bool one_axis = pairs.size() >= 3 && usable.size() >= 2 &&
                        d.max_axis_angle_deg < thresholds.min_axis_angle_deg;
  if (!one_axis) return d;
  d.one_axis_geometry =
      AnalyseOneAxis(usable, pairs, configuration, DegToRad(thresholds.min_rotation_deg));
  const double first = d.one_axis_geometry.plane_spread_m[0];
  const double second = d.one_axis_geometry.plane_spread_m[1];
  const std::string axes =
      Format("all rotations are about one axis (axes within %.3g°", d.max_axis_angle_deg);
  if (first < thresholds.min_plane_spread_m) {
    d.reason =
        axes +
        Format(
            ") and the robot barely moved orthogonal to it (%.3g mm): move the robot in two "
            "horizontal "
            "directions between stops (a four-axis robot), or rotate the tool about a second axis",
            first * 1e3);
  } else if (second < thresholds.min_plane_spread_m ||
             second < thresholds.min_plane_spread_ratio * first) {
    d.reason =
        axes +
        Format(") and the robot moved in only one direction orthogonal to it (spread %.3g mm",
               first * 1e3) +
        Format(
            " x %.3g mm): move the robot in a second horizontal direction (a four-axis "
            "robot), or rotate the tool about a second axis",
            second * 1e3);
  } else {
    d.ready = true;
    d.one_axis = true;
    d.reason.clear();
    d.warnings.push_back(
        axes + "): four-axis mode, X is determined except its translation along that axis");
  }
  return d;
}

}  // namespace handeye
