// bench/accuracy (issue 5): on identical simulated data sets, each method's RMS rotation and
// translation error of X as a ratio to the Cramér–Rao bound of the same scenario (the RMS of the
// per-trial bounds, solver/refine.h CramerRaoBound), and its mean solve time. Our methods (IDQ-L∞,
// IDQ-L2, CDQ, Tsai–Lenz, Park–Martin, and the refinement in both forms) and, when OpenCV was found
// at build time, OpenCV's five calibrateHandEye methods.
//
//   build/bench/accuracy [trials=100] [all|noise]
//
// First the noise-model scenarios of issue 13 (bench/noise_accuracy.cc; `noise`: only those), then:
//
// Scenarios (noise σ per axis, robot / camera):
// - paper:     the paper's noise on one side only (camera 0.01° / 0.02 mm, d = 1), 11 stops; its
//              protocol draws motions, this is the closest absolute-pose analogue (robot σ ≈ 0).
// - realistic: eye-in-hand, 15 stops, camera 0.1° / 0.5 mm, robot 0.02° / 0.2 mm.
// - corrupted: the same with 20 % of the stops' camera poses off by 5° / 20 mm (ratio to the clean
//              bound).
// - eth-180:   eye-to-hand, realistic noise, flange tilts up to 150° (relative rotations near
// 180°).
// - N stops:   realistic noise, eye-in-hand, 3, 5, 30 and 100 stops.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "bench/accuracy_methods.h"
#include "solver/calibrate.h"
#include "solver/refine.h"
#include "solver/simulation.h"

namespace handeye {
namespace {

struct Scenario {
  std::string name;
  RunScenario run;
  int corrupted = 0;  // stops whose camera pose is off by 5° / 20 mm
};

RunScenario Noisy(Configuration configuration, int stops) {
  return RealisticCellScenario(configuration, stops);
}

std::vector<Scenario> Scenarios() {
  std::vector<Scenario> out;
  RunScenario paper;
  paper.stops = 11;
  paper.camera_rotation_noise_deg = 0.01;
  paper.camera_translation_noise_m = 0.02e-3;
  paper.robot_rotation_noise_deg = 1e-7;
  paper.robot_translation_noise_m = 1e-10;
  out.push_back({"paper (d=1, 11 stops)", paper, 0});
  out.push_back({"realistic EiH 15", Noisy(Configuration::kEyeInHand, 15), 0});
  out.push_back({"realistic + 20% corrupted", Noisy(Configuration::kEyeInHand, 15), 3});
  RunScenario wide = Noisy(Configuration::kEyeToHand, 15);
  wide.max_tilt_deg = 150.0;
  out.push_back({"eye-to-hand near 180 deg", wide, 0});
  for (int stops : {3, 5, 30, 100}) {
    out.push_back(
        {"EiH " + std::to_string(stops) + " stops", Noisy(Configuration::kEyeInHand, stops), 0});
  }
  return out;
}

void Corrupt(std::vector<PosePair>& pairs, int count, Rng& rng) {
  const int n = static_cast<int>(pairs.size());
  for (int k = 0; k < count; ++k) {
    const auto at = static_cast<std::size_t>(std::min((k * n) / count + 1, n - 1));
    pairs[at].T_cam_target =
        pairs[at].T_cam_target *
        MakePose(Eigen::AngleAxisd(DegToRad(5.0), RandomUnitVector(rng)).toRotationMatrix(),
                 0.020 * RandomUnitVector(rng));
  }
}

Solver OurMethod(Method method, TranslationNorm norm, bool refine, RefineForm form,
                 const NoiseModel* noise) {
  return [=](const std::vector<PosePair>& pairs, Configuration configuration, Pose* X) {
    CalibrationOptions options;
    options.configuration = configuration;
    options.method = method;
    options.translation_norm = norm;
    options.refine = refine;
    options.refinement.form = form;
    options.refinement.noise = *noise;
    const Result<Calibration> c = Calibrate(pairs, options);
    if (!c || (refine && !c->refinement)) return false;
    *X = c->estimate.X;
    return true;
  };
}

struct Accumulator {
  double rot2 = 0, trans2 = 0, ms = 0;
  int n = 0, failures = 0;
};

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  using namespace handeye;
  const int trials = argc > 1 ? std::max(1, std::atoi(argv[1])) : 100;
  const std::string part = argc > 2 ? argv[2] : "all";
  if (part == "noise" || part == "all") RunNoiseModelScenarios(trials);
  if (part == "noise") return 0;
  NoiseModel noise;  // set per scenario below; the solvers read it through the pointer
  std::vector<MethodEntry> methods = {
      {"IDQ-Linf", OurMethod(Method::kIdq, TranslationNorm::kLinf, false, {}, &noise)},
      {"IDQ-L2", OurMethod(Method::kIdq, TranslationNorm::kL2, false, {}, &noise)},
      {"CDQ", OurMethod(Method::kCdq, TranslationNorm::kL2, false, {}, &noise)},
      {"Tsai-Lenz", OurMethod(Method::kTsaiLenz, TranslationNorm::kL2, false, {}, &noise)},
      {"Park-Martin", OurMethod(Method::kParkMartin, TranslationNorm::kL2, false, {}, &noise)},
      {"refined (EIV)", OurMethod(Method::kIdq, TranslationNorm::kLinf, true,
                                  RefineForm::kErrorsInVariables, &noise)},
      {"refined (weighted)",
       OurMethod(Method::kIdq, TranslationNorm::kLinf, true, RefineForm::kWeightedPoses, &noise)},
  };
  for (MethodEntry& m : OpenCvMethods()) methods.push_back(std::move(m));

