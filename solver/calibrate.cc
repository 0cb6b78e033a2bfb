#include "solver/calibrate.h"

#include <chrono>

#include "solver/cdq.h"
#include "solver/idq.h"
#include "solver/park_martin.h"
#include "solver/tsai_lenz.h"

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

Pairing EffectivePairing(std::size_t stops, const CalibrationOptions& options) {
  if (options.pairing == Pairing::kAll && options.max_all_pairs_motions > 0 &&
      MotionCount(stops, Pairing::kAll) > options.max_all_pairs_motions) {
    return Pairing::kConsecutive;
  }
  return options.pairing;
}

Result<Calibration> Calibrate(std::span<const PosePair> pairs, const CalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Pairing pairing = EffectivePairing(pairs.size(), options);
  const std::vector<Motion> motions = FormMotions(pairs, options.configuration, pairing);
  const std::vector<Motion> usable = UsableMotions(motions, options.thresholds);

  Calibration calibration;
  calibration.options = options;
  calibration.pose_count = static_cast<int>(pairs.size());
  calibration.motion_count = static_cast<int>(motions.size());
  calibration.motions_used = static_cast<int>(usable.size());
  calibration.diagnostics =
      Diagnose(usable, calibration.motion_count, calibration.pose_count, options.thresholds);
  if (!calibration.diagnostics.ready) return Error::Degenerate(calibration.diagnostics.reason);
  if (pairing != options.pairing) {
    calibration.options.pairing = pairing;
    calibration.diagnostics.warnings.push_back(
        std::to_string(pairs.size()) + " stops would give " +
        std::to_string(MotionCount(pairs.size(), Pairing::kAll)) +
        " all-pairs motions: solved with consecutive pairs");
  }

  Result<HandEyeEstimate> estimate = SolveHandEye(usable, options.method, options.translation_norm);
  if (!estimate) return estimate.error();
  calibration.estimate = *estimate;
  calibration.Y = MeanConstantTransform(pairs, estimate->X, options.configuration);
  calibration.residuals =
      ComputeResiduals(usable, pairs, estimate->X, calibration.Y, options.configuration);
  calibration.estimates[MethodName(options.method)] = {estimate->X, calibration.residuals.summary};
  if (options.refine) {
    Result<Refinement> refined =
        Refine(pairs, options.configuration, estimate->X, calibration.Y, options.refinement);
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
