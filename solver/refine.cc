#include "solver/refine.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>

#include "solver/idq.h"
#include "solver/noise_estimation.h"
#include "solver/refine_problem.h"
#include "solver/residuals.h"

namespace handeye {

namespace {

using namespace refine_detail;

// Median of χ² with 6 degrees of freedom.
constexpr double kChi2Median6 = 5.348120627;
// One-sided 99.5 % point of N(0, 1): consecutive stops' residuals correlated beyond chance.
constexpr double kSerialZ = 2.576;

struct Context {
  ProblemData data;
  RefineOptions options;
  Weights w{};  // of the prior noise model
};

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// σ² factor from the median stop (robust to a minority of gross errors).
double RobustScale2(const std::vector<double>& chi2) {
  const auto n = static_cast<double>(chi2.size());
  const double leverage = std::max(0.25, 1.0 - 2.0 / n);
  return std::max(Median(chi2) / (kChi2Median6 * leverage), 1e-12);
}

// Least median of squares over random 3-stop subsets: the start with the smallest median χ².
bool RansacStart(const Context& ctx, State& state) {
  const std::size_t n = ctx.data.pairs.size();
  const Configuration configuration =
      ctx.data.in_hand ? Configuration::kEyeInHand : Configuration::kEyeToHand;
  double best = Median(MarginalChi2(ctx.data, ctx.w, state.x, state.y));
  bool improved = false;
  std::mt19937_64 rng(ctx.options.ransac_seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (int trial = 0; trial < ctx.options.ransac_trials; ++trial) {
    std::array<std::size_t, 3> idx{pick(rng), pick(rng), pick(rng)};
    if (idx[0] == idx[1] || idx[0] == idx[2] || idx[1] == idx[2]) continue;
    const std::vector<PosePair> subset = {ctx.data.pairs[idx[0]], ctx.data.pairs[idx[1]],
                                          ctx.data.pairs[idx[2]]};
    const std::vector<Motion> motions = FormMotions(subset, configuration, Pairing::kAll);
    const Result<HandEyeEstimate> estimate = SolveIdq(motions, TranslationNorm::kL2);
    if (!estimate) continue;
    const Pose Y = MeanConstantTransform(subset, estimate->X, configuration);
    const PoseBlock x = ToBlock(estimate->X), y = ToBlock(Y);
    const double median = Median(MarginalChi2(ctx.data, ctx.w, x, y));
    if (std::isfinite(median) && median < best) {
      best = median;
      state.x = x;
      state.y = y;
      improved = true;
    }
  }
  return improved;
}

// How well a start (x, y) fits the pairs: the sum of the stops' marginal χ² at the prior noise
// model, the weighted-poses form's cost. (A median, as RansacStart takes, does not tell two good
// starts apart: the closed form beat the previous solve's X by chance in one of warm_start_test's
// six runs.)
double StartCost(const Context& ctx, const PoseBlock& x, const PoseBlock& y) {
  const std::vector<double> chi2 = MarginalChi2(ctx.data, ctx.w, x, y);
  return std::accumulate(chi2.begin(), chi2.end(), 0.0);
}

// Moves `state` to the warm start when that fits the pairs better than the given start: a warm
// start from a camera that has moved since must not hold the solve in the old camera's basin.
bool TakeWarmStart(const Context& ctx, State& state) {
  const std::optional<WarmStart>& warm = ctx.options.warm_start;
  if (!warm || ctx.options.fixed_axis_translation) return false;
  const PoseBlock x = ToBlock(warm->X), y = ToBlock(warm->Y);
  // A NaN cost (a broken warm start) compares false: the given start stays.
  if (!(StartCost(ctx, x, y) < StartCost(ctx, state.x, state.y))) return false;
  state.x = x;
  state.y = y;
  return true;
}

// Where the variance-component iteration starts: the prior, or with a warm start taken its noise
// estimate for every component the user did not fix (the fixed ones are the user's values).
NoiseModel NoiseStart(const RefineOptions& options, bool warm_started) {
  NoiseModel start = options.noise;
  if (!warm_started || !options.warm_start->noise || !NoiseModelValid(*options.warm_start->noise)) {
    return start;
  }
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    const auto c = static_cast<NoiseComponent>(k);
    if (!options.noise_fixed[static_cast<std::size_t>(k)]) {
      SetNoiseSigma(start, c, NoiseSigma(*options.warm_start->noise, c));
    }
  }
  return start;
}

Context MakeContext(std::span<const PosePair> pairs, Configuration configuration,
                    const RefineOptions& options) {
  Context ctx;
  ctx.data.pairs = pairs;
  ctx.data.in_hand = configuration == Configuration::kEyeInHand;
  ctx.data.form = options.form;
  ctx.data.fixed_axis = options.fixed_axis_translation;
  ctx.options = options;
  ctx.w = WeightsFor(options.noise);
  return ctx;
}

// Unknowns of X and Y: 12, or 11 with four-axis data (one translation held).
double Unknowns(const RefineOptions& options) {
  return options.fixed_axis_translation ? 11.0 : 12.0;
}

// How the final fit treats the noise model.
enum class NoiseMode {
  kEstimated,  // variance components from the residuals
  kFixed,      // the user's whole model, tested by the variance factor
  kScaled,     // defaults (too few stops, weighted form, estimation off), scaled by the factor
};

NoiseMode ChooseNoiseMode(const RefineOptions& options, std::size_t kept) {
  const bool all_fixed = std::all_of(options.noise_fixed.begin(), options.noise_fixed.end(),
                                     [](bool fixed) { return fixed; });
  if (all_fixed) return NoiseMode::kFixed;
  if (options.estimate_noise && options.form == RefineForm::kErrorsInVariables &&
      kept >= static_cast<std::size_t>(std::max(options.noise_min_stops, 3))) {
    return NoiseMode::kEstimated;
  }
  return NoiseMode::kScaled;
}

using LogSigmas = Eigen::Matrix<double, kNoiseComponentCount, 1>;

LogSigmas LogSigmasOf(const NoiseModel& noise) {
  LogSigmas out;
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    out(k) = std::log(NoiseSigma(noise, static_cast<NoiseComponent>(k)));
  }
  return out;
}

// Sets the components whose log σ differs from `noise`'s (the others, fixed ones among them, keep
// their exact value).
void SetLogSigmas(NoiseModel& noise, const LogSigmas& log_sigmas) {
  const LogSigmas current = LogSigmasOf(noise);
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    if (log_sigmas(k) == current(k)) continue;
    SetNoiseSigma(noise, static_cast<NoiseComponent>(k), std::exp(log_sigmas(k)));
  }
}

