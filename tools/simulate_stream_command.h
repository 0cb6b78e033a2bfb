// `handeye simulate stream`: a synthetic stream dataset (issue 16) with a known clock offset, valid
// input of `handeye solve`, the truth in "reference_X" and "description".
#pragma once

#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>

#include "solver/motions.h"

namespace handeye {

struct SimulateStreamOptions {
  Configuration configuration = Configuration::kEyeInHand;
  double duration_s = 30.0;
  double robot_rate_hz = 200.0;
  double camera_rate_hz = 20.0;
  double time_offset_ms = 0.0;  // δ: robot time = camera time + δ
  std::uint64_t seed = 1;
  std::string out;  // a file to write instead of `out` ("" or "-" = `out`)
};

// The dataset document: configuration, units (m, rad), both streams, reference_X, description.
nlohmann::json SimulatedStreamDataset(const SimulateStreamOptions& options);

// Writes the document (indented) to options.out or `out`; exit status 0, or 1 with the reason on
// `err` when the file cannot be written, 2 for options out of range.
int RunSimulateStreamCommand(const SimulateStreamOptions& options, std::ostream& out,
                             std::ostream& err);

}  // namespace handeye
