#include "tools/experiment_output.h"

#include <filesystem>
#include <system_error>

namespace handeye {

std::optional<int> PrepareExperiment(int trials, const std::string& out_dir, std::ostream& log) {
  if (trials < 1) {
    log << "error: --trials must be at least 1 (got " << trials << ")\n";
    return 2;
  }
  const std::filesystem::path dir(out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    log << "error: cannot create " << dir.string() << ": " << ec.message() << "\n";
    return 1;
  }
  return std::nullopt;
}

}  // namespace handeye
