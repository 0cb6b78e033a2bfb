#include "solver/stream.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <tuple>

#include "solver/pose_interpolation.h"
#include "solver/stream_selection.h"
#include "solver/time_offset_fit.h"

namespace handeye {

namespace {

constexpr int kMinUsableSamples = 3;

std::string Seconds(double s) {
  std::ostringstream out;
  out << s << " s";
  return out.str();
}

// Non-finite values and too few samples, named by stream and position.
std::optional<Error> CheckStream(std::span<const TimedPose> stream, const std::string& path,
                                 const std::string& name) {
  if (stream.size() < static_cast<std::size_t>(kMinStreamSamples)) {
    return Error::InvalidInput(path, "the " + name + " stream has " +
                                         std::to_string(stream.size()) + " samples; at least " +
                                         std::to_string(kMinStreamSamples) + " are needed");
  }
  for (std::size_t k = 0; k < stream.size(); ++k) {
    if (!std::isfinite(stream[k].t_s)) {
      return Error::InvalidInput(path + "/" + std::to_string(k) + "/t_s",
                                 "the timestamp is not a finite number");
    }
    if (!stream[k].pose.matrix().allFinite()) {
      return Error::InvalidInput(path + "/" + std::to_string(k) + "/pose",
                                 "the pose has a non-finite entry");
    }
  }
  return std::nullopt;
}

std::optional<Error> CheckOptions(const StreamOptions& stream) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(stream.max_offset_s)) {
    return Error::InvalidInput("/stream/max_offset_s", "must be a positive number of seconds");
  }
  if (stream.fixed_offset_s && !std::isfinite(*stream.fixed_offset_s)) {
    return Error::InvalidInput("/stream/fixed_offset_s", "must be a finite number of seconds");
  }
  if (!positive(stream.max_robot_gap_s)) {
    return Error::InvalidInput("/stream/max_robot_gap_s", "must be a positive number of seconds");
  }
  if (!positive(stream.max_angular_speed_rad_s)) {
    return Error::InvalidInput("/stream/max_angular_speed_rad_s", "must be positive");
  }
  if (!positive(stream.max_angular_accel_rad_s2)) {
    return Error::InvalidInput("/stream/max_angular_accel_rad_s2", "must be positive");
  }
  if (stream.max_samples < kMinUsableSamples) {
    return Error::InvalidInput("/stream/max_samples",
                               "must be at least " + std::to_string(kMinUsableSamples));
  }
  return std::nullopt;
}

Error TooFewTrusted(const TrustCounts& counts, int camera_samples, double offset_s,
                    const StreamOptions& stream) {
  std::ostringstream out;
  out << "only " << counts.trusted << " of " << camera_samples
      << " camera samples have a robot pose that can be trusted at camera time + " << offset_s
      << " s (at least " << kMinUsableSamples << " are needed): " << counts.outside_stream
      << " fall outside the robot stream, " << counts.gap << " have no robot sample within "
      << stream.max_robot_gap_s << " s on both sides, " << counts.fast_rotation
      << " were taken while the robot turned faster than " << stream.max_angular_speed_rad_s
      << " rad/s and " << counts.fast_acceleration << " while its rotation accelerated faster than "
      << stream.max_angular_accel_rad_s2 << " rad/s²";
  return Error::Degenerate(out.str());
}

// The camera samples `selected` paired with the robot poses at their time + offset_s.
std::vector<PosePair> PairsAt(const PoseTrajectory& robot, const SortedStream& camera,
                              std::span<const std::size_t> selected, double offset_s) {
  std::vector<PosePair> pairs;
  pairs.reserve(selected.size());
  for (const std::size_t k : selected) {
    pairs.push_back({robot.At(camera.t_s[k] + offset_s), camera.poses[k], static_cast<int>(k)});
  }
  return pairs;
}

// The coarse δ from the speed curves.
Result<CoarseOffset> CoarseOffsetOf(const SortedStream& robot, const SortedStream& camera,
                                    const StreamOptions& stream) {
  const std::optional<CoarseOffset> coarse =
      CoarseTimeOffset(AngularSpeedCurve(robot, kCorrelationBaselineS),
                       AngularSpeedCurve(camera, kCorrelationBaselineS), stream.max_offset_s);
  if (!coarse) {
    return Error::Degenerate(
        "the clock offset cannot be found: within ±" + Seconds(stream.max_offset_s) +
        " the streams' angular speeds overlap for less than a second, or one of them does not "
        "rotate at all");
  }
  if (coarse->at_edge) {
    return Error::Degenerate(
        "the streams' angular speeds agree best at the edge of the search range (δ = " +
        Seconds(coarse->seconds) + "): the clock offset is probably larger than ±" +
        Seconds(stream.max_offset_s) + "; raise max_offset_s or give the offset");
  }
  return *coarse;
}

