// libFuzzer target: any bytes as one pose object. A pose that parses is a rigid transform with
// finite entries and round-trips through the output form.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "api/pose_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
  if (j.is_discarded()) return 0;
  for (const handeye::Units units :
       {handeye::Units{},
        handeye::Units{handeye::LengthUnit::kMillimetre, handeye::AngleUnit::kDegree}}) {
    const handeye::Result<handeye::Pose> pose = handeye::ParsePose(j, units, "");
    if (!pose) {
      if (pose.error().message.empty()) __builtin_trap();
      continue;
    }
    if (!pose->matrix().allFinite()) __builtin_trap();
    std::string why;
    if (!handeye::IsRotationMatrix(pose->linear(), 1e-5, &why)) __builtin_trap();
    const nlohmann::json out = handeye::PoseToJson(*pose, handeye::LengthUnit::kMetre);
    const nlohmann::json again = {{"matrix", out["matrix"]}};
    if (!handeye::ParsePose(again, handeye::Units{}, "").ok()) __builtin_trap();
  }
  return 0;
}
