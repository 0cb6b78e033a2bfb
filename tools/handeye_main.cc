// handeye: the command-line tool (docs/conventions.md "Documents and the command line").
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "api/calibration_json.h"
#include "api/dataset_json.h"
#include "solver/setting_names.h"
#include "tools/backup_command.h"
#include "tools/paper_experiments.h"
#include "tools/scara_experiment.h"
#include "tools/simulate_stream_command.h"
#include "tools/solve_command.h"
#include "tools/suggest_command.h"

namespace {

// A flag's check that its value is one of `table`'s names.
template <typename Enum, std::size_t N>
CLI::IsMember OneOf(const handeye::NameTable<Enum, N>& table) {
  return CLI::IsMember(std::vector<std::string>(table.names.begin(), table.names.end()));
}

// Choice flags are read as names and mapped after parsing, so --help shows the names.
struct SolveFlags {
  std::string method = "idq";
  std::string translation_norm = "linf";
  std::string pairing;  // empty: the document's
  std::string include;  // "motions" or empty
  std::string format = "json";
  bool compact = false;
};

void AddSolveCommand(CLI::App& app, handeye::SolveCommandOptions& options, SolveFlags& flags,
                     int& status) {
  CLI::App* solve = app.add_subcommand(
      "solve", "Solve a dataset document (JSON) and print the calibration document");
  solve->add_option("FILE", options.input, "Dataset document, or - for stdin")->required();
  solve->add_option("--method", flags.method, "idq (default, the paper's method), cdq, tsai, park")
      ->check(OneOf(handeye::kMethodNames));
  solve
      ->add_option("--translation-norm", flags.translation_norm,
                   "IDQ translation step: linf (the paper's, default) or l2")
      ->check(OneOf(handeye::kTranslationNormNames));
  solve->add_option("--pairing", flags.pairing, "Override the document's pairing: all, consecutive")
      ->check(OneOf(handeye::kPairingNames));
  solve->add_flag("--refine,!--no-refine", options.refine,
                  "Maximum-likelihood refinement after the closed form, with outlier flags and "
                  "uncertainty (default; --no-refine serves the closed form)");
  const char* noise_help =
      " (fixes this noise σ per axis; unset: the document's \"noise\", else estimated from the "
      "data)";
  solve->add_option("--camera-rotation-deg", options.camera_rotation_deg,
                    std::string("Camera rotation σ in degrees") + noise_help);
  solve->add_option(
      "--camera-translation", options.camera_translation,
      std::string("Camera lateral translation σ, document's length unit") + noise_help);
  solve->add_option("--camera-translation-depth", options.camera_translation_depth,
                    std::string("Camera translation σ along its optical axis (+z)") + noise_help);
  solve->add_option("--robot-rotation-deg", options.robot_rotation_deg,
                    std::string("Robot rotation σ in degrees") + noise_help);
  solve->add_option("--robot-translation", options.robot_translation,
                    std::string("Robot translation σ, document's length unit") + noise_help);
  solve->add_flag("--normalize", options.normalize_quaternions,
                  "Accept and normalise quaternions whose norm is not 1");
  solve->add_option("--x-translation-along-axis", options.x_translation_along_axis,
                    "Four-axis (SCARA) data: X's translation along the rotation axis, in the "
                    "document's length unit (overrides its constraints)");
  solve->add_option("--y-translation-along-axis", options.y_translation_along_axis,
                    "Four-axis data: Y's translation along the rotation axis (eye-in-hand the "
                    "target's height in the base frame, eye-to-hand its offset on the flange)");
  solve
      ->add_option("--pose-tolerance", options.pose_tolerance,
                   "Largest max |RᵀR - I| of a matrix and | |q| - 1 | of a quaternion accepted; "
                   "within it a rotation is projected onto the nearest one and the repair reported")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  solve
      ->add_option("--time-offset-s", options.time_offset_s,
                   "Stream datasets: fix the clock offset δ (robot time = camera time + δ), "
                   "seconds, instead of estimating it (overrides the document's time_offset_s)")
      ->check(CLI::Range(-10.0, 10.0));
  solve
      ->add_option("--max-offset-s", options.max_offset_s,
                   "Stream datasets: search δ within ± this many seconds, 0.001 to 10 (overrides "
                   "the document's stream.max_offset_s; default 1)")
      ->check(CLI::Range(0.001, 10.0));
  // A bool, not an int flag: CLI11 set an int flag's target to 0 when absent (no indentation).
  solve->add_flag("--compact", flags.compact, "Print the document on one line (default: indented)");
  solve
      ->add_option("--include", flags.include,
                   "motions: add the per-motion residuals (one row per motion; left out by "
                   "default, the per-pose residuals stay)")
      ->check(CLI::IsMember({"motions"}));
  solve
      ->add_option("--format", flags.format,
                   "json (the calibration document, default), summary (for a person), opencv "
                   "(cv::FileStorage YAML), ros (tf YAML with the static_transform_publisher "
                   "line), urdf (a fixed joint)")
      ->check(CLI::IsMember({"json", "summary", "opencv", "ros", "urdf"}))
      ->capture_default_str();
  solve->add_option("--warm-start", options.warm_start,
                    "An earlier calibration document of the same cell: the refinement starts at "
                    "its X, Y and noise model when they fit these pairs better than the closed "
                    "form (diagnostics.warm_start says which)");
  solve->add_option("-o,--output", options.output, "Write to this file instead of stdout");
  solve->callback([&] {
    options.method = *handeye::ParseMethod(flags.method);
    options.translation_norm = *handeye::ParseTranslationNorm(flags.translation_norm);
    if (!flags.pairing.empty()) options.pairing = *handeye::ParsePairing(flags.pairing);
    options.include_motions = flags.include == "motions";
    options.indent = flags.compact ? -1 : 2;
    options.format = *handeye::ParseExportFormat(flags.format);
    status = handeye::RunSolveCommand(options, std::cin, std::cout, std::cerr);
  });
}

// `handeye simulate stream`: a synthetic stream dataset for `handeye solve`.
void AddSimulateStreamCommand(CLI::App& simulate, handeye::SimulateStreamOptions& options,
                              std::string& configuration, int& status) {
  CLI::App* stream = simulate.add_subcommand(
      "stream",
      "Write a synthetic stream dataset (JSON, metres and radians): a robot stream and a camera "
      "stream on clocks offset by a known δ, the true X as reference_X; input for handeye solve");
  stream->add_option("--configuration", configuration, "eye_in_hand (default) or eye_to_hand")
      ->check(OneOf(handeye::kConfigurationNames));
  stream->add_option("--duration-s", options.duration_s, "Length of the recording, seconds")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  stream->add_option("--robot-rate-hz", options.robot_rate_hz, "Robot pose rate")
      ->check(CLI::Range(1.0, 2000.0))
      ->capture_default_str();
  stream->add_option("--camera-rate-hz", options.camera_rate_hz, "Camera pose rate")
      ->check(CLI::Range(1.0, 200.0))
      ->capture_default_str();
  stream
      ->add_option("--time-offset-ms", options.time_offset_ms,
                   "The true clock offset δ (robot time = camera time + δ), milliseconds")
      ->check(CLI::Range(-10000.0, 10000.0))
      ->capture_default_str();
  stream->add_option("--seed", options.seed, "Random seed")->capture_default_str();
  stream->add_option("--out", options.out, "Write to this file instead of stdout");
  stream->callback([&] {
    if (!configuration.empty()) options.configuration = *handeye::ParseConfiguration(configuration);
    status = handeye::RunSimulateStreamCommand(options, std::cout, std::cerr);
  });
}

void AddSimulateCommand(CLI::App& app, handeye::PaperExperimentOptions& options,
                        handeye::ScaraExperimentOptions& scara_options,
                        handeye::SimulateStreamOptions& stream_options,
                        std::string& stream_configuration, int& status) {
  CLI::App* simulate = app.add_subcommand("simulate", "Simulation experiments");
  simulate->require_subcommand(1);
  CLI::App* paper = simulate->add_subcommand(
      "paper", "Reproduce the paper's three experiments for IDQ, CDQ and LCM: CSV and SVG plots");
  paper->add_option("--trials", options.trials, "Trials per point")->check(CLI::PositiveNumber);
  paper->add_option("--seed", options.seed, "Random seed");
  paper->add_option("--out", options.out_dir, "Output directory");
  paper->callback([&] { status = handeye::RunPaperExperiments(options, std::cout); });
  CLI::App* scara = simulate->add_subcommand(
      "scara",
      "Four-axis (SCARA) cells, both configurations: served X against the Cramér–Rao "
      "bound, with and without a constraint along the axis: CSV and SVG plots");
  scara->add_option("--trials", scara_options.trials, "Trials per point")
      ->check(CLI::PositiveNumber);
  scara->add_option("--seed", scara_options.seed, "Random seed");
  scara->add_option("--out", scara_options.out_dir, "Output directory");
  scara->callback([&] { status = handeye::RunScaraExperiment(scara_options, std::cout); });
  AddSimulateStreamCommand(*simulate, stream_options, stream_configuration, status);
}

void AddBackupCommand(CLI::App& app, std::string& db, std::string& out, int& status) {
  CLI::App* backup = app.add_subcommand(
      "backup",
      "Copy a handeyed SQLite database consistently, even while the daemon runs. A PostgreSQL "
      "database (--db postgresql://...) is backed up with pg_dump instead: pg_dump "
      "--format=custom --file=handeye.dump 'postgresql://user@host:port/dbname'");
  backup->add_option("DB", db, "The database file (e.g. ./data/handeye.db)")->required();
  backup->add_option("OUT", out, "The copy to write (replaced atomically)")->required();
  backup->callback([&] { status = handeye::RunBackupCommand(db, out, std::cerr); });
}

// `handeye suggest FILE [--count K] [--robot-format F]`.
void AddSuggestCommand(CLI::App& app, handeye::SuggestCommandOptions& options,
                       std::string& robot_format, int& status) {
  CLI::App* suggest = app.add_subcommand(
      "suggest", "Suggest the next robot stops for a dataset document (JSON), best first");
  suggest->add_option("FILE", options.input, "Dataset document, or - for stdin")->required();
  suggest->add_option("--count", options.count, "How many stops to suggest, 1 to 10 (default 3)")
      ->check(CLI::Range(1, 10));
  suggest
      ->add_option("--robot-format", robot_format,
                   "Also write the robot pose in this format: ur, kuka, abb, fanuc, yaskawa")
      ->check(CLI::IsMember({"ur", "kuka", "abb", "fanuc", "yaskawa"}));
  suggest->add_option("--seed", options.seed, "Seed of the candidate sampler (default 1)");
  suggest->callback([&] {
    if (!robot_format.empty()) options.robot_format = *handeye::ParseVendorFormat(robot_format);
    status = handeye::RunSuggestCommand(options, std::cin, std::cout, std::cerr);
  });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"handeye: hand-eye calibration (AX = XB) from robot and camera pose pairs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("handeye ") + HANDEYE_VERSION,
                       "Print the version and exit");
  int status = 0;
  handeye::SolveCommandOptions solve_options;
  handeye::PaperExperimentOptions paper_options;
  handeye::ScaraExperimentOptions scara_options;
  SolveFlags solve_flags;
  AddSolveCommand(app, solve_options, solve_flags, status);
  handeye::SimulateStreamOptions stream_options;
  std::string stream_configuration;
  AddSimulateCommand(app, paper_options, scara_options, stream_options, stream_configuration,
                     status);
  std::string backup_db, backup_out;
  AddBackupCommand(app, backup_db, backup_out, status);
  handeye::SuggestCommandOptions suggest_options;
  std::string suggest_robot_format;
  AddSuggestCommand(app, suggest_options, suggest_robot_format, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : handeye::kExitBadInput;
  }
  return status;
}
