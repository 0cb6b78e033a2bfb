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
    case Method::kIdq: return SolveIdq(motions, translation_norm);
    case Method::kCdq: return SolveCdq(motions);
    case Method::kTsaiLenz: return SolveTsaiLenz(motions);
    case Method::kParkMartin: return SolveParkMartin(motions);
  }
  return Error::InvalidInput("/method", "unknown method");
}

Result<Calibration> Calibrate(std::span<const PosePair> pairs, const CalibrationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Motion> motions =
      FormMotions(pairs, options.configuration, options.pairing);
  const std::vector<Motion> usable = UsableMotions(motions, options.thresholds);

  Calibration calibration;
  calibration.options = options;
  calibration.pose_count = static_cast<int>(pairs.size());
  calibration.motion_count = static_cast<int>(motions.size());
  calibration.motions_used = static_cast<int>(usable.size());
  calibration.diagnostics = Diagnose(usable, calibration.motion_count, calibration.pose_count,
                                     options.thresholds);
  if (!calibration.diagnostics.ready) return Error::Degenerate(calibration.diagnostics.reason);

  Result<HandEyeEstimate> estimate =
      SolveHandEye(usable, options.method, options.translation_norm);
  if (!estimate) return estimate.error();
  calibration.estimate = *estimate;
  calibration.Y = MeanConstantTransform(pairs, estimate->X, options.configuration);
  calibration.residuals =
      ComputeResiduals(usable, pairs, estimate->X, calibration.Y, options.configuration);
  calibration.estimates[MethodName(options.method)] = {estimate->X,
                                                       calibration.residuals.summary};
  calibration.duration_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return calibration;
}

}  // namespace handeye
