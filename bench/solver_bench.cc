// Solve-time benchmarks of the hand-eye methods on a realistic noisy eye-in-hand run.
//
//   build/bench/solver_bench --benchmark_min_time=0.2
//
// Every solver benchmark times SolveHandEye only: the motions are formed (once per stop count and
// pairing, cached) outside the timed loop. The "motions" counter is the number of motions solved
// and SetComplexityN(motions) lets Google Benchmark fit the growth per method and pairing.
// Baselines in the same run (forming the motions, one 4x4 symmetric eigen-decomposition, the IDQ
// stages alone) let ratios be quoted independently of the machine. Calibrate/served/{cold,warm}
// time the whole served solve after one more stop, from the closed form or warm-started.
#include <benchmark/benchmark.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "solver/calibrate.h"
#include "solver/chebyshev_lp.h"
#include "solver/idq.h"
#include "solver/motion_quaternions.h"
#include "solver/motions.h"
#include "solver/simulation.h"

namespace handeye {
namespace {

constexpr int kStopCounts[] = {10, 30, 100, 300};

RunScenario NoisyScenario(int stops) {
  return RealisticCellScenario(Configuration::kEyeInHand, stops);
}

// One fixed seeded run per stop count, so every method sees the same data.
const std::vector<PosePair>& RunFor(int stops) {
  static std::map<int, std::vector<PosePair>> cache;
  auto it = cache.find(stops);
  if (it == cache.end()) {
    Rng rng(20240601u + static_cast<unsigned>(stops));
    it = cache.emplace(stops, SimulateRun(NoisyScenario(stops), rng).pairs).first;
  }
  return it->second;
}

const std::vector<Motion>& MotionsFor(int stops, Pairing pairing) {
  static std::map<std::pair<int, Pairing>, std::vector<Motion>> cache;
  const std::pair<int, Pairing> key{stops, pairing};
  auto it = cache.find(key);
  if (it == cache.end()) {
    it = cache.emplace(key, FormMotions(RunFor(stops), Configuration::kEyeInHand, pairing)).first;
  }
  return it->second;
}

void SetMotionCounters(benchmark::State& state, std::size_t motions) {
  state.counters["motions"] = static_cast<double>(motions);
  state.SetComplexityN(static_cast<std::int64_t>(motions));
}

// state.range(0): stop count.
void BM_Solve(benchmark::State& state, Method method, TranslationNorm norm, Pairing pairing) {
  const std::vector<Motion>& motions = MotionsFor(static_cast<int>(state.range(0)), pairing);
  for (auto _ : state) {
    Result<HandEyeEstimate> estimate = SolveHandEye(motions, method, norm);
    if (!estimate) {
      state.SkipWithError(estimate.error().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(estimate);
  }
  SetMotionCounters(state, motions.size());
}

void BM_FormMotions(benchmark::State& state, Pairing pairing) {
  const std::vector<PosePair>& pairs = RunFor(static_cast<int>(state.range(0)));
  std::size_t count = 0;
  for (auto _ : state) {
    std::vector<Motion> motions = FormMotions(pairs, Configuration::kEyeInHand, pairing);
    count = motions.size();
    benchmark::DoNotOptimize(motions);
  }
  SetMotionCounters(state, count);
}

// The unit of work of the IDQ rotation step's final solve, for machine-independent ratios.
void BM_Eigen4x4(benchmark::State& state) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Random();
  A = (A.transpose() * A).eval();
  for (auto _ : state) {
    benchmark::DoNotOptimize(A);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(A);
    benchmark::DoNotOptimize(eigen.eigenvectors());
  }
}

// IDQ's stages on their own, to attribute its time: sign normalisation to dual quaternions, the
// real part (streaming QR of the stacked K and a 4x4 SVD), and the L∞ LP alone on IDQ's (LZ, c).
void BM_IdqNormalise(benchmark::State& state, Pairing pairing) {
  const std::vector<Motion>& motions = MotionsFor(static_cast<int>(state.range(0)), pairing);
  for (auto _ : state) {
    std::vector<MotionDualQuats> dual_quats = NormalisedMotionDualQuats(motions);
    benchmark::DoNotOptimize(dual_quats);
  }
  SetMotionCounters(state, motions.size());
}

void BM_IdqRealPart(benchmark::State& state, Pairing pairing) {
  const std::vector<Motion>& motions = MotionsFor(static_cast<int>(state.range(0)), pairing);
  const std::vector<MotionDualQuats> dual_quats = NormalisedMotionDualQuats(motions);
  for (auto _ : state) {
    IdqRotation rotation = IdqRealPart(dual_quats);
    benchmark::DoNotOptimize(rotation);
  }
  SetMotionCounters(state, motions.size());
}

void BM_ChebyshevLp(benchmark::State& state, Pairing pairing) {
  const std::vector<Motion>& motions = MotionsFor(static_cast<int>(state.range(0)), pairing);
  const std::vector<MotionDualQuats> dual_quats = NormalisedMotionDualQuats(motions);
  const auto [Z, LZ, c] = BuildIdqTranslationSystem(dual_quats, IdqRealPart(dual_quats).q);
  for (auto _ : state) {
    Result<ChebyshevFit> fit = SolveChebyshev(LZ, c);
    if (!fit) {
      state.SkipWithError(fit.error().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(fit);
  }
  SetMotionCounters(state, motions.size());
}

// The whole pipeline (forming, usability filter, diagnostics, solve, Y, residuals) at 30 stops.
void BM_Calibrate(benchmark::State& state, Method method, TranslationNorm norm) {
  const std::vector<PosePair>& pairs = RunFor(static_cast<int>(state.range(0)));
  CalibrationOptions options;
  options.method = method;
  options.translation_norm = norm;
  options.pairing = Pairing::kAll;
  for (auto _ : state) {
    Result<Calibration> calibration = Calibrate(pairs, options);
    if (!calibration) {
      state.SkipWithError(calibration.error().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(calibration);
  }
  SetMotionCounters(state, MotionCount(pairs.size(), Pairing::kAll));
}

// The daemon's solve after one more stop (issue 18): the served pipeline (IDQ-L∞, refinement,
// noise estimated) on a run of state.range(0) stops, cold or warm-started from the solve of all
// but the last stop (computed once, outside the timed loop). Same data, same run: the ratio of
// the two is the warm start's saving. Counters: the refinement's Ceres iterations and σ steps.
void BM_CalibrateStart(benchmark::State& state, bool warm) {
  const int stops = static_cast<int>(state.range(0));
  const std::vector<PosePair>& pairs = RunFor(stops);
  CalibrationOptions options;
  if (warm) {
    const Result<Calibration> previous =
        Calibrate(std::span<const PosePair>(pairs).first(pairs.size() - 1), options);
    if (!previous || !previous->refinement) {
      state.SkipWithError("the previous solve failed");
      return;
    }
    options.refinement.warm_start =
        WarmStart{previous->estimate.X, previous->Y, previous->refinement->noise.free_model};
  }
  Refinement last;
  for (auto _ : state) {
    Result<Calibration> calibration = Calibrate(pairs, options);
    if (!calibration || !calibration->refinement) {
      state.SkipWithError("the solve failed or was not refined");
      break;
    }
    last = *calibration->refinement;
    benchmark::DoNotOptimize(calibration);
  }
  state.counters["iterations"] = last.iterations;
  state.counters["noise_steps"] = last.noise.iterations;
  state.counters["warm_started"] = last.warm_started ? 1 : 0;
}

struct MethodCase {
  const char* name;
  Method method;
  TranslationNorm norm;
};

constexpr MethodCase kMethods[] = {
    {"idq_linf", Method::kIdq, TranslationNorm::kLinf},
    {"idq_l2", Method::kIdq, TranslationNorm::kL2},
    {"cdq", Method::kCdq, TranslationNorm::kL2},
    {"tsai", Method::kTsaiLenz, TranslationNorm::kL2},
    {"park", Method::kParkMartin, TranslationNorm::kL2},
};

constexpr std::pair<const char*, Pairing> kPairings[] = {{"all", Pairing::kAll},
                                                         {"consecutive", Pairing::kConsecutive}};

void AddStops(benchmark::internal::Benchmark* benchmark) {
  for (int stops : kStopCounts) benchmark->Arg(stops);
  benchmark->ArgName("stops")->Unit(benchmark::kMicrosecond)->Complexity(benchmark::oN);
}

void RegisterAll() {
  benchmark::RegisterBenchmark("Baseline/eigen4x4", BM_Eigen4x4)->Unit(benchmark::kMicrosecond);
  for (const auto& [pairing_name, pairing] : kPairings) {
    const std::string suffix = std::string("/") + pairing_name;
    AddStops(benchmark::RegisterBenchmark(("Baseline/form_motions" + suffix).c_str(),
                                          BM_FormMotions, pairing));
  }
  for (const MethodCase& m : kMethods) {
    for (const auto& [pairing_name, pairing] : kPairings) {
      const std::string name = std::string("Solve/") + m.name + "/" + pairing_name;
      AddStops(benchmark::RegisterBenchmark(name.c_str(), BM_Solve, m.method, m.norm, pairing));
    }
  }
  for (const auto& [pairing_name, pairing] : kPairings) {
    const std::string suffix = std::string("/") + pairing_name;
    AddStops(benchmark::RegisterBenchmark(("IdqStage/normalise" + suffix).c_str(), BM_IdqNormalise,
                                          pairing));
    AddStops(benchmark::RegisterBenchmark(("IdqStage/real_part" + suffix).c_str(), BM_IdqRealPart,
                                          pairing));
    AddStops(benchmark::RegisterBenchmark(("IdqStage/chebyshev_lp" + suffix).c_str(),
                                          BM_ChebyshevLp, pairing));
  }
  benchmark::RegisterBenchmark("Calibrate/idq_linf/all", BM_Calibrate, Method::kIdq,
                               TranslationNorm::kLinf)
      ->Arg(30)
      ->ArgName("stops")
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Calibrate/idq_l2/all", BM_Calibrate, Method::kIdq,
                               TranslationNorm::kL2)
      ->Arg(30)
      ->ArgName("stops")
      ->Unit(benchmark::kMicrosecond);
  for (const auto& [name, warm] :
       {std::pair{"Calibrate/served/cold", false}, std::pair{"Calibrate/served/warm", true}}) {
    benchmark::RegisterBenchmark(name, BM_CalibrateStart, warm)
        ->Arg(30)
        ->Arg(300)
        ->Arg(5000)
        ->ArgName("stops")
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace
}  // namespace handeye

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return EXIT_FAILURE;
  handeye::RegisterAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return EXIT_SUCCESS;
}
