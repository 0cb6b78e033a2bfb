#include "server/suggestions.h"

#include <functional>

#include "api/guidance_json.h"

namespace handeye::server {

namespace {

using nlohmann::json;

// The reported totals of the solve when it has them, else those of the model's information.
std::optional<UncertaintyTotals> ReportedTotals(const SolvedModel& model,
                                                const SuggestProblem& problem) {
  if (model.reported_rotation_rad && model.reported_translation_m) {
    return UncertaintyTotals{*model.reported_rotation_rad, *model.reported_translation_m};
  }
  return CurrentTotals(problem);
}

std::vector<Pose> Cameras(const std::vector<PosePair>& pairs) {
  std::vector<Pose> cameras;
  for (const PosePair& p : pairs) cameras.push_back(p.T_cam_target);
  return cameras;
}

// Deterministic per session revision: polling an unchanged session gives the same suggestions.
std::mt19937_64 SessionRng(const storage::Session& session) {
  return std::mt19937_64(std::hash<std::string>()(session.id) ^
                         static_cast<std::uint64_t>(session.revision));
}

GuidanceSettings SettingsOf(const storage::Session& session) {
  return GuidanceFromOptions(session.spec.solver.options_json, SessionUnits(session).length);
}

}  // namespace

SuggestProblem ProblemFor(const storage::Session& session, const SolvedModel& model,
                          const GuidanceSettings& settings) {
  SuggestProblem p;
  p.configuration = session.spec.configuration;
  p.X = model.X;
  p.Y = model.Y;
  p.information = model.information.matrix;
  p.noise_scale2 = model.information.noise_scale2;
  p.noise = model.noise;
  if (settings.target) {
    p.target =
        UncertaintyTotals{DegToRad(settings.target->rotation_deg), settings.target->translation_m};
  }
  return p;
}

GuidanceProgress ComputeProgress(const storage::Session& session,
                                 const std::optional<SolvedModel>& model) {
  GuidanceProgress progress;
  const GuidanceSettings settings = SettingsOf(session);
  if (!model || !settings.target || !model->covariance) return progress;
  progress.solve_stops = static_cast<int>(model->pairs.size());
  const SuggestProblem problem = ProblemFor(session, *model, settings);
  const std::optional<UncertaintyTotals> now = ReportedTotals(*model, problem);
  progress.converged = now && GuidanceObjective(*now, problem.target) <= 1.0;
  if (progress.converged) {
    progress.more_stops = 0;
    return progress;
  }
  std::mt19937_64 rng = SessionRng(session);
  const std::vector<Pose> cameras = Cameras(model->pairs);
  const std::vector<Pose> candidates = ViewCandidates(
      problem, cameras, settings.view, settings.workspace, kLookAheadCandidates, rng);
  progress.more_stops = StopsToTarget(problem, candidates, kMaxStopsAhead);
  return progress;
}

Result<json> SuggestionsDocument(const storage::Session& session,
                                 const std::optional<SolvedModel>& model,
                                 const std::vector<PosePair>& stops,
                                 const std::optional<std::vector<Pose>>& candidates, int count) {
  const GuidanceSettings settings = SettingsOf(session);
  const Units units = SessionUnits(session);
  json doc = {{"suggestions", json::array()},
              {"current_uncertainty", nullptr},
              {"target", GuidanceJson(settings, units.length)["target"]},
              {"converged", false},
              {"plan", "ranked"}};
  std::vector<Suggestion> suggestions;
  if (model && model->covariance) {
    const SuggestProblem problem = ProblemFor(session, *model, settings);
    const std::vector<Pose> cameras = Cameras(model->pairs);
    std::vector<Pose> robots;
    int out_of_view = 0;
    if (candidates) {
      const DistanceRange distance = ResolveDistance(settings.view, cameras);
      const double reference_roll = ViewOf(cameras.front()).roll_deg;
      for (const Pose& G : *candidates) {
        const Pose C = PredictCamera(problem.configuration, problem.X, problem.Y, G);
        const bool ok = InView(C, settings.view, distance, reference_roll) &&
                        (!settings.workspace || InWorkspace(G, *settings.workspace));
        if (ok) {
          robots.push_back(G);
        } else {
          ++out_of_view;
        }
      }
      doc["out_of_view"] = out_of_view;
    } else {
      std::mt19937_64 rng = SessionRng(session);
      robots = ViewCandidates(problem, cameras, settings.view, settings.workspace,
                              kGeneratedCandidates, rng);
    }
    suggestions = RankCandidates(problem, robots, count);
    doc["current_uncertainty"] = UncertaintyTotalsJson(CurrentTotals(problem), units.length);
    const std::optional<UncertaintyTotals> reported = ReportedTotals(*model, problem);
    doc["converged"] =
        problem.target && reported && GuidanceObjective(*reported, problem.target) <= 1.0;
  } else {
    if (candidates) {
      return Error::Degenerate(
          "ranking candidates needs a solve: add stops until the session "
          "solves, or follow GET .../suggestions (the default plan)");
    }
    if (stops.empty()) {
      return Error::Degenerate("no stops yet: the default plan starts from the first stop");
    }
    const std::vector<Pose> cameras = Cameras(stops);
    suggestions = DefaultPlan(session.spec.configuration, stops.front(), settings.view,
                              ResolveDistance(settings.view, cameras), settings.workspace, count);
    doc["plan"] = "default";
  }
  for (const Suggestion& s : suggestions) {
    doc["suggestions"].push_back(SuggestionJson(s, units.length, settings.robot_format));
  }
  return doc;
}

}  // namespace handeye::server
