#include "api/pose_repairs.h"

#include <cstdio>

namespace handeye {

std::string PoseRepairWarning(const PoseRepairs& repairs) {
  if (repairs.count == 0) return "";
  char deviation[32];
  std::snprintf(deviation, sizeof deviation, "%.3g", repairs.max_deviation);
  return std::to_string(repairs.count) + (repairs.count == 1 ? " pose was" : " poses were") +
         " repaired onto the nearest rotation (largest deviation " + deviation +
         ": max |RᵀR - I| of a matrix, | |q| - 1 | of a quaternion)";
}

nlohmann::json PoseRepairsJson(const PoseRepairs& repairs) {
  return {{"count", repairs.count}, {"max_deviation", repairs.max_deviation}};
}

}  // namespace handeye
