// Variance-component estimation for the refinement (issue 13; Förstner 1979, after Helmert): the
// σ of each noise component (solver/noise_model.h) from the residuals of the maximum-likelihood
// fit, iterated with it. At a solution with whitened residuals v, the new variance of component k
// is σ_k² · (v_kᵀ v_k) / r_k, where v_k are its rows and r_k = Σ over them of (1 - h_ii) is their
// share of the redundancy (h: hat matrix of the whitened linearised problem). At the fixed point
// each component's whitened sum of squares equals its redundancy.
//
// Separability: robot translation noise enters the camera residual as an isotropic translation
// noise in a frame fixed to the camera (eye-in-hand) or turning with the flange (eye-to-hand), so
// the data determine only σ_cl² + σ_rt² (camera x, y) and σ_cd² + σ_rt² (camera z), not the split.
// When all three are free, those two sums are estimated and the robot translation is held at
// min(its prior, √(½ · the smaller sum)), the rest being camera noise. Robot and camera rotation
// noise are told apart by the lever arm (a robot rotation error moves the camera's view of the
// target, a camera rotation error does not), but weakly: with 15 stops the robot rotation's rows
// carry some 10 degrees of freedom, the depth's some 8.
//
// Ties: estimating five σ's from few stops makes each noisy (and the weights, X and its σ with
// them). So once the free estimation has converged, two pairs are tested against the prior's
// ratio - robot rotation σ / camera rotation σ, camera depth σ / lateral σ - by the likelihood
// ratio of the restricted (REML) likelihood, tied and free, at the 99 % level of χ² (1 degree of
// freedom per tie); a pair the data do not tell apart from the prior's ratio is estimated on as one
// scale from its pooled rows. (Testing the ratio of the free estimates instead fails: a weakly
// determined σ runs off with its own weight, and its redundancy with it. Starting tied and
// splitting fails too: with a tied robot rotation the fit explains a noisy robot's lever-arm errors
// as camera translation noise, and the rotation rows show no misfit.)
#pragma once

#include <array>

#include "solver/noise_model.h"

namespace handeye {

struct NoiseEstimationPlan {
  NoiseFlags estimate{};                // components re-estimated from the residuals
  bool robot_translation_held = false;  // free but not separable: see above
  bool rotation_tied = false;           // robot rotation σ moves with the camera rotation σ
  bool depth_tied = false;              // camera depth σ moves with the lateral σ
};

// Which components to estimate when the user fixed `fixed` (no ties yet).
NoiseEstimationPlan PlanNoiseEstimation(const NoiseFlags& fixed);

// Moves a and b to the prior's ratio, at their mean variance factor.
void TieToPriorRatio(NoiseModel& noise, const NoiseModel& prior, NoiseComponent a,
                     NoiseComponent b);

using ComponentSums = std::array<double, kNoiseComponentCount>;  // indexed by NoiseComponent

// One Förstner step on `noise` from the whitened sums of squares and the redundancies at the
// current σ. A component with less than half a degree of freedom of redundancy keeps its σ; floors
// keep every σ above 1 % of the largest σ of its kind (rotation, translation) and above 1e-6 rad /
// 1e-7 m. `prior` gives the held robot translation's ceiling. Returns the largest relative change
// of a σ.
double UpdateNoise(NoiseModel& noise, const NoiseModel& prior, const NoiseEstimationPlan& plan,
                   const ComponentSums& weighted_ss, const ComponentSums& redundancy);

// Quantile p of the χ² distribution with `dof` (> 0, not necessarily whole) degrees of freedom,
// by the Wilson–Hilferty cube-root approximation (relative error < 1 % from 1 degree of freedom
// for p in [0.005, 0.995]).
double ChiSquareQuantile(double dof, double p);

// Whether a sum of squared whitened residuals `ss` over `redundancy` degrees of freedom is
// consistent with σ's being right: inside the two-sided 99 % interval of χ².
bool VarianceFactorConsistent(double ss, double redundancy);

}  // namespace handeye
