#include "tools/paper_experiments.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <optional>
#include <ostream>
#include <system_error>

#include "solver/calibrate.h"
#include "solver/hand_eye.h"
#include "solver/simulation.h"
#include "tools/experiment_output.h"
#include "tools/svg_plot.h"

namespace handeye {
namespace {

struct MethodSpec {
  const char* key;
  const char* label;
  Method method;
  TranslationNorm norm;
};

constexpr MethodSpec kMethods[] = {
    {"idq_linf", "IDQ-L∞ (paper)", Method::kIdq, TranslationNorm::kLinf},
    {"idq_l2", "IDQ-L2", Method::kIdq, TranslationNorm::kL2},
    {"cdq", "CDQ (Daniilidis)", Method::kCdq, TranslationNorm::kL2},
    {"lcm_tsai", "LCM (Tsai–Lenz)", Method::kTsaiLenz, TranslationNorm::kL2},
};
constexpr int kMethodCount = static_cast<int>(std::size(kMethods));

struct ExperimentSpec {
  const char* name;
  const char* title;
  const char* x_label;
  const char* x_column;  // short name of x in the summary table
  bool x_is_noise;       // x is d (motion count fixed) or N (noise fixed)
  int fixed_count;
  double fixed_noise;
  int x_first;
  int x_last;
};

constexpr ExperimentSpec kExperiments[] = {
    {"noise_free", "Noise-free", "number of motions N", "N", false, 0, 0.0, 2, 10},
    {"noise_sweep", "Noise sweep, N = 10",
     "noise level d (rotation σ = 0.01·d°, translation σ = 0.02·d mm)", "d", true, 10, 0.0, 1, 10},
    {"count_sweep", "Motion-count sweep, d = 4", "number of motions N", "N", false, 0, 4.0, 2, 10},
};

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

double Mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

std::string Sci(double v, int digits = 2) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.*e", digits, v);
  return buffer;
}

std::string Plain(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%g", v);
  return buffer;
}

// A random stream per (seed, experiment, trial): independent of x, so every cell of an
// experiment sees the same underlying motions and noise draws (scaled by d, truncated at N).
Rng TrialRng(std::uint64_t seed, int experiment, int trial) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(experiment), static_cast<std::uint32_t>(trial)};
  return Rng(seq);
}

bool WriteFile(const std::filesystem::path& path, const std::string& text, std::ostream& log) {
  std::ofstream file(path, std::ios::binary);
  file << text;
  file.close();
  if (!file) {
    log << "error: cannot write " << path.string() << "\n";
    return false;
  }
  return true;
}

std::string CsvFor(const std::vector<PaperCellStats>& cells, const std::string& experiment) {
  std::string csv =
      "experiment,x,method,rotation_median,rotation_mean,translation_median,translation_mean,"
      "failures,trials\n";
  for (const PaperCellStats& c : cells) {
    if (c.experiment != experiment) continue;
    csv += c.experiment + "," + Plain(c.x) + "," + c.method + "," + Sci(c.rotation_median, 6) +
           "," + Sci(c.rotation_mean, 6) + "," + Sci(c.translation_median, 6) + "," +
           Sci(c.translation_mean, 6) + "," + std::to_string(c.failures) + "," +
           std::to_string(c.trials) + "\n";
  }
  return csv;
}

LinePlot PlotFor(const std::vector<PaperCellStats>& cells, const ExperimentSpec& spec,
                 bool rotation, int trials) {
  LinePlot plot;
  plot.title = std::string(spec.title) + ": " + (rotation ? "rotation" : "translation") +
               " error (median of " + std::to_string(trials) + " trials)";
  plot.x_label = spec.x_label;
  plot.y_label = rotation ? "‖R_est − R‖_F / ‖R‖_F" : "‖t_est − t‖ / ‖t‖";
  for (const MethodSpec& m : kMethods) {
    PlotSeries series;
    series.label = m.label;
    for (const PaperCellStats& c : cells) {
      if (c.experiment != spec.name || c.method != m.key) continue;
      series.x.push_back(c.x);
      series.y.push_back(rotation ? c.rotation_median : c.translation_median);
    }
    plot.series.push_back(std::move(series));
  }
  return plot;
}