// Förstner steps on one linearisation (each re-solves the weighted linear problem, no Ceres
// solve) until the σ's settle; the statistics at the σ's reached (FitDetail::kNoiseStep).
// The steps converge linearly, slowly where components are hard to tell apart (20 steps were not
// enough at 30 stops), so every two steps are extrapolated by SQUAREM (Varadhan & Roland 2008,
// scheme S3, in log σ so that the σ's stay positive): the same fixed point in a few steps.
FitStatistics ConvergeNoise(const Linearisation& lin, const RefineOptions& options,
                            const NoiseEstimationPlan& plan, NoiseModel& noise, int* count) {
  const double tolerance = 0.1 * options.noise_tolerance;
  // One Förstner step from `noise`; false when the fit failed.
  const auto step = [&](double* change) {
    const FitStatistics stats = WeightedFit(lin, WeightsFor(noise), FitDetail::kNoiseStep);
    if (!stats.ok) return false;
    ++*count;
    *change = UpdateNoise(noise, options.noise, plan, stats.weighted_ss, stats.redundancy);
    return true;
  };
  int steps = 0;
  while (steps < options.max_noise_iterations) {
    const LogSigmas x0 = LogSigmasOf(noise);
    double change = 0.0;
    if (!step(&change) || (++steps, change < tolerance)) break;
    const LogSigmas x1 = LogSigmasOf(noise);
    if (!step(&change) || (++steps, change < tolerance)) break;
    const LogSigmas x2 = LogSigmasOf(noise);
    const LogSigmas r = x1 - x0, v = (x2 - x1) - r;
    if (!(v.norm() > 1e-12)) continue;
    // α ≤ -1; α = -1 is x2 itself. Steps bounded to a factor e² per σ.
    const double alpha = std::min(-1.0, -r.norm() / v.norm());
    const LogSigmas extrapolated = x0 - 2.0 * alpha * r + alpha * alpha * v;
    SetLogSigmas(noise, x2 + (extrapolated - x2).cwiseMax(-2.0).cwiseMin(2.0));
  }
  return WeightedFit(lin, WeightsFor(noise), FitDetail::kNoiseStep);
}