// The joint fit of X, Y and (unless fixed) δ from offset0_s: the closed form on the diverse
// selection at offset0_s to start, then FitTimeOffset on up to kMaxOffsetFitSamples trusted
// samples spread in time.
Result<TimeOffsetFit> JointFit(const PoseTrajectory& trajectory, const SortedStream& camera,
                               const StreamOptions& stream, const InterpolationLimits& limits,
                               const CalibrationOptions& options, double offset0_s,
                               bool estimate_offset) {
  const TrustedSamples trusted = TrustworthySamples(trajectory, camera.t_s, offset0_s, limits);
  if (trusted.counts.trusted < kMinUsableSamples) {
    return TooFewTrusted(trusted.counts, static_cast<int>(camera.size()), offset0_s, stream);
  }
  const std::vector<std::size_t> selected =
      SelectDiverseSamples(camera.poses, trusted.camera, stream.max_samples);
  CalibrationOptions closed_form = options;
  closed_form.refine = false;
  const Result<Calibration> start =
      Calibrate(PairsAt(trajectory, camera, selected, offset0_s), closed_form);
  if (!start) return start.error();
  const std::vector<std::size_t> fit_samples =
      EvenlySpacedSamples(trusted.camera, kMaxOffsetFitSamples);
  std::vector<double> t_s;
  std::vector<Pose> poses;
  t_s.reserve(fit_samples.size());
  poses.reserve(fit_samples.size());
  for (const std::size_t k : fit_samples) {
    t_s.push_back(camera.t_s[k]);
    poses.push_back(camera.poses[k]);
  }
  return FitTimeOffset(trajectory, t_s, poses, options.configuration, start->estimate.X, start->Y,
                       offset0_s, options.refinement.noise, estimate_offset);
}

// The trusted samples that agree with the joint fit (χ²₆ within kOffsetOutlierChi2): a camera
// pose that is off (a misdetection, motion blur) is not offered to the selection.
std::vector<std::size_t> ConsistentSamples(const PoseTrajectory& trajectory,
                                           const SortedStream& camera,
                                           std::span<const std::size_t> trusted,
                                           Configuration configuration, const TimeOffsetFit& fit) {
  std::vector<double> t_s;
  std::vector<Pose> poses;
  for (const std::size_t k : trusted) {
    t_s.push_back(camera.t_s[k]);
    poses.push_back(camera.poses[k]);
  }
  const std::vector<double> chi2 = SampleChi2(trajectory, t_s, poses, configuration, fit);
  std::vector<std::size_t> consistent;
  for (std::size_t k = 0; k < trusted.size(); ++k) {
    if (chi2[k] <= kOffsetOutlierChi2) consistent.push_back(trusted[k]);
  }
  return consistent;
}

}  // namespace

namespace {

// The refinement's noise model for interpolated pairs. Their errors are not the independent
// per-stop robot and camera noise that variance-component estimation separates: the robot side is
// an interpolation at camera time + δ, whose error (timing jitter times speed, interpolation
// error, δ's own error) is shared by neighbouring samples and enters through both sides. So the
// camera's σ are the joint fit's own residual scatter over every trusted sample (rotation and
// translation each), the robot's the prior's, and the model is used as given up to the overall
// χ² scale - unless the user fixed components, whose values are then kept and tested as usual.
CalibrationOptions StreamRefinement(CalibrationOptions options, const TimeOffsetFit& fit) {
  RefineOptions& refine = options.refinement;
  bool user_fixed = false;
  for (const bool fixed : refine.noise_fixed) user_fixed = user_fixed || fixed;
  if (user_fixed || !refine.estimate_noise) return options;
  if (fit.rotation_sigma_rad > 0.0 && fit.translation_sigma_m > 0.0) {
    refine.noise.camera_rotation_deg = RadToDeg(fit.rotation_sigma_rad);
    refine.noise.camera_translation_m = fit.translation_sigma_m;
    refine.noise.camera_translation_depth_m = fit.translation_sigma_m;
  }
  refine.estimate_noise = false;
  refine.estimate_scale = true;
  return options;
}

}  // namespace

