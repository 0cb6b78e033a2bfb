// Writes tests/data/opencv_reference.json: OpenCV's cv::calibrateHandEye on a few fixed, seeded,
// noisy simulated eye-in-hand runs, for tests/opencv_crosscheck_test.cc. OpenCV is needed only to
// run this generator; the fixture is checked in and the test reads it without OpenCV.
//
//   cmake --build build --target opencv_reference
//   build/bench/opencv_reference tests/data/opencv_reference.json
//
// OpenCV's inputs per stop: R/t_gripper2base = the robot pose G_i = T_base_flange, R/t_target2cam =
// the camera pose C_i = T_cam_target; its output cam2gripper is our eye-in-hand X = T_flange_cam.
// OpenCV forms motions over all pairs i < j, as A = inv(G_j) G_i and B = C_j inv(C_i) (the inverses
// of our A_ij, B_ij; docs/conventions.md "Motions").
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "bench/opencv_pose.h"
#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/simulation.h"

namespace handeye {
namespace {

struct ReferenceRun {
  const char* name;
  unsigned seed;
  int stops;
  double max_tilt_deg;  // flange orientation spread: relative rotations up to about twice this
};

// Moderate noise (the realistic cell of docs/conventions.md "Simulation scenarios"). Tilts up to
// 40° keep every relative rotation under 120°, where OpenCV's rot2quat takes its trace > 0 branch
// (q0 > 0 for both sides of every motion); the wide run reaches past 120° (its other branches) but
// stays under 150°, well away from the near-180° motions where OpenCV 4.6's sign handling fails.
constexpr ReferenceRun kRuns[] = {
    {"eye_in_hand_8_stops", 101u, 8, 40.0},
    {"eye_in_hand_10_stops", 202u, 10, 40.0},
    {"eye_in_hand_12_stops", 303u, 12, 40.0},
    {"eye_in_hand_12_stops_wide", 404u, 12, 85.0},
};

RunScenario ScenarioFor(const ReferenceRun& run) {
  RunScenario scenario;
  scenario.configuration = Configuration::kEyeInHand;
  scenario.stops = run.stops;
  scenario.max_tilt_deg = run.max_tilt_deg;
  scenario.translation_range_m = 0.15;
  scenario.camera_rotation_noise_deg = 0.1;
  scenario.camera_translation_noise_m = 0.5e-3;
  scenario.robot_rotation_noise_deg = 0.02;
  scenario.robot_translation_noise_m = 0.2e-3;
  return scenario;
}

constexpr std::pair<const char*, cv::HandEyeCalibrationMethod> kMethods[] = {
    {"TSAI", cv::CALIB_HAND_EYE_TSAI},
    {"PARK", cv::CALIB_HAND_EYE_PARK},
    {"HORAUD", cv::CALIB_HAND_EYE_HORAUD},
    {"ANDREFF", cv::CALIB_HAND_EYE_ANDREFF},
    {"DANIILIDIS", cv::CALIB_HAND_EYE_DANIILIDIS},
};

// A 4x4 row-major matrix as a JSON array of 16 numbers, full double precision.
std::string MatrixJson(const Eigen::Matrix4d& M) {
  std::string out = "[";
  char buffer[40];
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buffer, sizeof buffer, "%.17g", M(r, c));
      out += buffer;
      if (r != 3 || c != 3) out += ", ";
    }
  }
  return out + "]";
}

Eigen::Matrix4d FromOpenCv(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) M(r, c) = R.at<double>(r, c);
    M(r, 3) = t.at<double>(r, 0);
  }
  return M;
}

// Largest rotation angle over all pairs i < j, robot and camera side, degrees.
double MaxRelativeRotationDeg(const std::vector<PosePair>& pairs) {
  double largest = 0.0;
  for (const Motion& m : FormMotions(pairs, Configuration::kEyeInHand, Pairing::kAll)) {
    largest = std::max({largest, RotationAngle(m.A.linear()), RotationAngle(m.B.linear())});
  }
  return RadToDeg(largest);
}