// The restricted log-likelihood of the σ's (constant left out): -½ (ln det Σ + vᵀΣ⁻¹v + ln det N).
double RestrictedLogLikelihood(const FitStatistics& stats, const NoiseModel& noise) {
  double sum = stats.total_ss + stats.log_det_information;
  for (int k = 0; k < kNoiseComponentCount; ++k) {
    sum += stats.rows[static_cast<std::size_t>(k)] * 2.0 *
           std::log(NoiseSigma(noise, static_cast<NoiseComponent>(k)));
  }
  return -0.5 * sum;
}

// The ties of noise_estimation.h, chosen by the likelihood ratio on `lin` from the free estimate
// `noise` (converged): both pairs tied if the data allow, else the better single one, else none.
void ChooseTies(const Linearisation& lin, const RefineOptions& options, NoiseEstimationPlan& plan,
                NoiseModel& noise, int* count) {
  const auto estimated = [&](NoiseComponent c) {
    return plan.estimate[static_cast<std::size_t>(c)];
  };
  const bool rotation_pair =
      estimated(NoiseComponent::kCameraRotation) && estimated(NoiseComponent::kRobotRotation);
  const bool depth_pair =
      estimated(NoiseComponent::kCameraTranslation) && estimated(NoiseComponent::kCameraDepth);
  const double free_ll =
      RestrictedLogLikelihood(WeightedFit(lin, WeightsFor(noise), FitDetail::kNoiseStep), noise);
  struct Candidate {
    bool rotation, depth;
  };
  std::vector<Candidate> candidates;
  if (rotation_pair && depth_pair) candidates.push_back({true, true});
  if (rotation_pair) candidates.push_back({true, false});
  if (depth_pair) candidates.push_back({false, true});
  double best_lr = 0;
  std::optional<std::pair<NoiseEstimationPlan, NoiseModel>> best;
  for (const Candidate& c : candidates) {
    if (best && best->first.rotation_tied && best->first.depth_tied) break;  // both tied: done
    NoiseEstimationPlan tied = plan;
    tied.rotation_tied = c.rotation;
    tied.depth_tied = c.depth;
    NoiseModel model = noise;
    if (c.rotation) {
      TieToPriorRatio(model, options.noise, NoiseComponent::kCameraRotation,
                      NoiseComponent::kRobotRotation);
    }
    if (c.depth) {
      TieToPriorRatio(model, options.noise, NoiseComponent::kCameraTranslation,
                      NoiseComponent::kCameraDepth);
    }
    const FitStatistics stats = ConvergeNoise(lin, options, tied, model, count);
    if (!stats.ok) continue;
    const double lr = 2.0 * (free_ll - RestrictedLogLikelihood(stats, model));
    const double ties = (c.rotation ? 1.0 : 0.0) + (c.depth ? 1.0 : 0.0);
    if (lr > ChiSquareQuantile(ties, 0.99)) continue;
    if (!best || ties > 1 || lr < best_lr) {
      best = std::make_pair(tied, model);
      best_lr = lr;
    }
  }
  if (best) {
    plan = best->first;
    noise = best->second;
  }
}

// The final least squares over the kept stops at the current noise model, with the variance
// components estimated first in kEstimated mode: outer rounds solve and linearise, the σ's
// converge on each linearisation, the ties are chosen on the second.
struct FinalFit {
  bool usable = false;
  FitStatistics statistics;
};

FinalFit SolveFinal(const Context& ctx, State& state, const std::vector<bool>& kept, NoiseMode mode,
                    NoiseEstimationPlan& plan, NoiseFit& noise, int* iterations) {
  FinalFit out;
  Stage stage(ctx.data, state, kept, WeightsFor(noise.model), Stage::kPlainLeastSquares);
  if (mode == NoiseMode::kEstimated) {
    for (int outer = 0; outer < 6; ++outer) {
      // The σ's are estimated on a linearisation with its own Gauss–Newton step: a looser
      // tolerance than the final solve's loses nothing.
      if (!stage.Solve(ctx.options.max_iterations, 1e-8, iterations)) return out;
      const Linearisation lin = stage.Linearise();
      const NoiseModel before = noise.model;
      if (!ConvergeNoise(lin, ctx.options, plan, noise.model, &noise.iterations).ok) return out;
      if (outer == 1) {
        noise.free_model = noise.model;  // what the ties are tested against
        ChooseTies(lin, ctx.options, plan, noise.model, &noise.iterations);
      }
      stage.SetWeights(WeightsFor(noise.model));
      double change = 0.0;
      for (int k = 0; k < kNoiseComponentCount; ++k) {
        const auto c = static_cast<NoiseComponent>(k);
        change = std::max(change, std::abs(NoiseSigma(noise.model, c) / NoiseSigma(before, c) - 1));
      }
      if (outer >= 1 && change < ctx.options.noise_tolerance) break;
    }
  }
  if (!stage.Solve(ctx.options.max_iterations, 1e-12, iterations)) return out;
  out.statistics = stage.Statistics();
  out.usable = true;
  return out;
}