void PrintSummary(const std::vector<PaperCellStats>& cells, const ExperimentSpec& spec, int trials,
                  std::ostream& log) {
  log << spec.title << " — median relative error, rotation / translation (" << trials
      << " trials)\n";
  char line[256];
  std::snprintf(line, sizeof(line), "%4s", spec.x_column);
  log << line;
  for (const MethodSpec& m : kMethods) {
    std::snprintf(line, sizeof(line), "  %-19s", m.key);
    log << line;
  }
  log << "\n";
  for (int x = spec.x_first; x <= spec.x_last; ++x) {
    std::snprintf(line, sizeof(line), "%4d", x);
    log << line;
    int failures = 0;
    for (const MethodSpec& m : kMethods) {
      for (const PaperCellStats& c : cells) {
        if (c.experiment != spec.name || c.method != m.key || c.x != x) continue;
        log << "  " << Sci(c.rotation_median) << " / " << Sci(c.translation_median);
        failures += c.failures;
      }
    }
    if (failures > 0) log << "  (" << failures << " failed solves)";
    log << "\n";
  }
  log << "\n";
}

}  // namespace

std::vector<PaperCellStats> ComputePaperExperiments(int trials, std::uint64_t seed) {
  std::vector<PaperCellStats> cells;
  for (int e = 0; e < static_cast<int>(std::size(kExperiments)); ++e) {
    const ExperimentSpec& spec = kExperiments[e];
    for (int x = spec.x_first; x <= spec.x_last; ++x) {
      const int count = spec.x_is_noise ? spec.fixed_count : x;
      const double noise = spec.x_is_noise ? static_cast<double>(x) : spec.fixed_noise;
      std::vector<double> rotation[kMethodCount], translation[kMethodCount];
      int failures[kMethodCount] = {};
      for (int trial = 0; trial < trials; ++trial) {
        Rng rng = TrialRng(seed, e, trial);
        const PaperMotions sim = SimulatePaperMotions(count, noise, rng);
        const Eigen::Matrix3d& R = sim.X.linear();
        const Eigen::Vector3d& t = sim.X.translation();
        for (int k = 0; k < kMethodCount; ++k) {
          const Result<HandEyeEstimate> estimate =
              SolveHandEye(sim.motions, kMethods[k].method, kMethods[k].norm);
          if (!estimate.ok()) {
            ++failures[k];
            continue;
          }
          const double dr = (estimate->X.linear() - R).norm() / R.norm();
          const double dt = (estimate->X.translation() - t).norm() / t.norm();
          if (!std::isfinite(dr) || !std::isfinite(dt)) {
            ++failures[k];
            continue;
          }
          rotation[k].push_back(dr);
          translation[k].push_back(dt);
        }
      }
      for (int k = 0; k < kMethodCount; ++k) {
        PaperCellStats c;
        c.experiment = spec.name;
        c.x = x;
        c.method = kMethods[k].key;
        c.trials = trials;
        c.failures = failures[k];
        c.rotation_median = Median(rotation[k]);
        c.rotation_mean = Mean(rotation[k]);
        c.translation_median = Median(translation[k]);
        c.translation_mean = Mean(translation[k]);
        cells.push_back(std::move(c));
      }
    }
  }
  return cells;
}

int RunPaperExperiments(const PaperExperimentOptions& options, std::ostream& log) {
  if (const std::optional<int> refused = PrepareExperiment(options.trials, options.out_dir, log)) {
    return *refused;
  }
  const std::filesystem::path dir(options.out_dir);
  const std::vector<PaperCellStats> cells = ComputePaperExperiments(options.trials, options.seed);

  log << "Paper simulation protocol (docs/conventions.md, Simulation scenarios), seed "
      << options.seed << "\n\n";
  for (const ExperimentSpec& spec : kExperiments) {
    PrintSummary(cells, spec, options.trials, log);
    if (!WriteFile(dir / (std::string(spec.name) + ".csv"), CsvFor(cells, spec.name), log)) {
      return 1;
    }
    for (const bool rotation : {true, false}) {
      const std::string file =
          std::string(spec.name) + (rotation ? "_rotation.svg" : "_translation.svg");
      if (!WriteFile(dir / file, PlotFor(cells, spec, rotation, options.trials).ToSvg(), log)) {
        return 1;
      }
    }
  }
  log << "Wrote 3 CSV files and 6 SVG plots to " << dir.string() << "\n";
  return 0;
}

}  // namespace handeye
