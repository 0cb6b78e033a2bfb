// Pose pairs written in every pose form of docs/conventions.md (matrix, quaternions, rotation
// vector, Euler, units overridden per pose, vendor formats), for the daemon integration tests.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "matrix_json.h"
#include "solver/geometry.h"
#include "solver/motions.h"
#include "solver/pose_forms.h"

namespace handeye::testing {

using nlohmann::json;

enum class PoseForm {
  kMatrix,
  kQuaternion,
  kQuaternionWxyz,
  kQuaternionXyzw,
  kRotationVector,
  kEulerIntrinsicZYX,
  kEulerExtrinsicXyz,
  kEulerProperZXZ,
  kMillimetreDegree,
  kUr,
  kKuka,
  kAbb,
  kFanuc,
  kYaskawa,
};

inline constexpr PoseForm kAllPoseForms[] = {PoseForm::kMatrix,
                                             PoseForm::kQuaternion,
                                             PoseForm::kQuaternionWxyz,
                                             PoseForm::kQuaternionXyzw,
                                             PoseForm::kRotationVector,
                                             PoseForm::kEulerIntrinsicZYX,
                                             PoseForm::kEulerExtrinsicXyz,
                                             PoseForm::kEulerProperZXZ,
                                             PoseForm::kMillimetreDegree,
                                             PoseForm::kUr,
                                             PoseForm::kKuka,
                                             PoseForm::kAbb,
                                             PoseForm::kFanuc,
                                             PoseForm::kYaskawa};

inline const char* PoseFormName(PoseForm form) {
  switch (form) {
    case PoseForm::kMatrix:
      return "Matrix";
    case PoseForm::kQuaternion:
      return "Quaternion";
    case PoseForm::kQuaternionWxyz:
      return "QuaternionWxyz";
    case PoseForm::kQuaternionXyzw:
      return "QuaternionXyzw";
    case PoseForm::kRotationVector:
      return "RotationVector";
    case PoseForm::kEulerIntrinsicZYX:
      return "EulerZYX";
    case PoseForm::kEulerExtrinsicXyz:
      return "Eulerxyz";
    case PoseForm::kEulerProperZXZ:
      return "EulerZXZ";
    case PoseForm::kMillimetreDegree:
      return "MillimetreDegree";
    case PoseForm::kUr:
      return "Ur";
    case PoseForm::kKuka:
      return "Kuka";
    case PoseForm::kAbb:
      return "Abb";
    case PoseForm::kFanuc:
      return "Fanuc";
    case PoseForm::kYaskawa:
      return "Yaskawa";
  }
  return "?";
}

inline json Vec3Json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

inline json EulerJson(const char* sequence, const Pose& T) {
  const Eigen::Vector3d angles = EulerFromRotation(*ParseEulerSequence(sequence), T.linear());
  return {{"translation", Vec3Json(T.translation())},
          {"euler", {{"sequence", sequence}, {"angles", Vec3Json(angles)}}}};
}

inline json VendorJson(VendorFormat format, const Pose& T) {
  return {{"format", VendorFormatName(format)}, {"values", VendorValuesFromPose(format, T)}};
}

// T (metres) as a pose object in `form`.
inline json PoseJson(const Pose& T, PoseForm form) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  const QuatWxyz q = QuatFromRotation(R);
  switch (form) {
    case PoseForm::kMatrix: {
      json rows = json::array();
      for (int r = 0; r < 4; ++r) rows.push_back({T(r, 0), T(r, 1), T(r, 2), T(r, 3)});
      return {{"matrix", rows}};
    }
    case PoseForm::kQuaternion:
      return {{"translation", Vec3Json(t)},
              {"quaternion", {{"w", q[0]}, {"x", q[1]}, {"y", q[2]}, {"z", q[3]}}}};
    case PoseForm::kQuaternionWxyz:
      return {{"translation", Vec3Json(t)}, {"quaternion_wxyz", {q[0], q[1], q[2], q[3]}}};
    case PoseForm::kQuaternionXyzw:
      return {{"translation", Vec3Json(t)}, {"quaternion_xyzw", {q[1], q[2], q[3], q[0]}}};
    case PoseForm::kRotationVector:
      return {{"translation", Vec3Json(t)},
              {"rotation_vector", Vec3Json(RotationVectorFromRotation(R))}};
    case PoseForm::kEulerIntrinsicZYX:
      return EulerJson("ZYX", T);
    case PoseForm::kEulerExtrinsicXyz:
      return EulerJson("xyz", T);
    case PoseForm::kEulerProperZXZ:
      return EulerJson("ZXZ", T);
    case PoseForm::kMillimetreDegree:
      return {{"translation", Vec3Json(t * 1000.0)},
              {"rotation_vector", Vec3Json(RotationVectorFromRotation(R) * (180.0 / kPi))},
              {"length_unit", "mm"},
              {"angle_unit", "deg"}};
    case PoseForm::kUr:
      return VendorJson(VendorFormat::kUr, T);
    case PoseForm::kKuka:
      return VendorJson(VendorFormat::kKuka, T);
    case PoseForm::kAbb:
      return VendorJson(VendorFormat::kAbb, T);
    case PoseForm::kFanuc:
      return VendorJson(VendorFormat::kFanuc, T);
    case PoseForm::kYaskawa:
      return VendorJson(VendorFormat::kYaskawa, T);
  }
  return nullptr;
}

inline json PairJson(const PosePair& pair, PoseForm form = PoseForm::kMatrix,
                     const std::string& id = "") {
  json out = {{"robot", PoseJson(pair.T_base_flange, form)},
              {"camera", PoseJson(pair.T_cam_target, form)}};
  if (!id.empty()) out["id"] = id;
  return out;
}

}  // namespace handeye::testing
