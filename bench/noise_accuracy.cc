// bench/accuracy, issue-13 section: the cells of NoiseModelScenarios (solver/simulation.h) solved
// as served (noise model estimated), with the fixed default model (the refinement before issue
// 13), with the true σ's fixed (the oracle), and by OpenCV's methods. Per method: RMS error of X
// over the Cramér–Rao bound of the true noise, RMS over trials of error / reported σ (totals), and
// the refinement's time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench/accuracy_methods.h"
#include "solver/calibrate.h"
#include "solver/refine.h"
#include "solver/simulation.h"

namespace handeye {
namespace {

struct Served {
  std::string name;
  RefineOptions refinement;
};

struct Tally {
  double rot2 = 0, trans2 = 0, z_rot2 = 0, z_trans2 = 0, ms = 0;
  int n = 0, with_sigma = 0;
  void Add(const Pose& X, const Pose& truth) {
    rot2 += std::pow(RotationDistance(X.linear(), truth.linear()), 2);
    trans2 += (X.translation() - truth.translation()).squaredNorm();
    ++n;
  }
};

std::vector<Served> ServedVariants(const NoiseModel& truth) {
  std::vector<Served> out(3);
  out[0].name = "served (noise auto)";
  out[1].name = "fixed default model (before)";
  out[1].refinement.estimate_noise = false;
  out[2].name = "true sigmas fixed (oracle)";
  out[2].refinement.noise = truth;
  out[2].refinement.noise_fixed.fill(true);
  return out;
}

void PrintRow(const std::string& name, const Tally& t, double crb_rot, double crb_trans) {
  if (t.n == 0) {
    std::printf("| %s | failed | failed | | | |\n", name.c_str());
    return;
  }
  std::printf("| %s | %.2f | %.2f |", name.c_str(), std::sqrt(t.rot2 / t.n) / crb_rot,
              std::sqrt(t.trans2 / t.n) / crb_trans);
  if (t.with_sigma > 0) {
    std::printf(" %.2f | %.2f | %.2f |\n", std::sqrt(t.z_rot2 / t.with_sigma),
                std::sqrt(t.z_trans2 / t.with_sigma), t.ms / t.n);
  } else {
    std::printf(" | | |\n");
  }
}

// The refinement's time with the noise estimated over the fixed default model's (before issue 13),
// interleaved on the same runs of the realistic cell; best of three per run, summed.
void PrintCost(int stops, int runs) {
  double auto_ms = 0, fixed_ms = 0;
  for (int run_index = 0; run_index < runs; ++run_index) {
    Rng rng(140000 + static_cast<unsigned>(run_index));
    const SimulatedRun run = SimulateRun(NoiseModelScenarios(stops)[0].run, rng);
    CalibrationOptions options;
    options.refine = false;
    const Result<Calibration> start = Calibrate(run.pairs, options);
    if (!start) continue;
    RefineOptions fixed;
    fixed.estimate_noise = false;
    double best_auto = 1e9, best_fixed = 1e9;
    for (int repeat = 0; repeat < 3; ++repeat) {
      const Result<Refinement> a =
          Refine(run.pairs, Configuration::kEyeInHand, start->estimate.X, start->Y);
      const Result<Refinement> f =
          Refine(run.pairs, Configuration::kEyeInHand, start->estimate.X, start->Y, fixed);
      if (a) best_auto = std::min(best_auto, a->duration_ms);
      if (f) best_fixed = std::min(best_fixed, f->duration_ms);
    }
    auto_ms += best_auto;
    fixed_ms += best_fixed;
  }
  std::printf("| %d | %.2f | %.2f | %.2f |\n", stops, auto_ms / runs, fixed_ms / runs,
              auto_ms / fixed_ms);
}

}  // namespace

void RunNoiseModelScenarios(int trials) {
  std::printf(
      "\n## Refinement cost, realistic cell (ms per refinement, best of 3, mean over 10 runs)\n\n"
      "| stops | noise estimated | fixed default model | ratio |\n|---:|---:|---:|---:|\n");
  PrintCost(15, 10);
  PrintCost(60, 10);
  const std::vector<MethodEntry> opencv = OpenCvMethods();
  for (const NamedScenario& scenario : NoiseModelScenarios()) {
    const NoiseModel truth = ScenarioNoise(scenario.run);
    const std::vector<Served> served = ServedVariants(truth);
    std::vector<Tally> ours(served.size()), theirs(opencv.size());
    NoiseModel estimated_sum{0, 0, 0, 0, 0};
    double crb_rot2 = 0, crb_trans2 = 0;
    for (int trial = 0; trial < trials; ++trial) {
      Rng rng(130000 + static_cast<unsigned>(trial));
      const SimulatedRun run = SimulateRun(scenario.run, rng);
      const Configuration configuration = scenario.run.configuration;
      const PoseUncertainty crb = CramerRaoBound(run.pairs, configuration, run.X, run.Y, truth);
      crb_rot2 += std::pow(crb.rotation_total_rad(), 2);
      crb_trans2 += std::pow(crb.translation_total_m(), 2);
      for (std::size_t m = 0; m < served.size(); ++m) {
        CalibrationOptions options;
        options.configuration = configuration;
        options.refinement = served[m].refinement;
        const Result<Calibration> c = Calibrate(run.pairs, options);
        if (!c || !c->refinement || !c->refinement->uncertainty) continue;
        Tally& t = ours[m];
        t.Add(c->estimate.X, run.X);
        const PoseUncertainty& u = *c->refinement->uncertainty;
        t.z_rot2 += std::pow(RotationDistance(c->estimate.X.linear(), run.X.linear()), 2) /
                    std::pow(u.rotation_total_rad(), 2);
        t.z_trans2 += (c->estimate.X.translation() - run.X.translation()).squaredNorm() /
                      std::pow(u.translation_total_m(), 2);
        ++t.with_sigma;
        t.ms += c->refinement->duration_ms;
        if (m == 0) {
          const NoiseModel& e = c->refinement->noise.model;
          estimated_sum.camera_rotation_deg += e.camera_rotation_deg;
          estimated_sum.camera_translation_m += e.camera_translation_m;
          estimated_sum.camera_translation_depth_m += e.camera_translation_depth_m;
          estimated_sum.robot_rotation_deg += e.robot_rotation_deg;
          estimated_sum.robot_translation_m += e.robot_translation_m;
        }
      }
      for (std::size_t m = 0; m < opencv.size(); ++m) {
        Pose X;
        if (opencv[m].solve(run.pairs, configuration, &X)) theirs[m].Add(X, run.X);
      }
    }
    const double crb_rot = std::sqrt(crb_rot2 / trials), crb_trans = std::sqrt(crb_trans2 / trials);
    std::printf("\n## %s: %d trials, CRB %.4f deg / %.3f mm (RMS)\n\n", scenario.name.c_str(),
                trials, RadToDeg(crb_rot), 1e3 * crb_trans);
    std::printf(
        "| method | rotation / CRB | translation / CRB | RMS err/σ rotation | RMS err/σ "
        "translation | refinement (ms) |\n|---|---:|---:|---:|---:|---:|\n");
    for (std::size_t m = 0; m < served.size(); ++m) {
      PrintRow(served[m].name, ours[m], crb_rot, crb_trans);
    }
    for (std::size_t m = 0; m < opencv.size(); ++m) {
      PrintRow(opencv[m].name, theirs[m], crb_rot, crb_trans);
    }
    const int n = std::max(ours[0].n, 1);
    std::printf(
        "\nmean estimated σ: camera %.3f deg, %.3f mm lateral, %.3f mm depth; robot %.3f deg, "
        "%.3f mm (true: camera %.3f deg, %.3f / %.3f mm; robot %.3f deg, %.3f mm)\n",
        estimated_sum.camera_rotation_deg / n, 1e3 * estimated_sum.camera_translation_m / n,
        1e3 * estimated_sum.camera_translation_depth_m / n, estimated_sum.robot_rotation_deg / n,
        1e3 * estimated_sum.robot_translation_m / n, truth.camera_rotation_deg,
        1e3 * truth.camera_translation_m, 1e3 * truth.camera_translation_depth_m,
        truth.robot_rotation_deg, 1e3 * truth.robot_translation_m);
    if (ours[1].n > 0 && ours[0].n > 0) {
      std::printf("refinement time, served / before: %.2f\n",
                  (ours[0].ms / ours[0].n) / (ours[1].ms / ours[1].n));
    }
    std::fflush(stdout);
  }
}

}  // namespace handeye