// The variance of a block of X's error from estimated σ's is itself an estimate: a sum of the
// components' parts, each known to 2/r_k relative variance. Satterthwaite's degrees of freedom ν
// of that sum give the Student-t inflation ν/(ν-2) that makes error/σ have unit RMS.
double EstimatedVarianceInflation(const FitStatistics& stats, const NoiseFlags& estimated,
                                  int first_row) {
  double total = 0, spread = 0;
  for (std::size_t k = 0; k < stats.contribution.size(); ++k) {
    const double part = stats.contribution[k].block<3, 3>(first_row, first_row).trace();
    total += part;
    if (estimated[k] && stats.redundancy[k] > 0) spread += part * part / stats.redundancy[k];
  }
  if (!(spread > 0)) return 1.0;
  const double dof = total * total / spread;
  return dof > 3.0 ? dof / (dof - 2.0) : 3.0;
}

// Σ over the user-fixed components of the squared whitened residuals and of their redundancy; the
// whole fit when no component was estimated.
std::pair<double, double> FixedSums(const FitStatistics& stats, const NoiseFit& noise,
                                    std::size_t kept, double unknowns) {
  if (!noise.estimated) {
    return {stats.total_ss, std::max(6.0 * static_cast<double>(kept) - unknowns, 1.0)};
  }
  double ss = 0, r = 0;
  for (std::size_t k = 0; k < stats.redundancy.size(); ++k) {
    if (!noise.fixed_components[k]) continue;
    ss += stats.weighted_ss[k];
    r += stats.redundancy[k];
  }
  return {ss, r};
}

// 95 % radius of a 3-D Gaussian error with covariance C: |e|² ≈ c·χ²_ν (Satterthwaite).
double Radius95(const Eigen::Matrix3d& C) {
  const double trace = C.trace(), trace2 = (C * C).trace();
  if (!(trace > 0) || !(trace2 > 0)) return 0.0;
  const double c = trace2 / trace, dof = trace * trace / trace2;
  return std::sqrt(c * ChiSquareQuantile(dof, 0.95));
}

}  // namespace

Eigen::Vector3d PoseUncertainty::rotation_std_rad() const {
  return covariance.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
}
Eigen::Vector3d PoseUncertainty::translation_std_m() const {
  return covariance.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
}
double PoseUncertainty::rotation_total_rad() const {
  return std::sqrt(std::max(0.0, covariance.block<3, 3>(0, 0).trace()));
}
double PoseUncertainty::translation_total_m() const {
  return std::sqrt(std::max(0.0, covariance.block<3, 3>(3, 3).trace()));
}
double PoseUncertainty::rotation_radius95_rad() const {
  return Radius95(covariance.block<3, 3>(0, 0));
}
double PoseUncertainty::translation_radius95_m() const {
  return Radius95(covariance.block<3, 3>(3, 3));
}