  for (const Scenario& scenario : Scenarios()) {
    const int n_trials = scenario.run.stops >= 100 ? std::min(trials, 20) : trials;
    noise = ScenarioNoise(scenario.run);
    std::vector<Accumulator> acc(methods.size());
    double crb_rot2 = 0, crb_trans2 = 0;
    for (int trial = 0; trial < n_trials; ++trial) {
      Rng rng(90000 + static_cast<unsigned>(trial));
      SimulatedRun run = SimulateRun(scenario.run, rng);
      const PoseUncertainty crb =
          CramerRaoBound(run.pairs, scenario.run.configuration, run.X, run.Y, noise);
      crb_rot2 += std::pow(crb.rotation_total_rad(), 2);
      crb_trans2 += std::pow(crb.translation_total_m(), 2);
      if (scenario.corrupted > 0) Corrupt(run.pairs, scenario.corrupted, rng);
      for (std::size_t m = 0; m < methods.size(); ++m) {
        Pose X;
        const auto start = std::chrono::steady_clock::now();
        const bool ok = methods[m].solve(run.pairs, scenario.run.configuration, &X);
        acc[m].ms +=
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        if (!ok) {
          ++acc[m].failures;
          continue;
        }
        acc[m].rot2 += std::pow(RotationDistance(X.linear(), run.X.linear()), 2);
        acc[m].trans2 += (X.translation() - run.X.translation()).squaredNorm();
        ++acc[m].n;
      }
    }
    const double crb_rot = std::sqrt(crb_rot2 / n_trials),
                 crb_trans = std::sqrt(crb_trans2 / n_trials);
    std::printf("\n## %s: %d trials, CRB %.4f deg / %.3f mm (RMS)\n\n", scenario.name.c_str(),
                n_trials, RadToDeg(crb_rot), 1e3 * crb_trans);
    std::printf("| method | rotation / CRB | translation / CRB | time (ms) |\n");
    std::printf("|---|---:|---:|---:|\n");
    for (std::size_t m = 0; m < methods.size(); ++m) {
      const Accumulator& a = acc[m];
      if (a.n == 0) {
        std::printf("| %s | failed | failed | %.3f |\n", methods[m].name.c_str(), a.ms / n_trials);
        continue;
      }
      std::printf("| %s | %.2f | %.2f | %.3f |%s\n", methods[m].name.c_str(),
                  std::sqrt(a.rot2 / a.n) / crb_rot, std::sqrt(a.trans2 / a.n) / crb_trans,
                  a.ms / n_trials,
                  a.failures > 0 ? (" " + std::to_string(a.failures) + " failed").c_str() : "");
    }
    std::fflush(stdout);
  }
  return 0;
}
