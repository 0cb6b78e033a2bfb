// What every simulation experiment of `handeye simulate` checks before it runs.
#pragma once

#include <optional>
#include <ostream>
#include <string>

namespace handeye {

// Checks the number of trials and creates the output folder. Returns the exit status to end
// with (2: fewer than 1 trial, 1: the folder cannot be created), having said why on `log`, or
// std::nullopt when the experiment may run.
std::optional<int> PrepareExperiment(int trials, const std::string& out_dir, std::ostream& log);

}  // namespace handeye