namespace {

// The stops' outlier flags with the squared whitened residuals and the scale they were judged at.
struct Flags {
  std::vector<bool> use;     // not flagged
  std::vector<double> chi2;  // per stop, before the scale
  double scale2 = 1.0;       // variance factor the flags and chi2 are read against
};

// The robust stage at the prior model: two Cauchy-loss solves, the scale from the median stop
// each time, then the flags. Without options.robust: every stop kept, at scale 1.
Result<Flags> RobustStage(const Context& ctx, State& state, int* iterations) {
  const std::size_t n = ctx.data.pairs.size();
  Flags flags{std::vector<bool>(n, true), MarginalChi2(ctx.data, ctx.w, state.x, state.y), 1.0};
  if (!ctx.options.robust) return flags;
  flags.scale2 = RobustScale2(flags.chi2);
  for (int pass = 0; pass < 2; ++pass) {
    const double cauchy_a = ctx.options.cauchy_scale * std::sqrt(6.0 * flags.scale2);
    Stage stage(ctx.data, state, flags.use, ctx.w, cauchy_a);
    // Only for the outlier flags and the start of the final solve: 1e-6 is ample.
    if (!stage.Solve(ctx.options.max_iterations, 1e-6, iterations)) {
      return Error::Numerical("robust refinement did not converge");
    }
    flags.chi2 = MarginalChi2(ctx.data, ctx.w, state.x, state.y);
    flags.scale2 = RobustScale2(flags.chi2);
  }
  for (std::size_t k = 0; k < n; ++k) {
    flags.use[k] = flags.chi2[k] / flags.scale2 <= ctx.options.outlier_chi2;
  }
  return flags;
}

// The final least squares over the kept stops (noise model estimated or tested there), the flags
// re-checked at its optimum, with its model, until stable (at most 3 rounds). Updates `flags` and
// out.noise; returns the statistics of the last fit.
Result<FitStatistics> FinalRounds(const Context& ctx, State& state, Flags& flags,
                                  NoiseEstimationPlan& plan, Refinement& out) {
  const RefineOptions& options = ctx.options;
  const std::size_t n = ctx.data.pairs.size();
  NoiseFit& noise = out.noise;
  FitStatistics statistics;
  for (int round = 0; round < 3; ++round) {
    std::vector<bool> kept = flags.use;
    if (!options.exclude_outliers) std::fill(kept.begin(), kept.end(), true);
    const auto kept_count = static_cast<std::size_t>(std::count(kept.begin(), kept.end(), true));
    if (kept_count < 3) return Error::Degenerate("fewer than 3 stops are not outliers");
    for (std::size_t k = 0; k < n; ++k) {
      if (!kept[k]) state.e[k] = ErrorBlock{0, 0, 0, 0, 0, 0};
    }
    const NoiseMode mode = ChooseNoiseMode(options, kept_count);
    noise.estimated = mode == NoiseMode::kEstimated;
    if (!noise.estimated) noise.model = options.noise;
    const FinalFit fit = SolveFinal(ctx, state, kept, mode, plan, noise, &out.iterations);
    if (!fit.usable || !fit.statistics.ok) return Error::Numerical("refinement did not converge");
    statistics = fit.statistics;
    const double dof = std::max(6.0 * static_cast<double>(kept_count) - Unknowns(options), 1.0);
    noise.variance_factor = std::max(statistics.total_ss / dof, 1e-12);
    const auto [fixed_ss, fixed_r] = FixedSums(statistics, noise, kept_count, Unknowns(options));
    noise.scaled = options.estimate_scale &&
                   (mode == NoiseMode::kScaled || !VarianceFactorConsistent(fixed_ss, fixed_r));
    flags.scale2 = noise.scaled ? noise.variance_factor : 1.0;
    flags.chi2 = MarginalChi2(ctx.data, WeightsFor(noise.model), state.x, state.y);
    if (!options.robust) break;
    std::vector<bool> next(n);
    for (std::size_t k = 0; k < n; ++k)
      next[k] = flags.chi2[k] / flags.scale2 <= options.outlier_chi2;
    if (next == flags.use) break;
    flags.use = next;
  }
  if (!noise.estimated) noise.free_model = noise.model;
  if (noise.estimated) {
    noise.estimated_components = plan.estimate;
    noise.robot_translation_held = plan.robot_translation_held;
    noise.rotation_tied = plan.rotation_tied;
    noise.depth_tied = plan.depth_tied;
  }
  return statistics;
}

// The covariance of X's error coordinates: the fit's, times the variance factor when scaled, the
// Student-t inflation of estimated σ's, and the serial-correlation inflation when significant.
PoseUncertainty XUncertainty(const FitStatistics& statistics, const NoiseEstimationPlan& plan,
                             double scale2, NoiseFit& noise) {
  PoseUncertainty u;
  u.covariance = statistics.covariance.topLeftCorner<6, 6>() * scale2;
  double f_rot = 1.0, f_trans = 1.0;  // variance factors of the rotation and translation blocks
  if (noise.estimated) {
    noise.inflation_rotation = EstimatedVarianceInflation(statistics, plan.estimate, 0);
    noise.inflation_translation = EstimatedVarianceInflation(statistics, plan.estimate, 3);
    f_rot *= noise.inflation_rotation;
    f_trans *= noise.inflation_translation;
  }
  noise.serial_correlation = statistics.serial_correlation;
  if (statistics.serial_z > kSerialZ) {
    // Consecutive stops' errors are correlated: the σ's of independent stops are too small.
    const auto ratio = [&](int first) {
      const double model = statistics.covariance.block<3, 3>(first, first).trace();
      return model > 0 ? std::max(1.0, statistics.hac_covariance.block<3, 3>(first, first).trace() /
                                           model)
                       : 1.0;
    };
    noise.serial_inflation_rotation = ratio(0);
    noise.serial_inflation_translation = ratio(3);
    f_rot *= noise.serial_inflation_rotation;
    f_trans *= noise.serial_inflation_translation;
  }
  Eigen::Matrix<double, 6, 1> f;
  f << std::sqrt(f_rot), std::sqrt(f_rot), std::sqrt(f_rot), std::sqrt(f_trans), std::sqrt(f_trans),
      std::sqrt(f_trans);
  u.covariance = f.asDiagonal() * u.covariance * f.asDiagonal();
  return u;
}

}  // namespace

