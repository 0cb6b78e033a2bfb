#include "solver/pose_forms.h"

#include <cassert>
#include <cmath>

namespace handeye {
namespace {

// Below this, cos(middle angle) (Tait-Bryan) or sin(middle angle) (proper Euler) counts as zero:
// gimbal lock. Rotation entries carry ~1e-16 of rounding, so this is far above noise.
constexpr double kGimbalEpsilon = 1e-12;

// Levi-Civita symbol of three axis indices: +1 for a cyclic order of (x, y, z), -1 for an
// anti-cyclic one, 0 when two are equal. e_p x e_q = Eps(p, q, r) e_r.
int Eps(int p, int q, int r) {
  if (p == q || q == r || p == r) return 0;
  return (q - p + 3) % 3 == 1 ? 1 : -1;
}

int ThirdAxis(int p, int q) { return 3 - p - q; }  // the axis that is neither p nor q (p != q)

// Intrinsic decomposition R = R_f(a) R_j(b) R_l(c) with axes (f, j, l), j != f, j != l.
Eigen::Vector3d IntrinsicAnglesFromRotation(const std::array<int, 3>& axes,
                                            const Eigen::Matrix3d& R) {
  const int f = axes[0];
  const int j = axes[1];
  const int l = axes[2];
  double a = 0.0;
  double b = 0.0;
  double side = 0.0;  // |cos b| (Tait-Bryan) or |sin b| (proper); 0 at gimbal lock
  if (f != l) {
    // Tait-Bryan: row f of R is (cos b cos c, -s cos b sin c, s sin b) in columns (f, j, l).
    const int s = Eps(f, j, l);
    side = std::hypot(R(f, f), R(f, j));
    b = std::atan2(s * R(f, l), side);
    // Column l is (-s cos b sin a, cos b cos a) in rows (j, l).
    a = std::atan2(-s * R(j, l), R(l, l));
  } else {
    // Proper Euler, k the third axis: row f is (cos b, sin b sin c, s sin b cos c) in (f, j, k),
    // column f is (sin b sin a, -s sin b cos a) in rows (j, k).
    const int k = ThirdAxis(f, j);
    const int s = Eps(f, j, k);
    side = std::hypot(R(f, j), R(f, k));
    b = std::atan2(side, R(f, f));
    a = std::atan2(R(j, f), -s * R(k, f));
  }
  if (side < kGimbalEpsilon) {
    // a and c now turn about (anti)parallel axes and only their sum or difference is defined;
    // put it all into a (c = 0):
    // then column j of R is R_f(a) e_j = cos a e_j + sin a (e_f x e_j).
    const int n = ThirdAxis(f, j);
    a = std::atan2(Eps(f, j, n) * R(n, j), R(j, j));
  }
  // c from M = R_f(a)ᵀ R = R_j(b) R_l(c) rather than from R directly: row j of M is row j of
  // R_l(c), and deriving c from the a actually chosen makes the errors in a and c cancel near
  // gimbal lock (both turn about nearly the same axis there).
  const Eigen::Matrix3d M = AxisRotation(f, a).transpose() * R;
  const int m = ThirdAxis(j, l);
  const double c = std::atan2(Eps(j, l, m) * M(j, m), M(j, j));
  return {a, b, c};
}

// Proper rotation of degrees (a, b, c) about fixed axes x, y, z in turn: Rz(c) Ry(b) Rx(a). This is
// fanuc's (W, P, R) and yaskawa's (Rx, Ry, Rz).
const EulerSequence kExtrinsicXyz{{0, 1, 2}, false};
const EulerSequence kIntrinsicZyx{{2, 1, 0}, true};  // kuka's (A, B, C)

Eigen::Vector3d DegToRad3(double a, double b, double c) {
  return {DegToRad(a), DegToRad(b), DegToRad(c)};
}

}  // namespace

std::string EulerSequence::Name() const {
  std::string name;
  for (int axis : axes) name += static_cast<char>((intrinsic ? 'X' : 'x') + axis);
  return name;
}

Result<EulerSequence> ParseEulerSequence(std::string_view name) {
  const std::string quoted = "'" + std::string(name) + "'";
  if (name.size() != 3) {
    return Error::InvalidInput("", "unknown Euler sequence " + quoted +
                                       ": expected three axis letters such as \"ZYX\" or \"xyz\"");
  }
  const bool upper = name[0] >= 'X' && name[0] <= 'Z';
  EulerSequence sequence;
  sequence.intrinsic = upper;
  for (std::size_t i = 0; i < 3; ++i) {
    const char base = upper ? 'X' : 'x';
    if (name[i] < base || name[i] > base + 2) {
      return Error::InvalidInput("", "unknown Euler sequence " + quoted +
                                         ": letters must be x, y, z, all upper case (intrinsic) "
                                         "or all lower case (extrinsic)");
    }
    sequence.axes[i] = name[i] - base;
  }
  if (sequence.axes[0] == sequence.axes[1] || sequence.axes[1] == sequence.axes[2]) {
    return Error::InvalidInput(
        "", "unknown Euler sequence " + quoted + ": neighbouring axes must differ");
  }
  return sequence;
}

std::array<EulerSequence, 12> AllEulerSequences(bool intrinsic) {
  return {{{{0, 1, 2}, intrinsic},
           {{0, 2, 1}, intrinsic},
           {{1, 0, 2}, intrinsic},
           {{1, 2, 0}, intrinsic},
           {{2, 0, 1}, intrinsic},
           {{2, 1, 0}, intrinsic},
           {{0, 1, 0}, intrinsic},
           {{0, 2, 0}, intrinsic},
           {{1, 0, 1}, intrinsic},
           {{1, 2, 1}, intrinsic},
           {{2, 0, 2}, intrinsic},
           {{2, 1, 2}, intrinsic}}};
}

Eigen::Matrix3d AxisRotation(int axis, double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

Eigen::Matrix3d RotationFromEuler(const EulerSequence& sequence, const Eigen::Vector3d& angles) {
  const auto& ax = sequence.axes;
  if (sequence.intrinsic) {
    return AxisRotation(ax[0], angles[0]) * AxisRotation(ax[1], angles[1]) *
           AxisRotation(ax[2], angles[2]);
  }
  // Fixed axes: the first rotation is applied first, so it stands rightmost.
  return AxisRotation(ax[2], angles[2]) * AxisRotation(ax[1], angles[1]) *
         AxisRotation(ax[0], angles[0]);
}

Eigen::Vector3d EulerFromRotation(const EulerSequence& sequence, const Eigen::Matrix3d& R) {
  if (sequence.intrinsic) return IntrinsicAnglesFromRotation(sequence.axes, R);
  // Extrinsic "abc" with (a, b, c) is intrinsic "CBA" with (c, b, a).
  const std::array<int, 3> reversed{sequence.axes[2], sequence.axes[1], sequence.axes[0]};
  const Eigen::Vector3d angles = IntrinsicAnglesFromRotation(reversed, R);
  return {angles[2], angles[1], angles[0]};
}

Result<VendorFormat> ParseVendorFormat(std::string_view name) {
  for (VendorFormat format : kAllVendorFormats) {
    if (name == VendorFormatName(format)) return format;
  }
  return Error::InvalidInput("", "unknown format '" + std::string(name) +
                                     "': expected one of ur, kuka, abb, fanuc, yaskawa");
}

std::string VendorFormatName(VendorFormat format) {
  switch (format) {
    case VendorFormat::kUr:
      return "ur";
    case VendorFormat::kKuka:
      return "kuka";
    case VendorFormat::kAbb:
      return "abb";
    case VendorFormat::kFanuc:
      return "fanuc";
    case VendorFormat::kYaskawa:
      return "yaskawa";
  }
  return "unknown";
}

std::size_t VendorValueCount(VendorFormat format) { return format == VendorFormat::kAbb ? 7 : 6; }

Pose PoseFromVendorValues(VendorFormat format, std::span<const double> v) {
  assert(v.size() == VendorValueCount(format));
  if (format == VendorFormat::kUr) {
    return MakePose(RotationFromRotationVector({v[3], v[4], v[5]}), {v[0], v[1], v[2]});
  }
  const Eigen::Vector3d t = Eigen::Vector3d(v[0], v[1], v[2]) * 1e-3;  // the others use mm
  switch (format) {
    case VendorFormat::kKuka:
      return MakePose(RotationFromEuler(kIntrinsicZyx, DegToRad3(v[3], v[4], v[5])), t);
    case VendorFormat::kAbb:
      return MakePose(RotationFromQuat(QuatWxyz(v[3], v[4], v[5], v[6])), t);
    case VendorFormat::kFanuc:
    case VendorFormat::kYaskawa:
      return MakePose(RotationFromEuler(kExtrinsicXyz, DegToRad3(v[3], v[4], v[5])), t);
    case VendorFormat::kUr:
      break;  // handled above
  }
  return Pose::Identity();
}

std::vector<double> VendorValuesFromPose(VendorFormat format, const Pose& T) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  if (format == VendorFormat::kUr) {
    const Eigen::Vector3d r = RotationVectorFromRotation(R);
    return {t.x(), t.y(), t.z(), r.x(), r.y(), r.z()};
  }
  const Eigen::Vector3d mm = t * 1e3;
  if (format == VendorFormat::kAbb) {
    const QuatWxyz q = QuatFromRotation(R);
    return {mm.x(), mm.y(), mm.z(), q(0), q(1), q(2), q(3)};
  }
  const Eigen::Vector3d angles =
      EulerFromRotation(format == VendorFormat::kKuka ? kIntrinsicZyx : kExtrinsicXyz, R);
  return {mm.x(), mm.y(), mm.z(), RadToDeg(angles[0]), RadToDeg(angles[1]), RadToDeg(angles[2])};
}

}  // namespace handeye
