#include "tools/suggest_command.h"

#include <fstream>
#include <iostream>
#include <sstream>

#include "api/dataset_json.h"
#include "api/guidance_json.h"
#include "solver/calibrate.h"
#include "solver/suggest.h"
#include "tools/solve_command.h"

namespace handeye {

namespace {

using nlohmann::json;

constexpr int kCandidates = 300;

std::optional<std::string> ReadInput(const std::string& input, std::istream& in) {
  std::ostringstream text;
  if (input == "-") {
    text << in.rdbuf();
    return text.str();
  }
  std::ifstream file(input, std::ios::binary);
  if (!file.is_open()) return std::nullopt;
  text << file.rdbuf();
  return text.str();
}

// The pairs the refinement kept (all of them without a refinement).
std::vector<PosePair> KeptPairs(const Calibration& c, const std::vector<PosePair>& pairs) {
  if (!c.refinement) return pairs;
  std::vector<PosePair> kept;
  for (std::size_t k = 0; k < pairs.size() && k < c.refinement->stops.size(); ++k) {
    if (!c.refinement->stops[k].outlier) kept.push_back(pairs[k]);
  }
  return kept;
}

}  // namespace

int RunSuggestCommand(const SuggestCommandOptions& options, std::istream& in, std::ostream& out,
                      std::ostream& err) {
  if (options.count < 1 || options.count > 10) {
    err << "handeye suggest: --count must be from 1 to 10\n";
    return kExitBadInput;
  }
  const std::optional<std::string> text = ReadInput(options.input, in);
  if (!text) {
    err << "handeye suggest: cannot open '" << options.input << "'\n";
    return kExitBadInput;
  }
  Result<Dataset> dataset = ParseDatasetText(*text);
  if (!dataset) {
    const Error& e = dataset.error();
    err << "handeye suggest: invalid input: " << (e.path.empty() ? "" : e.path + ": ") << e.message
        << "\n";
    return kExitBadInput;
  }
  if (dataset->has_streams) {  // stops are what it plans: a stream has none
    err << "handeye suggest: invalid input: /robot_stream: suggest plans robot stops and needs "
           "\"pairs\"; a stream dataset is solved with handeye solve\n";
    return kExitBadInput;
  }
  if (dataset->pairs.empty()) {
    err << "handeye suggest: no stops: the default plan starts from the first stop\n";
    return kExitBadInput;
  }
  CalibrationOptions calibration_options;
  calibration_options.configuration = dataset->configuration;
  calibration_options.pairing = dataset->pairing;
  calibration_options.translation_norm = TranslationNorm::kL2;
  const Result<Calibration> calibration = Calibrate(dataset->pairs, calibration_options);
  const ViewSettings view;
  std::vector<Pose> cameras;
  for (const PosePair& p : dataset->pairs) cameras.push_back(p.T_cam_target);
  json doc = {{"suggestions", json::array()},
              {"current_uncertainty", nullptr},
              {"target", nullptr},
              {"converged", false},
              {"plan", "ranked"}};
  std::vector<Suggestion> suggestions;
  if (calibration) {
    const std::vector<PosePair> kept = KeptPairs(*calibration, dataset->pairs);
    SuggestProblem problem;
    problem.configuration = dataset->configuration;
    problem.X = calibration->estimate.X;
    problem.Y = calibration->Y;
    const Information info =
        StopsInformation(kept, problem.configuration, problem.X, problem.Y, problem.noise);
    problem.information = info.matrix;
    problem.noise_scale2 = info.noise_scale2;
    std::mt19937_64 rng(options.seed);
    const std::vector<Pose> candidates =
        ViewCandidates(problem, cameras, view, std::nullopt, kCandidates, rng);
    suggestions = RankCandidates(problem, candidates, options.count);
    doc["current_uncertainty"] =
        UncertaintyTotalsJson(CurrentTotals(problem), dataset->units.length);
  } else {
    suggestions = DefaultPlan(dataset->configuration, dataset->pairs.front(), view,
                              ResolveDistance(view, cameras), std::nullopt, options.count);
    doc["plan"] = "default";
  }
  for (const Suggestion& s : suggestions) {
    doc["suggestions"].push_back(SuggestionJson(s, dataset->units.length, options.robot_format));
  }
  out << doc.dump(2) << "\n";
  return kExitOk;
}

}  // namespace handeye
