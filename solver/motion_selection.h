// Which stop pairs become motions when all pairs would be too many (docs/conventions.md "Motions",
// issue 18): all i < j pairs grow quadratically with the stops (3,000 stops: 4.5 million motions,
// minutes and gigabytes), while a few well-chosen partners per stop carry nearly all of the
// information a closed form uses.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "solver/motions.h"

namespace handeye {

// Up to this many stops every pair i < j is a motion (60 stops: 1,770 motions); beyond, the
// selection below.
inline constexpr std::size_t kAllPairsMaxStops = 60;
// Partners chosen per stop beyond kAllPairsMaxStops: at most this many motions per stop.
inline constexpr int kPartnersPerStop = 12;
// Candidate partners scored per stop (a bounded subset of the others, below).
inline constexpr int kCandidatesPerStop = 32;
// A candidate already in this many selected motions is passed over (2.5 kPartnersPerStop; the
// average is 2 kPartnersPerStop).
inline constexpr int kMaxMotionsPerPartner = 30;

// The informative selection: for every stop i, kCandidatesPerStop candidate partners
// j = (i + offset) mod n at fixed offsets spread over 1..n-1 (offset 1, the next stop, and a
// golden-ratio sequence, which no periodic trajectory aliases with); among the candidates whose
// robot and camera rotations both reach `min_rotation_deg` (the others carry no rotation
// information) and that are in fewer than kMaxMotionsPerPartner motions so far, kPartnersPerStop
// chosen greedily by
//
//   score(j) = sin(θ_ij / 2) · (1 + min over partners m already chosen for i of sin φ(n_ij, n_im))
//
// with θ_ij the robot motion's rotation angle, n_ij its axis and φ the angle between two axes as
// lines (sin(θ/2) is the size of the motion's K block, docs/conventions.md "Methods"; the 1 lets
// the angle decide among parallel axes, as with four-axis robots). The first partner is the
// largest rotation, each next one a large rotation about an axis unlike those already chosen.
//
// Why bounded: every stop's pose noise enters all its motions, so a stop that is everyone's
// partner (the most tilted one, say) is not averaged out. Scoring more candidates or capping less
// concentrated the motions on such stops and made the closed forms worse than on all pairs
// (64 candidates: 1.3x the translation error at 200 stops eye-in-hand); with these settings they
// are within a few per cent of all pairs (motion_selection_test).
//
// Returns the distinct pairs (i < j), sorted: at most kPartnersPerStop · n of them.
// Deterministic: a function of the poses only (ties go to the smaller offset). Cost
// O(n · kCandidatesPerStop · kPartnersPerStop); memory O(n · kPartnersPerStop).
std::vector<StopPair> SelectInformativePairs(std::span<const PosePair> pairs,
                                             Configuration configuration, double min_rotation_deg);

}  // namespace handeye
