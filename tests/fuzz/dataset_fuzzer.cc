// libFuzzer target: any bytes as a dataset document. Parsing must return a value or an error that
// names a field, never crash; a parsed document small enough to solve quickly is solved and
// written out as a calibration document.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/calibration_json.h"
#include "api/dataset_json.h"
#include "solver/calibrate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const handeye::Result<handeye::Dataset> dataset = handeye::ParseDatasetText(text);
  if (!dataset) {
    if (dataset.error().message.empty()) __builtin_trap();  // every error says why
    return 0;
  }
  if (dataset->pairs.size() > 12) return 0;  // keep each run fast
  for (handeye::Method method : {handeye::Method::kIdq, handeye::Method::kCdq,
                                 handeye::Method::kTsaiLenz, handeye::Method::kParkMartin}) {
    handeye::CalibrationOptions options;
    options.configuration = dataset->configuration;
    options.pairing = dataset->pairing;
    options.method = method;
    const handeye::Result<handeye::Calibration> calibration =
        handeye::Calibrate(dataset->pairs, options);
    if (calibration) {
      (void)handeye::CalibrationToJson(*calibration, dataset->units.length, dataset->ids).dump();
    }
  }
  return 0;
}
