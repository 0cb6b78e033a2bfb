#include "tools/solve_command.h"

#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "api/calibration_json.h"
#include "api/dataset_json.h"
#include "api/noise_json.h"
#include "solver/calibrate.h"

namespace handeye {

namespace {

bool ReadAll(const std::string& input, std::istream& in, std::string* text, std::ostream& err) {
  if (input == "-") {
    *text = std::string(std::istreambuf_iterator<char>(in), {});
    return true;
  }
  std::ifstream file(input, std::ios::binary);
  if (!file) {
    err << "handeye solve: cannot open '" << input << "'\n";
    return false;
  }
  *text = std::string(std::istreambuf_iterator<char>(file), {});
  return true;
}

}  // namespace

int RunSolveCommand(const SolveCommandOptions& options, std::istream& in, std::ostream& out,
                    std::ostream& err) {
  std::string text;
  if (!ReadAll(options.input, in, &text, err)) return kExitBadInput;

  PoseParseOptions parse_options;
  parse_options.normalize_quaternion = options.normalize_quaternions;
  Result<Dataset> dataset = ParseDatasetText(text, parse_options);
  if (!dataset) {
    const Error& e = dataset.error();
    err << "handeye solve: invalid input: " << (e.path.empty() ? "" : e.path + ": ") << e.message
        << "\n";
    return kExitBadInput;
  }
  CalibrationOptions calibration_options;
  calibration_options.configuration = dataset->configuration;
  calibration_options.pairing = options.pairing.value_or(dataset->pairing);
  calibration_options.method = options.method;
  calibration_options.translation_norm = options.translation_norm;
  calibration_options.refine = options.refine;
  calibration_options.axis_constraint = dataset->constraint;
  if (options.x_translation_along_axis && options.y_translation_along_axis) {
    err << "handeye solve: invalid input: give only one of --x-translation-along-axis and "
           "--y-translation-along-axis\n";
    return kExitBadInput;
  }
  const double metres = MetresPer(dataset->units.length);
  if (options.x_translation_along_axis) {
    calibration_options.axis_constraint = {AxisConstraint::Kind::kXAlongAxis,
                                           *options.x_translation_along_axis * metres};
  } else if (options.y_translation_along_axis) {
    calibration_options.axis_constraint = {AxisConstraint::Kind::kYAlongAxis,
                                           *options.y_translation_along_axis * metres};
  }
  NoiseSpec noise = dataset->noise;
  const auto fix = [&](const std::optional<double>& value, NoiseComponent component,
                       const char* flag) {
    if (!value) return true;
    const double sigma =
        IsRotation(component) ? DegToRad(*value) : *value * MetresPer(dataset->units.length);
    if (!(std::isfinite(sigma) && sigma > 0)) {
      err << "handeye solve: invalid input: --" << flag << ": must be a positive number\n";
      return false;
    }
    SetNoiseSigma(noise.values, component, sigma);
    noise.fixed[static_cast<std::size_t>(component)] = true;
    return true;
  };
  if (!fix(options.camera_rotation_deg, NoiseComponent::kCameraRotation, "camera-rotation-deg") ||
      !fix(options.camera_translation, NoiseComponent::kCameraTranslation, "camera-translation") ||
      !fix(options.camera_translation_depth, NoiseComponent::kCameraDepth,
           "camera-translation-depth") ||
      !fix(options.robot_rotation_deg, NoiseComponent::kRobotRotation, "robot-rotation-deg") ||
      !fix(options.robot_translation, NoiseComponent::kRobotTranslation, "robot-translation")) {
    return kExitBadInput;
  }
  ApplyNoiseSpec(noise, calibration_options.refinement);
  calibration_options.max_all_pairs_motions = kDefaultMaxAllPairsMotions;  // as the daemon
  Result<Calibration> calibration = Calibrate(dataset->pairs, calibration_options);
  if (!calibration) {
    const Error& e = calibration.error();
    if (e.code == ErrorCode::kDegenerate) {
      err << "handeye solve: degenerate data: " << e.message << "\n";
      return kExitDegenerate;
    }
    err << "handeye solve: " << e.ToString() << "\n";
    return kExitFailure;
  }
  out << CalibrationToJson(*calibration, dataset->units.length, dataset->ids).dump(options.indent)
      << "\n";
  return kExitOk;
}

}  // namespace handeye