Result<StreamCalibration> CalibrateStream(std::span<const TimedPose> robot,
                                          std::span<const TimedPose> camera,
                                          const StreamOptions& stream,
                                          const CalibrationOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  if (auto error = CheckStream(robot, "/streams/robot", "robot")) return *error;
  if (auto error = CheckStream(camera, "/streams/camera", "camera")) return *error;
  if (auto error = CheckOptions(stream)) return *error;

  // Epoch seconds keep ~0.2 µs; differences from the earliest robot time keep full precision.
  double reference_s = robot.front().t_s;
  for (const TimedPose& sample : robot) reference_s = std::min(reference_s, sample.t_s);
  const SortedStream robot_sorted = SortStream(robot, reference_s);
  const SortedStream camera_sorted = SortStream(camera, reference_s);
  for (const auto& [sorted, path, name] :
       {std::tuple{&robot_sorted, "/streams/robot", "robot"},
        std::tuple{&camera_sorted, "/streams/camera", "camera"}}) {
    if (sorted->size() < static_cast<std::size_t>(kMinStreamSamples)) {
      return Error::InvalidInput(path, std::string("the ") + name + " stream has " +
                                           std::to_string(sorted->size()) +
                                           " distinct timestamps; at least " +
                                           std::to_string(kMinStreamSamples) + " are needed");
    }
  }

  // Overlap: camera time + δ must reach into the robot's span for some allowed δ.
  const double centre_s = stream.fixed_offset_s.value_or(0.0);
  const double reach_s = stream.fixed_offset_s ? 0.0 : stream.max_offset_s;
  const double robot_start = robot_sorted.t_s.front(), robot_end = robot_sorted.t_s.back();
  const double camera_start = camera_sorted.t_s.front(), camera_end = camera_sorted.t_s.back();
  if (camera_end + centre_s + reach_s < robot_start ||
      camera_start + centre_s - reach_s > robot_end) {
    std::ostringstream out;
    out << "the streams do not overlap in time: the robot's " << robot_sorted.size()
        << " samples span " << robot_end - robot_start << " s from its clock's "
        << reference_s + robot_start << ", the camera's " << camera_sorted.size() << " span "
        << camera_end - camera_start << " s from its clock's " << reference_s + camera_start;
    if (stream.fixed_offset_s) {
      out << ", and the given offset " << *stream.fixed_offset_s
          << " s does not bring them together";
    } else {
      out << ", more than max_offset_s = " << stream.max_offset_s << " s apart";
    }
    return Error::Degenerate(out.str());
  }

  const PoseTrajectory trajectory(robot_sorted.t_s, robot_sorted.poses);
  const InterpolationLimits limits{stream.max_robot_gap_s, stream.max_angular_speed_rad_s,
                                   stream.max_angular_accel_rad_s2};
  StreamCalibration result;
  double offset0_s = 0.0;
  if (stream.fixed_offset_s) {
    offset0_s = *stream.fixed_offset_s;
  } else {
    const Result<CoarseOffset> coarse = CoarseOffsetOf(robot_sorted, camera_sorted, stream);
    if (!coarse) return coarse.error();
    offset0_s = coarse->seconds;
    result.time_offset.coarse_seconds = coarse->seconds;
    result.time_offset.correlation = coarse->correlation;
  }
  const bool estimate = !stream.fixed_offset_s;
  const Result<TimeOffsetFit> fit =
      JointFit(trajectory, camera_sorted, stream, limits, options, offset0_s, estimate);
  if (!fit) return fit.error();
  // The fine fit is not bounded (a bound would stop a fit at the edge that the data carry past
  // it); one that ends outside the range the user allows found no offset within it.
  if (estimate && std::abs(fit->offset_s) > stream.max_offset_s) {
    return Error::Degenerate(
        "the joint fit of X, Y and the clock offset ends outside the search "
        "range (δ = " +
        Seconds(fit->offset_s) + "): the streams agree on no offset within ±" +
        Seconds(stream.max_offset_s) +
        "; check that the camera stream records the robot's motion, or raise "
        "max_offset_s");
  }
  const double offset_s = estimate ? fit->offset_s : offset0_s;
  result.time_offset.seconds = offset_s;
  result.time_offset.estimated = estimate;
  result.time_offset.sd = estimate ? fit->sd_s : 0.0;
  result.time_offset.samples = fit->samples;
  result.time_offset.outliers = fit->outliers;

  const TrustedSamples trusted =
      TrustworthySamples(trajectory, camera_sorted.t_s, offset_s, limits);
  if (trusted.counts.trusted < kMinUsableSamples) {
    return TooFewTrusted(trusted.counts, static_cast<int>(camera_sorted.size()), offset_s, stream);
  }
  const std::vector<std::size_t> consistent =
      ConsistentSamples(trajectory, camera_sorted, trusted.camera, options.configuration, *fit);
  if (consistent.size() < static_cast<std::size_t>(kMinUsableSamples)) {
    return TooFewAgreeingSamples(consistent.size(),
                                 static_cast<std::size_t>(trusted.counts.trusted));
  }
  const std::vector<std::size_t> selected =
      SelectDiverseSamples(camera_sorted.poses, consistent, stream.max_samples);
  result.pairs = PairsAt(trajectory, camera_sorted, selected, offset_s);
  for (const std::size_t k : selected) {
    result.used_camera_times_s.push_back(camera_sorted.t_s[k] + reference_s);
  }
  Result<Calibration> calibration = Calibrate(result.pairs, StreamRefinement(options, *fit));
  if (!calibration) return calibration.error();
  result.calibration = std::move(calibration).value();
  result.counts = {static_cast<int>(robot.size()), static_cast<int>(camera.size()),
                   static_cast<int>(result.pairs.size()), trusted.counts.trusted,
                   static_cast<int>(consistent.size())};
  result.duration_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return result;
}

}  // namespace handeye
