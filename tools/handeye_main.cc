// handeye: the command-line tool (api.md "Binaries").
#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "tools/paper_experiments.h"
#include "tools/solve_command.h"

namespace {

using handeye::Method;
using handeye::Pairing;
using handeye::TranslationNorm;

void AddSolveCommand(CLI::App& app, handeye::SolveCommandOptions& options, int& status) {
  CLI::App* solve = app.add_subcommand(
      "solve", "Solve a dataset document (JSON) and print the calibration document");
  solve->add_option("FILE", options.input, "Dataset document, or - for stdin")->required();
  const std::map<std::string, Method> methods{{"idq", Method::kIdq},
                                              {"cdq", Method::kCdq},
                                              {"tsai", Method::kTsaiLenz},
                                              {"park", Method::kParkMartin}};
  solve->add_option("--method", options.method, "idq (default, the paper's method), cdq, tsai, park")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case));
  const std::map<std::string, TranslationNorm> norms{{"linf", TranslationNorm::kLinf},
                                                     {"l2", TranslationNorm::kL2}};
  solve->add_option("--translation-norm", options.translation_norm,
                    "IDQ translation step: linf (the paper's) or l2")
      ->transform(CLI::CheckedTransformer(norms, CLI::ignore_case));
  const std::map<std::string, Pairing> pairings{{"all", Pairing::kAll},
                                                {"consecutive", Pairing::kConsecutive}};
  solve->add_option("--pairing", options.pairing, "Override the document's pairing: all, consecutive")
      ->transform(CLI::CheckedTransformer(pairings, CLI::ignore_case));
  solve->add_flag("--refine,!--no-refine", options.refine,
                  "Nonlinear refinement after the closed form (not available yet)");
  solve->add_flag("--normalize", options.normalize_quaternions,
                  "Accept and normalise quaternions whose norm is not 1");
  solve->add_flag("--compact{-1}", options.indent, "Print the document on one line");
  solve->callback([&] { status = handeye::RunSolveCommand(options, std::cin, std::cout, std::cerr); });
}

void AddSimulateCommand(CLI::App& app, handeye::PaperExperimentOptions& options, int& status) {
  CLI::App* simulate = app.add_subcommand("simulate", "Simulation experiments");
  simulate->require_subcommand(1);
  CLI::App* paper = simulate->add_subcommand(
      "paper", "Reproduce the paper's three experiments for IDQ, CDQ and LCM: CSV and SVG plots");
  paper->add_option("--trials", options.trials, "Trials per point")->check(CLI::PositiveNumber);
  paper->add_option("--seed", options.seed, "Random seed");
  paper->add_option("--out", options.out_dir, "Output directory");
  paper->callback([&] { status = handeye::RunPaperExperiments(options, std::cout); });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"handeye: hand-eye calibration (AX = XB) from robot and camera pose pairs"};
  app.require_subcommand(1);
  int status = 0;
  handeye::SolveCommandOptions solve_options;
  handeye::PaperExperimentOptions paper_options;
  AddSolveCommand(app, solve_options, status);
  AddSimulateCommand(app, paper_options, status);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : handeye::kExitBadInput;
  }
  return status;
}
