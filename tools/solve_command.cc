#include "tools/solve_command.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <utility>

#include "api/calibration_json.h"
#include "api/dataset_json.h"
#include "api/frames.h"
#include "api/noise_json.h"
#include "solver/calibrate.h"
#include "tools/solve_stream.h"

namespace handeye {

namespace {

// The whole input, or false with the system's reason written (a missing file, no permission, a
// directory: the C++ streams would hide the reason, or abort on a directory).
bool ReadAll(const std::string& input, std::istream& in, std::string* text, std::ostream& err) {
  if (input == "-") {
    *text = std::string(std::istreambuf_iterator<char>(in), {});
    return true;
  }
  const int fd = ::open(input.c_str(), O_RDONLY | O_CLOEXEC);
  auto fail = [&](int error) {
    err << "handeye solve: cannot read '" << input << "': " << std::strerror(error) << "\n";
    if (fd >= 0) ::close(fd);
    return false;
  };
  if (fd < 0) return fail(errno);
  struct stat info {};
  if (::fstat(fd, &info) != 0) return fail(errno);
  if (S_ISDIR(info.st_mode)) return fail(EISDIR);
  text->clear();
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(errno);
    }
    text->append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return true;
}

// `text` to `path` (or to `out` when "-" or empty); a write failure exits 1 with the reason.
int WriteOutput(const std::string& path, const std::string& text, std::ostream& out,
                std::ostream& err) {
  if (path.empty() || path == "-") {
    out << text;
    return kExitOk;
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (file) file << text;
  if (file) file.close();
  if (!file) {
    err << "handeye solve: cannot write '" << path << "': " << std::strerror(errno) << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

// The exit status of a failed parse or solve, its reason written: 2 for bad input (with the field's
// path), 3 when the data cannot determine X or contradict themselves, 1 otherwise.
int ReportError(const Error& e, std::ostream& err) {
  switch (e.code) {
    case ErrorCode::kInvalidInput:
      err << "handeye solve: invalid input: " << (e.path.empty() ? "" : e.path + ": ") << e.message
          << "\n";
      return kExitBadInput;
    case ErrorCode::kDegenerate:
      err << "handeye solve: degenerate data: " << e.message << "\n";
      return kExitDegenerate;
    case ErrorCode::kInconsistent:
      err << "handeye solve: inconsistent data: " << e.message << "\n";
      return kExitDegenerate;
    default:
      err << "handeye solve: " << e.ToString() << "\n";
      return kExitFailure;
  }
}

// The warm start in options.warm_start (none when ""), or false with the reason written.
bool ReadWarmStart(const SolveCommandOptions& options, std::istream& in,
                   std::optional<WarmStart>* warm, std::ostream& err) {
  if (options.warm_start.empty()) return true;
  std::string text;
  if (!ReadAll(options.warm_start, in, &text, err)) return false;
  const nlohmann::json document = nlohmann::json::parse(text, nullptr, false);
  Result<WarmStart> start = WarmStartFromJson(document);
  if (!start) {
    err << "handeye solve: invalid input: --warm-start '" << options.warm_start << "': "
        << (document.is_discarded() ? "not JSON"
                                    : start.error().path + ": " + start.error().message)
        << "\n";
    return false;
  }
  *warm = *start;
  return true;
}

}  // namespace

int RunSolveCommand(const SolveCommandOptions& options, std::istream& in, std::ostream& out,
                    std::ostream& err) {
  std::string text;
  if (!ReadAll(options.input, in, &text, err)) return kExitBadInput;

  PoseParseOptions parse_options;
  parse_options.normalize_quaternion = options.normalize_quaternions;
  parse_options.tolerance = options.pose_tolerance;
  Result<Dataset> dataset = ParseDatasetText(text, parse_options);
  if (!dataset) return ReportError(dataset.error(), err);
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
  if (!ReadWarmStart(options, in, &calibration_options.refinement.warm_start, err)) {
    return kExitBadInput;
  }

  nlohmann::json document;
  std::string summary_addition;  // what the summary export adds for a stream solve
  if (dataset->has_streams) {
    Result<StreamOptions> stream = StreamOptionsFor(*dataset, options);
    if (!stream) return ReportError(stream.error(), err);
    Result<StreamCalibration> solved = SolveStreams(*dataset, *stream, calibration_options);
    if (!solved) return ReportError(solved.error(), err);
    document = StreamCalibrationDocument(*solved, *dataset);
    summary_addition = StreamSummaryText(*solved);
  } else {
    for (const auto& [flag, given] : {std::pair{"--time-offset-s", options.time_offset_s},
                                      std::pair{"--max-offset-s", options.max_offset_s}}) {
      if (!given) continue;
      err << "handeye solve: invalid input: " << flag
          << " applies only to a stream dataset (\"robot_stream\" and \"camera_stream\")\n";
      return kExitBadInput;
    }
    Result<Calibration> calibration = Calibrate(dataset->pairs, calibration_options);
    if (!calibration) return ReportError(calibration.error(), err);
    document = CalibrationToJson(*calibration, dataset->units.length, dataset->ids);
  }
  AddPoseRepairs(document, dataset->repairs);
  document["frames"] = FramesToJson(dataset->frames);
  if (!options.include_motions) DropMotionResiduals(document);
  std::string result;
  if (options.format == ExportFormat::kJson) {
    result = document.dump(options.indent) + "\n";
  } else {
    Result<std::string> exported = ExportCalibration(document, options.format);
    if (!exported) {
      err << "handeye solve: " << exported.error().ToString() << "\n";
      return kExitFailure;
    }
    result = std::move(*exported);
    if (options.format == ExportFormat::kSummary) result += summary_addition;
  }
  return WriteOutput(options.output, result, out, err);
}

}  // namespace handeye