std::string RunJson(const ReferenceRun& run) {
  Rng rng(run.seed);
  const RunScenario scenario = ScenarioFor(run);
  const SimulatedRun simulated = SimulateRun(scenario, rng);

  std::vector<cv::Mat> R_gripper2base, t_gripper2base, R_target2cam, t_target2cam;
  std::string robot = "[\n", camera = "[\n";
  for (std::size_t i = 0; i < simulated.pairs.size(); ++i) {
    const PosePair& pair = simulated.pairs[i];
    R_gripper2base.push_back(RotationMat(pair.T_base_flange));
    t_gripper2base.push_back(TranslationMat(pair.T_base_flange));
    R_target2cam.push_back(RotationMat(pair.T_cam_target));
    t_target2cam.push_back(TranslationMat(pair.T_cam_target));
    const char* separator = i + 1 < simulated.pairs.size() ? ",\n" : "\n";
    robot += "        " + MatrixJson(pair.T_base_flange.matrix()) + separator;
    camera += "        " + MatrixJson(pair.T_cam_target.matrix()) + separator;
  }
  robot += "      ]";
  camera += "      ]";

  std::string opencv = "{\n";
  for (std::size_t k = 0; k < std::size(kMethods); ++k) {
    cv::Mat R, t;
    cv::calibrateHandEye(R_gripper2base, t_gripper2base, R_target2cam, t_target2cam, R, t,
                         kMethods[k].second);
    opencv += std::string("        \"") + kMethods[k].first +
              "\": " + MatrixJson(FromOpenCv(R, t)) + (k + 1 < std::size(kMethods) ? ",\n" : "\n");
  }
  opencv += "      }";

  char header[512];
  std::snprintf(header, sizeof header,
                "    {\n      \"name\": \"%s\",\n      \"seed\": %u,\n      \"stops\": %d,\n"
                "      \"configuration\": \"eye_in_hand\",\n"
                "      \"noise\": {\"camera_rotation_deg\": %g, \"camera_translation_m\": %g, "
                "\"robot_rotation_deg\": %g, \"robot_translation_m\": %g},\n"
                "      \"max_relative_rotation_deg\": %.3f,\n",
                run.name, run.seed, run.stops, scenario.camera_rotation_noise_deg,
                scenario.camera_translation_noise_m, scenario.robot_rotation_noise_deg,
                scenario.robot_translation_noise_m, MaxRelativeRotationDeg(simulated.pairs));
  return std::string(header) + "      \"ground_truth_X\": " + MatrixJson(simulated.X.matrix()) +
         ",\n      \"robot_T_base_flange\": " + robot +
         ",\n      \"camera_T_cam_target\": " + camera + ",\n      \"opencv_X\": " + opencv +
         "\n    }";
}

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.json\n", argv[0]);
    return EXIT_FAILURE;
  }
  std::string json = "{\n  \"generator\": \"bench/opencv_reference.cc\",\n";
  json += "  \"opencv_version\": \"" + cv::getVersionString() + "\",\n";
  json +=
      "  \"matrices\": \"4x4 row-major; robot = T_base_flange (gripper2base), camera = "
      "T_cam_target (target2cam), X = T_flange_cam (cam2gripper), metres\",\n";
  json += "  \"runs\": [\n";
  for (std::size_t i = 0; i < std::size(handeye::kRuns); ++i) {
    json += handeye::RunJson(handeye::kRuns[i]);
    json += i + 1 < std::size(handeye::kRuns) ? ",\n" : "\n";
  }
  json += "  ]\n}\n";
  std::FILE* out = std::fopen(argv[1], "w");
  if (out == nullptr) {
    std::perror(argv[1]);
    return EXIT_FAILURE;
  }
  const bool written = std::fputs(json.c_str(), out) >= 0;
  if (std::fclose(out) != 0 || !written) {
    std::perror(argv[1]);
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
