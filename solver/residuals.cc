#include "solver/residuals.h"

#include <algorithm>
#include <cmath>

namespace handeye {

namespace {

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// A value is an outlier when it is far above the others on a robust scale (median + 4.5 MAD-sigmas)
// and also at least three times the median, so that noise-free or uniformly noisy data flag
// nothing.
std::vector<bool> RobustOutliers(const std::vector<double>& values, double floor) {
  const double median = Median(values);
  std::vector<double> deviations;
  deviations.reserve(values.size());
  for (double v : values) deviations.push_back(std::abs(v - median));
  const double sigma = 1.4826 * Median(deviations);
  std::vector<bool> flags;
  flags.reserve(values.size());
  for (double v : values) {
    flags.push_back(values.size() >= 4 && v > floor && v > 3.0 * median &&
                    v > median + 4.5 * sigma);
  }
  return flags;
}

}  // namespace

Summary Summarize(std::span<const double> values) {
  Summary s;
  if (values.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double v : values) {
    sum += v;
    sum_sq += v * v;
    s.max = std::max(s.max, v);
  }
  const auto n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.rms = std::sqrt(sum_sq / n);
  return s;
}

std::vector<MotionResidual> MotionResiduals(std::span<const Motion> motions,
                                            std::span<const PosePair> pairs, const Pose& X) {
  std::vector<MotionResidual> out;
  out.reserve(motions.size());
  const Eigen::Matrix3d& R_X = X.linear();
  const Eigen::Vector3d& t_X = X.translation();
  for (const Motion& m : motions) {
    MotionResidual r;
    r.i = pairs[static_cast<std::size_t>(m.i)].index;
    r.j = pairs[static_cast<std::size_t>(m.j)].index;
    r.rotation_deg = RadToDeg(RotationDistance(m.A.linear() * R_X, R_X * m.B.linear()));
    r.translation_m =
        ((m.A.linear() * t_X + m.A.translation()) - (R_X * m.B.translation() + t_X)).norm();
    out.push_back(r);
  }
  return out;
}

Pose MeanConstantTransform(std::span<const PosePair> pairs, const Pose& X,
                           Configuration configuration) {
  Eigen::Matrix3d rotation_sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d translation_sum = Eigen::Vector3d::Zero();
  for (const PosePair& pair : pairs) {
    const Pose Y_i = ConstantTransformFor(pair, X, configuration);
    rotation_sum += Y_i.linear();
    translation_sum += Y_i.translation();
  }
  const double n = static_cast<double>(std::max<std::size_t>(pairs.size(), 1));
  return MakePose(ProjectToRotation(rotation_sum), translation_sum / n);
}

std::vector<PoseResidual> PoseResiduals(std::span<const PosePair> pairs, const Pose& X,
                                        const Pose& Y, Configuration configuration) {
  std::vector<PoseResidual> out;
  std::vector<double> rotations, translations;
  for (const PosePair& pair : pairs) {
    const Pose Y_i = ConstantTransformFor(pair, X, configuration);
    PoseResidual r;
    r.index = pair.index;
    r.rotation_deg = RadToDeg(RotationDistance(Y_i.linear(), Y.linear()));
    r.translation_m = (Y_i.translation() - Y.translation()).norm();
    rotations.push_back(r.rotation_deg);
    translations.push_back(r.translation_m);
    out.push_back(r);
  }
  // Floors: 0.001° and 1 µm, below anything a real cell can tell apart.
  const std::vector<bool> rotation_flags = RobustOutliers(rotations, 1e-3);
  const std::vector<bool> translation_flags = RobustOutliers(translations, 1e-6);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].outlier = rotation_flags[k] || translation_flags[k];
  }
  return out;
}

ResidualSummary Summarize(const Residuals& residuals) {
  std::vector<double> mr, mt, pr, pt;
  for (const MotionResidual& r : residuals.per_motion) {
    mr.push_back(r.rotation_deg);
    mt.push_back(r.translation_m);
  }
  for (const PoseResidual& r : residuals.per_pose) {
    pr.push_back(r.rotation_deg);
    pt.push_back(r.translation_m);
  }
  return {Summarize(mr), Summarize(mt), Summarize(pr), Summarize(pt)};
}

Residuals ComputeResiduals(std::span<const Motion> motions, std::span<const PosePair> pairs,
                           const Pose& X, const Pose& Y, Configuration configuration) {
  Residuals residuals;
  residuals.per_motion = MotionResiduals(motions, pairs, X);
  residuals.per_pose = PoseResiduals(pairs, X, Y, configuration);
  residuals.summary = Summarize(residuals);
  return residuals;
}

}  // namespace handeye
