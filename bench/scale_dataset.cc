// Writes a simulated dataset document (the realistic cell of docs/conventions.md "Simulation
// scenarios": camera noise 0.1° / 0.5 mm, robot 0.02° / 0.2 mm per axis) with any number of stops,
// for timing `handeye solve` at scale (bench/scale_bench.sh, issue 18). The true X goes into the
// document's "reference_X" (metadata the solve ignores).
//
//   build/bench/scale_dataset STOPS eye_in_hand|eye_to_hand [SEED] > dataset.json
#include <cstdio>
#include <cstdlib>
#include <string>

#include "solver/simulation.h"

namespace {

void PrintMatrix(const handeye::Pose& T) {
  std::printf("{\"matrix\": [");
  for (int r = 0; r < 4; ++r) {
    std::printf("%s[%.17g, %.17g, %.17g, %.17g]", r ? ", " : "", T(r, 0), T(r, 1), T(r, 2),
                T(r, 3));
  }
  std::printf("]}");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || std::atoi(argv[1]) < 3 ||
      (std::string(argv[2]) != "eye_in_hand" && std::string(argv[2]) != "eye_to_hand")) {
    std::fprintf(stderr, "usage: scale_dataset STOPS(>=3) eye_in_hand|eye_to_hand [SEED]\n");
    return 2;
  }
  const int stops = std::atoi(argv[1]);
  const std::string configuration = argv[2];
  handeye::Rng rng(argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1);
  const handeye::SimulatedRun run =
      handeye::SimulateRun(handeye::RealisticCellScenario(configuration == "eye_in_hand"
                                                              ? handeye::Configuration::kEyeInHand
                                                              : handeye::Configuration::kEyeToHand,
                                                          stops),
                           rng);
  std::printf("{\"configuration\": \"%s\",\n\"reference_X\": ", configuration.c_str());
  PrintMatrix(run.X);
  std::printf(",\n\"pairs\": [\n");
  for (std::size_t k = 0; k < run.pairs.size(); ++k) {
    std::printf("%s{\"robot\": ", k ? ",\n" : "");
    PrintMatrix(run.pairs[k].T_base_flange);
    std::printf(", \"camera\": ");
    PrintMatrix(run.pairs[k].T_cam_target);
    std::printf("}");
  }
  std::printf("]}\n");
  return 0;
}
