// Shared helpers for the tests: pose errors and invariant checks written once.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "solver/geometry.h"
#include "solver/motions.h"

namespace handeye::testing {

// Built with AddressSanitizer or ThreadSanitizer (GCC and Clang define these macros): the tests
// labelled `slow` then run a shortened form, since CI runs their full form in the Release pass.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

// Rotation error in rad between two poses' rotations.
inline double RotationError(const Pose& estimate, const Pose& truth) {
  return RotationDistance(estimate.linear(), truth.linear());
}
// Translation error in metres.
inline double TranslationError(const Pose& estimate, const Pose& truth) {
  return (estimate.translation() - truth.translation()).norm();
}

// Root mean square of the squared values added (0 when none were).
struct Rms {
  double sum = 0;
  int n = 0;
  void Add(double squared) {
    sum += squared;
    ++n;
  }
  double Value() const { return std::sqrt(sum / std::max(n, 1)); }
};

inline ::testing::AssertionResult PosesNear(const Pose& estimate, const Pose& truth,
                                            double rotation_tol_rad, double translation_tol_m) {
  const double dr = RotationError(estimate, truth), dt = TranslationError(estimate, truth);
  if (dr <= rotation_tol_rad && dt <= translation_tol_m) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "rotation error " << dr << " rad (tolerance " << rotation_tol_rad
         << "), translation error " << dt << " m (tolerance " << translation_tol_m << ")";
}

inline const char* ConfigurationLabel(Configuration configuration) {
  return configuration == Configuration::kEyeInHand ? "EyeInHand" : "EyeToHand";
}

// Readable names for tests parameterised by configuration: ".../EyeInHand".
struct ConfigurationName {
  std::string operator()(const ::testing::TestParamInfo<Configuration>& info) const {
    return ConfigurationLabel(info.param);
  }
};

}  // namespace handeye::testing
