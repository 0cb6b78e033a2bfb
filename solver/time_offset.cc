#include "solver/time_offset.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace handeye {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The grid's points at most (its step grows beyond): bounds the correlation's cost, O(points ·
// lags).
constexpr double kMaxGridPoints = 40000;
// A curve is not interpolated over a gap longer than this (a dropped stretch of the stream).
constexpr double kMaxCurveGapS = 0.25;
// Lags whose overlap is shorter than this are not scored.
constexpr double kMinOverlapS = 1.0;

double MedianStep(std::span<const AngularSpeedSample> curve) {
  std::vector<double> steps;
  steps.reserve(curve.size());
  for (std::size_t k = 1; k < curve.size(); ++k) steps.push_back(curve[k].t_s - curve[k - 1].t_s);
  auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

// The curve at origin_s + m grid_s, m < points (NaN outside it and across its gaps).
std::vector<double> Resample(std::span<const AngularSpeedSample> curve, double origin_s,
                             double grid_s, std::size_t points) {
  std::vector<double> values(points, kNaN);
  std::size_t k = 0;
  for (std::size_t m = 0; m < points; ++m) {
    const double t = origin_s + static_cast<double>(m) * grid_s;
    while (k + 1 < curve.size() && curve[k + 1].t_s < t) ++k;
    if (k + 1 >= curve.size() || t < curve[k].t_s) continue;
    const double span = curve[k + 1].t_s - curve[k].t_s;
    if (span > kMaxCurveGapS) continue;
    const double s = (t - curve[k].t_s) / span;
    values[m] = (1.0 - s) * curve[k].rad_per_s + s * curve[k + 1].rad_per_s;
  }
  return values;
}

// Centred moving average over `width` points (odd), of the points that have a value.
std::vector<double> Smooth(const std::vector<double>& values, std::size_t width) {
  const std::size_t half = width / 2;
  std::vector<double> smooth(values.size(), kNaN);
  for (std::size_t m = 0; m < values.size(); ++m) {
    if (std::isnan(values[m])) continue;
    double sum = 0.0;
    int count = 0;
    const std::size_t lo = m >= half ? m - half : 0, hi = std::min(values.size() - 1, m + half);
    for (std::size_t k = lo; k <= hi; ++k) {
      if (std::isnan(values[k])) continue;
      sum += values[k];
      ++count;
    }
    smooth[m] = sum / count;
  }
  return smooth;
}

// Pearson correlation of camera[k] with robot[k + lag] over the k where both have a value; NaN
// when they overlap for fewer than min_points or either is constant there.
double Correlation(const std::vector<double>& camera, const std::vector<double>& robot,
                   std::ptrdiff_t lag, std::size_t min_points) {
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  const auto size = static_cast<std::ptrdiff_t>(camera.size());
  for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(0, -lag); k < size && k + lag < size; ++k) {
    const double x = camera[static_cast<std::size_t>(k)];
    const double y = robot[static_cast<std::size_t>(k + lag)];
    if (std::isnan(x) || std::isnan(y)) continue;
    n += 1;
    sx += x;
    sy += y;
    sxx += x * x;
    syy += y * y;
    sxy += x * y;
  }
  if (n < static_cast<double>(min_points)) return kNaN;
  const double vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
  if (vx <= 0.0 || vy <= 0.0) return kNaN;
  return (sxy - sx * sy / n) / std::sqrt(vx * vy);
}

}  // namespace

std::vector<AngularSpeedSample> AngularSpeedCurve(const SortedStream& stream,
                                                  double min_baseline_s) {
  std::vector<AngularSpeedSample> curve;
  if (stream.size() < 2) return curve;
  curve.reserve(stream.size());
  std::size_t a = 0;
  for (std::size_t b = 1; b < stream.size(); ++b) {
    const double dt = stream.t_s[b] - stream.t_s[a];
    if (dt < min_baseline_s) continue;
    const double angle = RotationDistance(stream.poses[a].linear(), stream.poses[b].linear());
    curve.push_back({0.5 * (stream.t_s[a] + stream.t_s[b]), angle / dt});
    a = b;
  }
  return curve;
}

std::vector<AngularSpeedSample> AngularSpeedCurve(std::span<const TimedPose> stream) {
  if (stream.empty()) return {};
  const double reference_s = stream.front().t_s;
  std::vector<AngularSpeedSample> curve = AngularSpeedCurve(SortStream(stream, reference_s));
  for (AngularSpeedSample& sample : curve) sample.t_s += reference_s;
  return curve;
}

std::optional<CoarseOffset> CoarseTimeOffset(std::span<const AngularSpeedSample> robot,
                                             std::span<const AngularSpeedSample> camera,
                                             double max_offset_s) {
  if (robot.size() < 3 || camera.size() < 3) return std::nullopt;
  const double origin_s = std::min(robot.front().t_s, camera.front().t_s);
  const double end_s = std::max(robot.back().t_s, camera.back().t_s);
  const double camera_step_s = MedianStep(camera);
  double grid_s = std::max(1e-3, 0.5 * std::min(MedianStep(robot), camera_step_s));
  grid_s = std::max(grid_s, (end_s - origin_s) / kMaxGridPoints);
  const auto points = static_cast<std::size_t>(std::ceil((end_s - origin_s) / grid_s)) + 1;
  // Both smoothed over about two camera periods: the camera's speed is the noisier (its poses
  // differ by a few tenths of a degree of noise over 33 ms), and one filter on both keeps the
  // peak where it is.
  const std::size_t width = 2 * static_cast<std::size_t>(std::round(camera_step_s / grid_s)) + 1;
  const std::vector<double> r = Smooth(Resample(robot, origin_s, grid_s, points), width);
  const std::vector<double> c = Smooth(Resample(camera, origin_s, grid_s, points), width);

  const auto max_lag = static_cast<std::ptrdiff_t>(std::floor(max_offset_s / grid_s));
  const auto min_points = static_cast<std::size_t>(std::ceil(kMinOverlapS / grid_s));
  std::vector<double> score(static_cast<std::size_t>(2 * max_lag + 1), kNaN);
  std::ptrdiff_t best = -1;
  for (std::ptrdiff_t lag = -max_lag; lag <= max_lag; ++lag) {
    const auto slot = static_cast<std::size_t>(lag + max_lag);
    score[slot] = Correlation(c, r, lag, min_points);
    if (std::isnan(score[slot])) continue;
    if (best < 0 || score[slot] > score[static_cast<std::size_t>(best)]) {
      best = static_cast<std::ptrdiff_t>(slot);
    }
  }
  if (best < 0) return std::nullopt;
  CoarseOffset offset;
  offset.grid_s = grid_s;
  const auto b = static_cast<std::size_t>(best);
  offset.correlation = score[b];
  auto lag = static_cast<double>(best - max_lag);
  offset.at_edge = b == 0 || b + 1 == score.size();
  if (!offset.at_edge && !std::isnan(score[b - 1]) && !std::isnan(score[b + 1])) {
    // The vertex of the parabola through the peak and its neighbours.
    const double curvature = score[b - 1] - 2.0 * score[b] + score[b + 1];
    if (curvature < 0.0) lag += 0.5 * (score[b - 1] - score[b + 1]) / curvature;
  }
  offset.seconds = lag * grid_s;
  return offset;
}

}  // namespace handeye