Result<Refinement> Refine(std::span<const PosePair> pairs, Configuration configuration,
                          const Pose& X0, const Pose& Y0, const RefineOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = pairs.size();
  if (n < 3) return Error::Degenerate("refinement needs at least 3 stops");
  if (!NoiseModelValid(options.noise)) {
    return Error::InvalidInput("/noise", "noise standard deviations must be positive");
  }
  const Context ctx = MakeContext(pairs, configuration, options);
  State state;
  state.x = ToBlock(X0);
  state.y = ToBlock(Y0);
  state.e.assign(n, ErrorBlock{0, 0, 0, 0, 0, 0});

  Refinement out;
  out.warm_started = TakeWarmStart(ctx, state);
  if (options.ransac_trials > 0) out.used_ransac_start = RansacStart(ctx, state);
  if (out.used_ransac_start) out.warm_started = false;  // a random subset's fit beat both
  Result<Flags> flags = RobustStage(ctx, state, &out.iterations);
  if (!flags) return flags.error();
  out.noise.model = NoiseStart(options, out.warm_started);
  out.noise.fixed_components = options.noise_fixed;
  NoiseEstimationPlan plan = PlanNoiseEstimation(options.noise_fixed);
  const Result<FitStatistics> statistics = FinalRounds(ctx, state, *flags, plan, out);
  if (!statistics) return statistics.error();

  out.X = FromBlockPose(state.x);
  out.Y = FromBlockPose(state.y);
  out.noise_scale = std::sqrt(flags->scale2);
  for (std::size_t k = 0; k < n; ++k) {
    StopFit fit;
    fit.index = pairs[k].index;
    fit.chi2 = flags->chi2[k] / flags->scale2;
    fit.outlier = options.robust && !flags->use[k];
    out.outlier_count += fit.outlier ? 1 : 0;
    out.stops.push_back(fit);
  }
  if (options.compute_covariance) {
    out.uncertainty = XUncertainty(*statistics, plan, flags->scale2, out.noise);
  }
  out.duration_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

PoseUncertainty CramerRaoBound(std::span<const PosePair> pairs, Configuration configuration,
                               const Pose& X, const Pose& Y, const NoiseModel& noise,
                               const std::optional<FixedAxisTranslation>& fixed_axis) {
  const bool in_hand = configuration == Configuration::kEyeInHand;
  std::vector<PosePair> consistent(pairs.begin(), pairs.end());
  for (PosePair& pair : consistent) {
    const Pose& G = pair.T_base_flange;
    pair.T_cam_target = in_hand ? Pose(X.inverse() * G.inverse() * Y) : Pose(X.inverse() * G * Y);
  }
  ProblemData data;
  data.pairs = consistent;
  data.in_hand = in_hand;
  data.form = RefineForm::kErrorsInVariables;
  data.fixed_axis = fixed_axis;
  State state;
  state.x = ToBlock(X);
  state.y = ToBlock(Y);
  state.e.assign(consistent.size(), ErrorBlock{0, 0, 0, 0, 0, 0});
  const Stage stage(data, state, std::vector<bool>(consistent.size(), true), WeightsFor(noise),
                    Stage::kPlainLeastSquares);
  PoseUncertainty bound;
  const FitStatistics stats = stage.Statistics();
  if (stats.ok) bound.covariance = stats.covariance.topLeftCorner<6, 6>();
  return bound;
}

}  // namespace handeye
