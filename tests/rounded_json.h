// Every floating-point number of a JSON value rounded to a number of decimals, as a controller or a
// camera SDK printing 3-6 decimals would send it (issue 12's tolerant intake).
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>

namespace handeye::testing {

inline nlohmann::json Rounded(const nlohmann::json& j, int decimals) {
  if (j.is_number_float()) {
    const double scale = std::pow(10.0, decimals);
    return std::round(j.get<double>() * scale) / scale;
  }
  nlohmann::json out = j;
  if (j.is_structured()) {
    for (nlohmann::json& value : out) value = Rounded(value, decimals);
  }
  return out;
}

}  // namespace handeye::testing
