// `handeye solve`: dataset document in, calibration document out (docs/conventions.md "Documents
// and the command line").
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "api/calibration_export.h"
#include "api/pose_repairs.h"
#include "solver/hand_eye.h"
#include "solver/motions.h"

namespace handeye {

// Process exit statuses of `handeye solve`, as docs/conventions.md states them.
// 3 also when the data are inconsistent (a length-unit mistake, solver/units_check.h).
enum ExitStatus : int { kExitOk = 0, kExitBadInput = 2, kExitDegenerate = 3, kExitFailure = 1 };

struct SolveCommandOptions {
  std::string input = "-";  // a file path, or "-" for stdin
  Method method = Method::kIdq;
  TranslationNorm translation_norm = TranslationNorm::kLinf;
  std::optional<Pairing> pairing;  // overrides the document's
  bool refine = true;              // maximum-likelihood refinement after the closed form
  // Noise components to fix (api/noise_json.h), overriding the document's; degrees and the
  // document's length unit. Unset: the document's, else estimated.
  std::optional<double> camera_rotation_deg, camera_translation, camera_translation_depth;
  std::optional<double> robot_rotation_deg, robot_translation;
  bool normalize_quaternions = false;
  // Four-axis data: override the document's `constraints`, in its length unit (at most one).
  std::optional<double> x_translation_along_axis;
  std::optional<double> y_translation_along_axis;
  // Stream datasets (issue 16): fix the clock offset δ (robot time = camera time + δ, seconds),
  // or bound its search; both override the document's.
  std::optional<double> time_offset_s;
  std::optional<double> max_offset_s;
  double pose_tolerance = kDefaultPoseTolerance;  // api/pose_repairs.h
  bool include_motions = false;  // the per-motion residuals (left out by default: 1.2 MB at 169)
  int indent = 2;                // -1: one line
  ExportFormat format = ExportFormat::kJson;
  std::string output;  // a file to write instead of `out` ("" = `out`)
  // An earlier calibration document of the same cell, the refinement's warm start ("" = none).
  std::string warm_start;
};

// Reads, solves and writes the calibration document to `out`; messages go to `err`.
int RunSolveCommand(const SolveCommandOptions& options, std::istream& in, std::ostream& out,
                    std::ostream& err);

}  // namespace handeye
