#include "tools/scara_experiment.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <system_error>

#include "solver/calibrate.h"
#include "solver/scara_simulation.h"
#include "tools/experiment_output.h"
#include "tools/svg_plot.h"

namespace handeye {
namespace {

constexpr int kStopCounts[] = {5, 8, 10, 15, 20, 30};
constexpr const char* kConstraints[] = {"x", "y", "none"};

// The simulated cell's axis (solver/scara_simulation.h: the flange z points down): k_X = +z in
// X's parent frame, k_Y = -z in Y's, in both configurations.
const Eigen::Vector3d kAxisX(0, 0, 1), kAxisY(0, 0, -1);

Rng TrialRng(std::uint64_t seed, int configuration, int stops, int trial) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(configuration), static_cast<std::uint32_t>(stops),
                    static_cast<std::uint32_t>(trial)};
  return Rng(seq);
}

ScaraCell RunCell(Configuration configuration, const std::string& constraint, int stops, int trials,
                  std::uint64_t seed) {
  ScaraCell cell;
  cell.configuration = configuration == Configuration::kEyeInHand ? "eye_in_hand" : "eye_to_hand";
  cell.constraint = constraint;
  cell.stops = stops;
  cell.trials = trials;
  double rotation2 = 0, translation2 = 0, rotation_bound2 = 0, translation_bound2 = 0;
  int solved = 0;
  for (int trial = 0; trial < trials; ++trial) {
    // The same cells for every constraint (common random numbers).
    Rng rng = TrialRng(seed, static_cast<int>(configuration), stops, trial);
    const SimulatedRun run = SimulateScaraRun(RealisticScaraScenario(configuration, stops), rng);
    CalibrationOptions options;
    options.configuration = configuration;
    FixedAxisTranslation fixed{false, kAxisX};
    if (constraint == "x") {
      options.axis_constraint = {AxisConstraint::Kind::kXAlongAxis,
                                 kAxisX.dot(run.X.translation())};
    } else if (constraint == "y") {
      options.axis_constraint = {AxisConstraint::Kind::kYAlongAxis,
                                 kAxisY.dot(run.Y.translation())};
      fixed = {true, kAxisY};
    }
    const Result<Calibration> c = Calibrate(run.pairs, options);
    if (!c.ok() || !c->refinement) {
      ++cell.failures;
      continue;
    }
    ++solved;
    Eigen::Vector3d dt = c->estimate.X.translation() - run.X.translation();
    if (constraint == "none") dt -= dt.dot(kAxisX) * kAxisX;  // only what the data determine
    rotation2 += std::pow(RotationDistance(c->estimate.X.linear(), run.X.linear()), 2);
    translation2 += dt.squaredNorm();
    const PoseUncertainty bound =
        CramerRaoBound(run.pairs, configuration, run.X, run.Y, NoiseModel{}, fixed);
    rotation_bound2 += bound.covariance.block<3, 3>(0, 0).trace();
    translation_bound2 += bound.covariance.block<3, 3>(3, 3).trace();
  }
  if (solved > 0) {
    const double n = solved;
    cell.rotation_rms_deg = RadToDeg(std::sqrt(rotation2 / n));
    cell.translation_rms_mm = 1e3 * std::sqrt(translation2 / n);
    cell.rotation_bound_deg = RadToDeg(std::sqrt(rotation_bound2 / n));
    cell.translation_bound_mm = 1e3 * std::sqrt(translation_bound2 / n);
  }
  return cell;
}

std::string Number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

