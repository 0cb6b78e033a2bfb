// The source paper's simulation experiments (docs/conventions.md "Simulation scenarios"), run
// against this project's solvers: what `handeye simulate paper` calls. Writes one CSV per
// experiment and one SVG plot per experiment and error kind, and prints a summary table.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace handeye {

struct PaperExperimentOptions {
  int trials = 200;        // simulated data sets per cell (the reproduction uses 200)
  std::uint64_t seed = 1;  // same seed, same numbers
  std::string out_dir = "paper";
};

// Statistics of one method in one cell (one x value of one experiment), over the trials in which
// the method succeeded. Errors are relative: ||R̂ - R||_F / ||R||_F and ||t̂ - t|| / ||t||.
struct PaperCellStats {
  std::string experiment;  // "noise_free", "noise_sweep", "count_sweep"
  double x = 0.0;          // motion count N, or noise level d for the noise sweep
  std::string method;      // "idq_linf", "idq_l2", "cdq", "lcm_tsai"
  int trials = 0;
  int failures = 0;  // trials in which the method returned an error or a non-finite X
  double rotation_median = 0.0;
  double rotation_mean = 0.0;
  double translation_median = 0.0;
  double translation_mean = 0.0;
};

// Runs the three experiments in memory (no I/O): noise-free for N = 2..10; noise sweep d = 1..10 at
// N = 10; count sweep N = 2..10 at d = 4. Every method sees the same motions within a trial, and
// trial k of every cell of an experiment uses the same random stream (common random numbers).
std::vector<PaperCellStats> ComputePaperExperiments(int trials, std::uint64_t seed);

// Runs the experiments, writes noise_free.csv, noise_sweep.csv, count_sweep.csv and
// <experiment>_{rotation,translation}.svg into options.out_dir (created if missing), and prints a
// short summary table to `log`. Returns 0 on success, non-zero (with a message on `log`) on an
// invalid option or an I/O failure.
int RunPaperExperiments(const PaperExperimentOptions& options, std::ostream& log);

}  // namespace handeye
