// Pose pairs and the relative motions A X = X B formed from them (docs/conventions.md "Motions").
#pragma once

#include <compare>
#include <span>
#include <vector>

#include "solver/geometry.h"

namespace handeye {

enum class Configuration {
  kEyeInHand,  // camera on the flange: X = T_flange_cam, Y = T_base_target, G_i X C_i = Y
  kEyeToHand,  // camera fixed, target on the flange: X = T_base_cam, Y = T_flange_target,
               // inv(G_i) X C_i = Y
};

enum class Pairing {
  kAll,          // every i < j (what OpenCV does)
  kConsecutive,  // (i, i+1)
};

// What a cell controller sends at one robot stop.
struct PosePair {
  Pose T_base_flange;  // G_i, from the robot controller
  Pose T_cam_target;   // C_i, from the camera's extrinsic calibration
  int index = 0;       // position in arrival order (0-based); kept through exclusions
};

// One relative motion between stops i < j (positions in the span given to FormMotions).
struct Motion {
  int i = 0;
  int j = 0;
  Pose A;  // robot side:  eye-in-hand inv(G_i) G_j,  eye-to-hand G_i inv(G_j)
  Pose B;  // camera side: C_i inv(C_j)
};

std::vector<Motion> FormMotions(std::span<const PosePair> pairs, Configuration configuration,
                                Pairing pairing);

// Two stops by their positions in a span of pose pairs, i < j.
struct StopPair {
  int i = 0;
  int j = 0;
  friend bool operator==(const StopPair&, const StopPair&) = default;
  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads a defaulted <=>
  friend auto operator<=>(const StopPair&, const StopPair&) = default;
};

// The motions of the given stop pairs (each i < j < pairs.size()), in their order.
std::vector<Motion> FormMotions(std::span<const PosePair> pairs, Configuration configuration,
                                std::span<const StopPair> stop_pairs);

// Y_i for one stop given X: eye-in-hand G_i X C_i (= T_base_target), eye-to-hand inv(G_i) X C_i
// (= T_flange_target).
Pose ConstantTransformFor(const PosePair& pair, const Pose& X, Configuration configuration);

// Number of motions FormMotions gives for n stops.
std::size_t MotionCount(std::size_t stops, Pairing pairing);

}  // namespace handeye
