// The served solve against OpenCV's calibrateHandEye on the same data in the same run (issue 18,
// item 2): the default Calibrate (IDQ closed form, then the maximum-likelihood refinement with its
// robust stage, noise estimation and covariance) and our Park–Martin closed form, beside OpenCV's
// Park–Martin, Tsai and Daniilidis, on simulated realistic-cell eye-in-hand runs. Built only where
// libopencv-dev is installed (a benchmark dependency, never the daemon's).
//
//   build/bench/opencv_speed [STOPS...]        # default: 15 60
//   PROFILE=1 build/bench/opencv_speed 15     # only the served solve, for about 5 s (perf record)
//
// Each measurement is the median over rounds of the mean time of a batch of calls, the methods
// interleaved round by round so that a loaded machine slows them alike; the figure that matters is
// the ratio to OpenCV's Park–Martin measured beside it. Exit status 0 whatever the figures.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <opencv2/calib3d.hpp>
#include <string>
#include <vector>

#include "bench/opencv_pose.h"
#include "solver/calibrate.h"
#include "solver/hand_eye.h"
#include "solver/motions.h"
#include "solver/simulation.h"

namespace {

using handeye::PosePair;

struct OpenCvInput {
  std::vector<cv::Mat> R_gripper2base, t_gripper2base, R_target2cam, t_target2cam;
};

// OpenCV's convention: gripper2base = T_base_flange, target2cam = T_cam_target (eye-in-hand).
OpenCvInput ToOpenCv(const std::vector<PosePair>& pairs) {
  OpenCvInput in;
  for (const PosePair& pair : pairs) {
    in.R_gripper2base.push_back(handeye::RotationMat(pair.T_base_flange));
    in.t_gripper2base.push_back(handeye::TranslationMat(pair.T_base_flange));
    in.R_target2cam.push_back(handeye::RotationMat(pair.T_cam_target));
    in.t_target2cam.push_back(handeye::TranslationMat(pair.T_cam_target));
  }
  return in;
}

struct Contender {
  std::string name;
  std::function<void()> solve;
  std::vector<double> round_ms;  // mean ms per call, one entry per round
};

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

void Measure(int stops) {
  handeye::Rng rng(20261224);
  const handeye::SimulatedRun run = handeye::SimulateRun(
      handeye::RealisticCellScenario(handeye::Configuration::kEyeInHand, stops), rng);
  const std::vector<PosePair>& pairs = run.pairs;
  const OpenCvInput in = ToOpenCv(pairs);
  handeye::CalibrationOptions served;  // the daemon's and the CLI's defaults
  handeye::CalibrationOptions idq = served;
  idq.refine = false;
  handeye::CalibrationOptions park = served;
  park.method = handeye::Method::kParkMartin;
  park.refine = false;
  const auto opencv = [&in](cv::HandEyeCalibrationMethod method) {
    return [&in, method] {
      cv::Mat R, t;
      cv::calibrateHandEye(in.R_gripper2base, in.t_gripper2base, in.R_target2cam, in.t_target2cam,
                           R, t, method);
    };
  };
  if (std::getenv("PROFILE") != nullptr) {
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::seconds(5)) {
      (void)handeye::Calibrate(pairs, served);
    }
    return;
  }
  std::vector<Contender> contenders = {
      {"OpenCV Park-Martin (baseline)", opencv(cv::CALIB_HAND_EYE_PARK), {}},
      {"OpenCV Tsai", opencv(cv::CALIB_HAND_EYE_TSAI), {}},
      {"OpenCV Daniilidis", opencv(cv::CALIB_HAND_EYE_DANIILIDIS), {}},
      {"handeye Park-Martin closed form", [&] { (void)handeye::Calibrate(pairs, park); }, {}},
      {"handeye IDQ closed form", [&] { (void)handeye::Calibrate(pairs, idq); }, {}},
      {"handeye served (IDQ + refinement)", [&] { (void)handeye::Calibrate(pairs, served); }, {}},
  };
  // A batch long enough to time (about 50 ms of the slowest), 15 rounds.
  constexpr int kRounds = 15;
  const auto batch_for = [](const std::function<void()>& solve) {
    const auto start = std::chrono::steady_clock::now();
    solve();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return std::clamp(static_cast<int>(50.0 / std::max(ms, 1e-3)), 1, 2000);
  };
  std::vector<int> batch(contenders.size());
  for (std::size_t k = 0; k < contenders.size(); ++k) batch[k] = batch_for(contenders[k].solve);
  for (int round = 0; round < kRounds; ++round) {
    for (std::size_t k = 0; k < contenders.size(); ++k) {
      const auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < batch[k]; ++i) contenders[k].solve();
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      contenders[k].round_ms.push_back(ms / batch[k]);
    }
  }
  const double baseline = Median(contenders.front().round_ms);
  std::printf("%d stops (%d motions, all pairs), eye-in-hand, median of %d rounds:\n", stops,
              stops * (stops - 1) / 2, kRounds);
  for (const Contender& c : contenders) {
    const double ms = Median(c.round_ms);
    std::printf("  %-36s %9.3f ms  %6.2fx OpenCV Park-Martin\n", c.name.c_str(), ms, ms / baseline);
  }
  const double served_ratio = Median(contenders.back().round_ms) / baseline;
  std::printf("  served / OpenCV Park-Martin: %.2f (issue 18 target at 15 stops: <= 4)\n",
              served_ratio);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> stops;
  for (int k = 1; k < argc; ++k) stops.push_back(std::atoi(argv[k]));
  if (stops.empty()) stops = {15, 60};
  for (const int n : stops) {
    if (n < 3) {
      std::fprintf(stderr, "usage: opencv_speed [STOPS >= 3 ...]\n");
      return 2;
    }
    Measure(n);
  }
  return 0;
}
