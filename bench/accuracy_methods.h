// The methods bench/accuracy compares: a solver is X from the pairs (false on failure). OpenCV's
// five calibrateHandEye methods where OpenCV was found at build time (a benchmark dependency only).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "solver/geometry.h"
#include "solver/motions.h"

#ifdef HANDEYE_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "bench/opencv_pose.h"
#endif

namespace handeye {

using Solver = std::function<bool(const std::vector<PosePair>&, Configuration, Pose*)>;

struct MethodEntry {
  std::string name;
  Solver solve;
};

#ifdef HANDEYE_HAVE_OPENCV
// Eye-in-hand: gripper2base = G, target2cam = C, result cam2gripper = X. Eye-to-hand: OpenCV's
// documented trick, base2gripper = inv(G) in place of gripper2base, result cam2base = X.
inline Solver OpenCvMethod(cv::HandEyeCalibrationMethod method) {
  return [=](const std::vector<PosePair>& pairs, Configuration configuration, Pose* X) {
    std::vector<cv::Mat> Rg, tg, Rc, tc;
    for (const PosePair& pair : pairs) {
      const Pose G = configuration == Configuration::kEyeInHand
                         ? pair.T_base_flange
                         : Pose(pair.T_base_flange.inverse());
      Rg.push_back(RotationMat(G));
      tg.push_back(TranslationMat(G));
      Rc.push_back(RotationMat(pair.T_cam_target));
      tc.push_back(TranslationMat(pair.T_cam_target));
    }
    cv::Mat R, t;
    try {
      cv::calibrateHandEye(Rg, tg, Rc, tc, R, t, method);
    } catch (const cv::Exception&) {
      return false;
    }
    Eigen::Matrix3d Rx;
    Eigen::Vector3d tx;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Rx(r, c) = R.at<double>(r, c);
      tx(r) = t.at<double>(r, 0);
    }
    *X = MakePose(Rx, tx);
    return std::isfinite(tx.norm());
  };
}
#endif

// OpenCV's methods, or none where OpenCV is not installed.
inline std::vector<MethodEntry> OpenCvMethods() {
#ifdef HANDEYE_HAVE_OPENCV
  return {{"OpenCV TSAI", OpenCvMethod(cv::CALIB_HAND_EYE_TSAI)},
          {"OpenCV PARK", OpenCvMethod(cv::CALIB_HAND_EYE_PARK)},
          {"OpenCV HORAUD", OpenCvMethod(cv::CALIB_HAND_EYE_HORAUD)},
          {"OpenCV ANDREFF", OpenCvMethod(cv::CALIB_HAND_EYE_ANDREFF)},
          {"OpenCV DANIILIDIS", OpenCvMethod(cv::CALIB_HAND_EYE_DANIILIDIS)}};
#else
  return {};
#endif
}

// The issue-13 section of bench/accuracy (bench/noise_accuracy.cc).
void RunNoiseModelScenarios(int trials);

}  // namespace handeye
