// The rotation and pose forms clients send (docs/conventions.md "Pose forms"): Euler sequences and
// robot vendor formats, converted to and from the solver's Pose. Pure mathematics: parsing of the
// short names is here, everything JSON is in api/pose_json.h.
//
// Euler convention (the widely used rule, as in SciPy): the sequence names three axes; upper case
// is intrinsic (rotating axes), lower case extrinsic (fixed axes). For angles (a, b, c):
//   intrinsic "ABC": R = R_A(a) R_B(b) R_C(c)      e.g. "ZYX": R = Rz(a) Ry(b) Rx(c)
//   extrinsic "abc": R = R_c(c) R_b(b) R_a(a)      e.g. "xyz": R = Rz(c) Ry(b) Rx(a)
// so extrinsic "xyz" with (a, b, c) equals intrinsic "ZYX" with (c, b, a). Angles are radians.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "solver/geometry.h"
#include "solver/status.h"

namespace handeye {

// One of the 12 Euler sequences: 6 Tait-Bryan (three distinct axes, e.g. ZYX) and 6 proper Euler
// (first axis repeated, e.g. ZXZ), each intrinsic or extrinsic.
struct EulerSequence {
  std::array<int, 3> axes{2, 1, 0};  // 0 = x, 1 = y, 2 = z, in the order the name spells them
  bool intrinsic = true;

  // "ZYX", "xyz", ...: the name ParseEulerSequence accepts.
  std::string Name() const;
  friend bool operator==(const EulerSequence&, const EulerSequence&) = default;
};

// Accepts exactly three letters from {x, y, z}, all upper case (intrinsic) or all lower case
// (extrinsic), with no two neighbours equal (XYX is fine, XXY is not).
Result<EulerSequence> ParseEulerSequence(std::string_view name);

// All 12 sequences in the given flavour; handy for tests and documentation.
std::array<EulerSequence, 12> AllEulerSequences(bool intrinsic);

// Elementary rotation about axis 0, 1 or 2 (x, y, z) by `angle` rad.
Eigen::Matrix3d AxisRotation(int axis, double angle);

// Rotation of angles (a, b, c) rad in `sequence`, see the convention above.
Eigen::Matrix3d RotationFromEuler(const EulerSequence& sequence, const Eigen::Vector3d& angles);

// Inverse of RotationFromEuler: angles (a, b, c) in rad, with the middle angle in [-pi/2, pi/2]
// (Tait-Bryan) or [0, pi] (proper Euler) and the outer two in (-pi, pi]. At gimbal lock (middle
// angle at its limit) only the sum or difference of the outer angles is defined; then the angle of
// the rotation applied first to a vector (the third angle of an intrinsic sequence, the first of an
// extrinsic one) is set to 0. RotationFromEuler of the result is R in every case.
Eigen::Vector3d EulerFromRotation(const EulerSequence& sequence, const Eigen::Matrix3d& R);

// Robot controller pose formats (docs/conventions.md "Pose forms"). Each fixes its own units:
//   kUr      [x, y, z, rx, ry, rz]     metres, rotation vector in rad
//   kKuka    [X, Y, Z, A, B, C]        mm, degrees, R = Rz(A) Ry(B) Rx(C)
//   kAbb     [x, y, z, q1, q2, q3, q4] mm, unit quaternion scalar first (q1 = w)
//   kFanuc   [X, Y, Z, W, P, R]        mm, degrees, R = Rz(R) Ry(P) Rx(W)
//   kYaskawa [X, Y, Z, Rx, Ry, Rz]     mm, degrees, R = Rz(Rz) Ry(Ry) Rx(Rx)
enum class VendorFormat { kUr, kKuka, kAbb, kFanuc, kYaskawa };

inline constexpr std::array<VendorFormat, 5> kAllVendorFormats = {
    VendorFormat::kUr, VendorFormat::kKuka, VendorFormat::kAbb, VendorFormat::kFanuc,
    VendorFormat::kYaskawa};

// "ur", "kuka", "abb", "fanuc", "yaskawa" (lower case only, as in the API).
Result<VendorFormat> ParseVendorFormat(std::string_view name);
std::string VendorFormatName(VendorFormat format);
// Number of values of the format: 7 for abb, 6 for the others.
std::size_t VendorValueCount(VendorFormat format);

// Pose (translation in metres) of a vendor value list. `values.size()` must be
// VendorValueCount(format) (asserted; the JSON layer checks it with a proper error). The abb
// quaternion is normalised here; checking that it was a unit quaternion is the caller's job.
Pose PoseFromVendorValues(VendorFormat format, std::span<const double> values);

// Inverse of PoseFromVendorValues. Angles come from EulerFromRotation / RotationVectorFromRotation
// / QuatFromRotation (so the abb quaternion has q1 >= 0).
std::vector<double> VendorValuesFromPose(VendorFormat format, const Pose& T);

}  // namespace handeye
