// The length and angle units a session (or a single pose) may be given in. Inside the solver
// everything is metres and radians; the API layer converts on the way in and out (api/units.h).
#pragma once

namespace handeye {

enum class LengthUnit { kMetre, kMillimetre };  // "m", "mm" (solver/setting_names.h)
enum class AngleUnit { kRadian, kDegree };      // "rad", "deg"

struct Units {
  LengthUnit length = LengthUnit::kMetre;
  AngleUnit angle = AngleUnit::kRadian;
};

}  // namespace handeye
