// `handeye suggest FILE [--count K]` (issue 15): the next stops for a dataset document, ranked by
// the predicted uncertainty of X (as GET /v1/sessions/{id}/suggestions; default view settings, no
// target), or the default plan around the first stop when the data cannot be solved yet.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

#include "solver/pose_forms.h"

namespace handeye {

struct SuggestCommandOptions {
  std::string input = "-";  // a file path, or "-" for stdin
  int count = 3;            // 1..10
  std::optional<VendorFormat> robot_format;
  unsigned seed = 1;  // of the candidate sampler
};

// Exit statuses as `handeye solve`: 0, 2 bad input, 1 other failures.
int RunSuggestCommand(const SuggestCommandOptions& options, std::istream& in, std::ostream& out,
                      std::ostream& err);

}  // namespace handeye