LinePlot PlotFor(const std::vector<ScaraCell>& cells, bool rotation, int trials) {
  LinePlot plot;
  plot.title = std::string("SCARA cell, constraint on X: ") +
               (rotation ? "rotation" : "translation") + " error of the served X (RMS of " +
               std::to_string(trials) + " trials) and the Cramér–Rao bound";
  plot.x_label = "stops";
  plot.y_label = rotation ? "RMS rotation error (°)" : "RMS translation error (mm)";
  for (const char* configuration : {"eye_in_hand", "eye_to_hand"}) {
    for (const bool bound : {false, true}) {
      PlotSeries series;
      series.label = std::string(configuration) + (bound ? ", bound" : ", refined");
      for (const ScaraCell& c : cells) {
        if (c.configuration != configuration || c.constraint != "x") continue;
        series.x.push_back(c.stops);
        series.y.push_back(rotation ? (bound ? c.rotation_bound_deg : c.rotation_rms_deg)
                                    : (bound ? c.translation_bound_mm : c.translation_rms_mm));
      }
      plot.series.push_back(std::move(series));
    }
  }
  return plot;
}

bool WriteFile(const std::filesystem::path& path, const std::string& text, std::ostream& log) {
  std::ofstream file(path, std::ios::binary);
  file << text;
  file.close();
  if (!file) log << "error: cannot write " << path.string() << "\n";
  return static_cast<bool>(file);
}

}  // namespace

std::vector<ScaraCell> ComputeScaraExperiment(int trials, std::uint64_t seed) {
  std::vector<ScaraCell> cells;
  for (const Configuration configuration : {Configuration::kEyeInHand, Configuration::kEyeToHand}) {
    for (const char* constraint : kConstraints) {
      for (const int stops : kStopCounts) {
        cells.push_back(RunCell(configuration, constraint, stops, trials, seed));
      }
    }
  }
  return cells;
}

int RunScaraExperiment(const ScaraExperimentOptions& options, std::ostream& log) {
  if (const std::optional<int> refused = PrepareExperiment(options.trials, options.out_dir, log)) {
    return *refused;
  }
  const std::filesystem::path dir(options.out_dir);
  const std::vector<ScaraCell> cells = ComputeScaraExperiment(options.trials, options.seed);
  std::string csv =
      "configuration,constraint,stops,trials,failures,rotation_rms_deg,rotation_bound_deg,"
      "translation_rms_mm,translation_bound_mm\n";
  log << "SCARA cells (camera 0.1°/0.5 mm, robot 0.02°/0.2 mm), " << options.trials
      << " trials, seed " << options.seed << "; RMS error / Cramér–Rao bound\n";
  log << "configuration  constraint  stops  rotation (bound)            translation (bound)\n";
  for (const ScaraCell& c : cells) {
    csv += c.configuration + "," + c.constraint + "," + std::to_string(c.stops) + "," +
           std::to_string(c.trials) + "," + std::to_string(c.failures) + "," +
           Number(c.rotation_rms_deg) + "," + Number(c.rotation_bound_deg) + "," +
           Number(c.translation_rms_mm) + "," + Number(c.translation_bound_mm) + "\n";
    char line[200];
    std::snprintf(line, sizeof line,
                  "%-13s  %-10s  %5d  %.3f° (%.3f°) = %.2f  %.3f mm (%.3f) = %.2f%s\n",
                  c.configuration.c_str(), c.constraint.c_str(), c.stops, c.rotation_rms_deg,
                  c.rotation_bound_deg, c.rotation_rms_deg / c.rotation_bound_deg,
                  c.translation_rms_mm, c.translation_bound_mm,
                  c.translation_rms_mm / c.translation_bound_mm, c.failures ? " (failures)" : "");
    log << line;
  }
  if (!WriteFile(dir / "scara.csv", csv, log)) return 1;
  for (const bool rotation : {true, false}) {
    const LinePlot plot = PlotFor(cells, rotation, options.trials);
    if (!WriteFile(dir / (rotation ? "scara_rotation.svg" : "scara_translation.svg"), plot.ToSvg(),
                   log)) {
      return 1;
    }
  }
  log << "Wrote scara.csv and 2 SVG plots to " << dir.string() << "\n";
  return 0;
}

}  // namespace handeye
