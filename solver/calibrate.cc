#include "solver/calibrate.h"

#include <chrono>

#include "solver/cdq.h"
#include "solver/four_axis.h"
#include "solver/idq.h"
#include "solver/park_martin.h"
#include "solver/tsai_lenz.h"
#include "solver/units_check.h"

namespace handeye {

Result<HandEyeEstimate> SolveHandEye(std::span<const Motion> motions, Method method,
                                     TranslationNorm translation_norm) {
  switch (method) {
    case Method::kIdq:
      return SolveIdq(motions, translation_norm);
    case Method::kCdq:
      return SolveCdq(motions);
    case Method::kTsaiLenz:
      return SolveTsaiLenz(motions);
    case Method::kParkMartin:
      return SolveParkMartin(motions);
  }
  return Error::InvalidInput("/method", "unknown method");
}

std::vector<Motion> CalibrationMotions(std::span<const PosePair> pairs,
                                       const CalibrationOptions& options) {
  if (options.pairing == Pairing::kAll && pairs.size() > options.all_pairs_max_stops) {
    return FormMotions(
        pairs, options.configuration,
        SelectInformativePairs(pairs, options.configuration, options.thresholds.min_rotation_deg));
  }
  return FormMotions(pairs, options.configuration, options.pairing);
}

namespace {

// Four-axis data: the reduced closed form with the constraint (or 0) along the axis, and what the
// document says about it.
Result<HandEyeEstimate> SolveFourAxis(std::span<const Motion> usable,
                                      std::span<const Motion> motions,
                                      std::span<const PosePair> pairs,
                                      const CalibrationOptions& options, Calibration& calibration) {
  const OneAxisGeometry& geometry = calibration.diagnostics.one_axis_geometry;
  const AxisConstraint& constraint = options.axis_constraint;
  const double x_along_axis =
      constraint.kind == AxisConstraint::Kind::kXAlongAxis ? constraint.value_m : 0.0;
  Result<HandEyeEstimate> estimate = SolveOneAxis(usable, motions, geometry.axis_x, x_along_axis);
  if (!estimate) return estimate;
  calibration.Y = MeanConstantTransform(pairs, estimate->X, options.configuration);
  ApplyAxisConstraint(geometry, constraint, estimate->X, calibration.Y);
  calibration.observability.one_axis = true;
  calibration.observability.geometry = geometry;
  calibration.observability.constraint = constraint;
  calibration.observability.complete = constraint.kind != AxisConstraint::Kind::kNone;
  std::vector<std::string>& warnings = calibration.diagnostics.warnings;
  warnings.push_back(std::string("solved with the four-axis closed form instead of ") +
                     MethodName(options.method));
  if (!calibration.observability.complete) {
    warnings.emplace_back(
        "X's translation along the rotation axis is not determined by four-axis data and was set "
        "to 0: give constraints.x_translation_along_axis (the camera's offset along the axis) or "
        "constraints.y_translation_along_axis (the target's) to complete X");
  }
  return estimate;
}

// The refinement holds the constrained block's translation along the axis (X's without a
// constraint: at 0) and estimates everything else.
FixedAxisTranslation FixedAxisFor(const Observability& observability) {
  const bool of_y = observability.constraint.kind == AxisConstraint::Kind::kYAlongAxis;
  return {of_y, of_y ? observability.geometry.axis_y : observability.geometry.axis_x};
}

}  // namespace

Result<Calibration> Calibrate(std::span<const PosePair> pairs, const CalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Motion> motions = CalibrationMotions(pairs, options);
  const std::vector<Motion> usable = UsableMotions(motions, options.thresholds);

  Calibration calibration;
  calibration.options = options;
  calibration.pose_count = static_cast<int>(pairs.size());
  calibration.motion_count = static_cast<int>(motions.size());
  calibration.motions_used = static_cast<int>(usable.size());
  calibration.diagnostics = DiagnosePairs(pairs, usable, calibration.motion_count,
                                          options.configuration, options.thresholds);
  if (!calibration.diagnostics.ready) return Error::Degenerate(calibration.diagnostics.reason);
  if (const UnitsCheck units = CheckUnits(motions); !units.mistake.empty()) {
    return Error::Inconsistent(units.mistake);
  }
  const bool one_axis = calibration.diagnostics.one_axis;
  if (!one_axis && options.axis_constraint.kind != AxisConstraint::Kind::kNone) {
    calibration.diagnostics.warnings.emplace_back(
        "the constraint along the rotation axis was ignored: the motions rotate about several "
        "axes and determine X completely");
  }

  Result<HandEyeEstimate> estimate =
      one_axis ? SolveFourAxis(usable, motions, pairs, options, calibration)
               : SolveHandEye(usable, options.method, options.translation_norm);
  if (!estimate) return estimate.error();
  calibration.estimate = *estimate;
  if (!one_axis) calibration.Y = MeanConstantTransform(pairs, estimate->X, options.configuration);
  calibration.residuals =
      ComputeResiduals(usable, pairs, estimate->X, calibration.Y, options.configuration);
  calibration.estimates[one_axis ? "four_axis" : MethodName(options.method)] = {
      estimate->X, calibration.residuals.summary};
  if (options.refine) {
    RefineOptions refinement = options.refinement;
    if (one_axis) refinement.fixed_axis_translation = FixedAxisFor(calibration.observability);
    Result<Refinement> refined =
        Refine(pairs, options.configuration, estimate->X, calibration.Y, refinement);
    if (refined) {
      calibration.estimate.X = refined->X;  // τ stays the closed form's (the L∞ of its step 2)
      calibration.Y = refined->Y;
      calibration.residuals =
          ComputeResiduals(usable, pairs, refined->X, refined->Y, options.configuration);
      for (std::size_t k = 0; k < calibration.residuals.per_pose.size(); ++k) {
        calibration.residuals.per_pose[k].outlier = refined->stops[k].outlier;
      }
      calibration.estimates["refined"] = {refined->X, calibration.residuals.summary};
      if (refined->outlier_count > 0) {
        calibration.diagnostics.warnings.push_back(
            std::to_string(refined->outlier_count) +
            " stop(s) flagged as outliers and left out of the refined X");
      }
      calibration.refinement = std::move(*refined);
    } else {
      calibration.diagnostics.warnings.push_back("refinement failed (" + refined.error().message +
                                                 "): serving the closed-form estimate");
    }
  }
  calibration.duration_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return calibration;
}

}  // namespace handeye
