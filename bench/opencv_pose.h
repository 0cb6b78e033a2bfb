// Poses as OpenCV's calibrateHandEye takes them: a 3x3 rotation and a 3x1 translation, CV_64F.
// For the benchmarks built where libopencv-dev is installed; never used by the daemon or tests.
#pragma once

#include <opencv2/core.hpp>

#include "solver/geometry.h"

namespace handeye {

inline cv::Mat RotationMat(const Pose& T) {
  cv::Mat R(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = T.linear()(r, c);
  }
  return R;
}

inline cv::Mat TranslationMat(const Pose& T) {
  cv::Mat t(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) t.at<double>(r, 0) = T.translation()(r);
  return t;
}

}  // namespace handeye
