// `handeye simulate scara` (issue 14): four-axis (SCARA) cells, eye-in-hand and eye-to-hand, the
// realistic noise of docs/conventions.md "Simulation scenarios", stop counts from 5 to 30. For each
// the served (refined) X's RMS error against the Cramér–Rao bound of the same problem, with a
// constraint on X, on Y, and without (then only the part of X the data determine: the rotation and
// the translation orthogonal to the axis). Writes scara.csv and two SVG plots, prints a summary.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace handeye {

struct ScaraExperimentOptions {
  int trials = 100;
  std::uint64_t seed = 1;
  std::string out_dir = "scara";
};

// One (configuration, constraint, stop count) cell: RMS over the trials, degrees and millimetres.
struct ScaraCell {
  std::string configuration;  // "eye_in_hand" | "eye_to_hand"
  std::string constraint;     // "x", "y" or "none"
  int stops = 0;
  int trials = 0;
  int failures = 0;
  double rotation_rms_deg = 0.0;
  double translation_rms_mm = 0.0;
  double rotation_bound_deg = 0.0;  // sqrt of the mean trace of the bound's rotation block
  double translation_bound_mm = 0.0;
};

// The cells, in memory (no I/O); same seed, same numbers.
std::vector<ScaraCell> ComputeScaraExperiment(int trials, std::uint64_t seed);

// Runs it, writes scara.csv, scara_rotation.svg and scara_translation.svg into options.out_dir and
// prints a table to `log`. 0 on success, 2 on a bad option, 1 on an I/O failure.
int RunScaraExperiment(const ScaraExperimentOptions& options, std::ostream& log);

}  // namespace handeye
