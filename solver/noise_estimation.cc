#include "solver/noise_estimation.h"

#include <algorithm>
#include <cmath>

namespace handeye {

namespace {

constexpr double kRelativeFloor = 0.01;
constexpr double kRotationFloorRad = 1e-6;
constexpr double kTranslationFloorM = 1e-7;
constexpr double kMinRedundancy = 0.5;

std::size_t At(NoiseComponent c) { return static_cast<std::size_t>(c); }

// Standard normal quantile (Acklam's rational approximation, relative error < 1.2e-9).
double NormalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  const double low = 0.02425;
  if (p < low) {
    const double q = std::sqrt(-2 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  if (p > 1 - low) return -NormalQuantile(1 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
}

}  // namespace

NoiseEstimationPlan PlanNoiseEstimation(const NoiseFlags& fixed) {
  NoiseEstimationPlan plan;
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    plan.estimate[static_cast<std::size_t>(k)] = !fixed[static_cast<std::size_t>(k)];
  }
  const bool translations_free = !fixed[At(NoiseComponent::kCameraTranslation)] &&
                                 !fixed[At(NoiseComponent::kCameraDepth)] &&
                                 !fixed[At(NoiseComponent::kRobotTranslation)];
  if (translations_free) {
    plan.estimate[At(NoiseComponent::kRobotTranslation)] = false;
    plan.robot_translation_held = true;
  }
  return plan;
}

void TieToPriorRatio(NoiseModel& noise, const NoiseModel& prior, NoiseComponent a,
                     NoiseComponent b) {
  const double fa = std::pow(NoiseSigma(noise, a) / NoiseSigma(prior, a), 2);
  const double fb = std::pow(NoiseSigma(noise, b) / NoiseSigma(prior, b), 2);
  const double pooled = std::sqrt(0.5 * (fa + fb));
  SetNoiseSigma(noise, a, NoiseSigma(prior, a) * pooled);
  SetNoiseSigma(noise, b, NoiseSigma(prior, b) * pooled);
}

double UpdateNoise(NoiseModel& noise, const NoiseModel& prior, const NoiseEstimationPlan& plan,
                   const ComponentSums& weighted_ss, const ComponentSums& redundancy) {
  std::array<double, kNoiseComponentCount> old{}, next{};
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    const auto c = static_cast<NoiseComponent>(k);
    const auto i = static_cast<std::size_t>(k);
    old[i] = NoiseSigma(noise, c);
    next[i] = old[i];
    if (plan.estimate[i] && redundancy[i] >= kMinRedundancy) {
      next[i] = old[i] * std::sqrt(std::max(weighted_ss[i], 0.0) / redundancy[i]);
    }
  }
  // A tie moves both members by the factor of their pooled rows.
  const auto tie = [&](NoiseComponent a, NoiseComponent b) {
    const double ss = weighted_ss[At(a)] + weighted_ss[At(b)];
    const double r = redundancy[At(a)] + redundancy[At(b)];
    if (r < kMinRedundancy) return;
    const double factor = std::sqrt(std::max(ss, 0.0) / r);
    next[At(a)] = old[At(a)] * factor;
    next[At(b)] = old[At(b)] * factor;
  };
  if (plan.rotation_tied) tie(NoiseComponent::kCameraRotation, NoiseComponent::kRobotRotation);
  if (plan.depth_tied) tie(NoiseComponent::kCameraTranslation, NoiseComponent::kCameraDepth);
  if (plan.robot_translation_held) {
    // Keep the two sums the data determine; give the robot its prior or less.
    const std::size_t l = At(NoiseComponent::kCameraTranslation),
                      d = At(NoiseComponent::kCameraDepth),
                      r = At(NoiseComponent::kRobotTranslation);
    const double sum_l = next[l] * next[l] + old[r] * old[r];
    const double sum_d = next[d] * next[d] + old[r] * old[r];
    next[r] = std::min(prior.robot_translation_m, std::sqrt(0.5 * std::min(sum_l, sum_d)));
    next[l] = std::sqrt(sum_l - next[r] * next[r]);
    next[d] = std::sqrt(sum_d - next[r] * next[r]);
  }
  double top_rotation = 0, top_translation = 0;
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    double& top = IsRotation(static_cast<NoiseComponent>(k)) ? top_rotation : top_translation;
    top = std::max(top, next[static_cast<std::size_t>(k)]);
  }
  double change = 0.0;
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    const auto c = static_cast<NoiseComponent>(k);
    const auto i = static_cast<std::size_t>(k);
    const double floor = IsRotation(c)
                             ? std::max(kRotationFloorRad, kRelativeFloor * top_rotation)
                             : std::max(kTranslationFloorM, kRelativeFloor * top_translation);
    if (plan.estimate[i] ||
        (plan.robot_translation_held && c == NoiseComponent::kRobotTranslation)) {
      next[i] = std::max(next[i], floor);
    }
    change = std::max(change, std::abs(next[i] - old[i]) / old[i]);
    SetNoiseSigma(noise, c, next[i]);
  }
  return change;
}

double ChiSquareQuantile(double dof, double p) {
  const double z = NormalQuantile(p);
  const double h = 2.0 / (9.0 * dof);
  const double cube = 1.0 - h + z * std::sqrt(h);
  return dof * std::max(cube, 0.0) * std::max(cube, 0.0) * std::max(cube, 0.0);
}

bool VarianceFactorConsistent(double ss, double redundancy) {
  if (redundancy < kMinRedundancy) return true;
  return ss >= ChiSquareQuantile(redundancy, 0.005) && ss <= ChiSquareQuantile(redundancy, 0.995);
}

}  // namespace handeye
