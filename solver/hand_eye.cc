#include "solver/hand_eye.h"

namespace handeye {

const char* MethodName(Method method) {
  switch (method) {
    case Method::kIdq:
      return "idq";
    case Method::kCdq:
      return "cdq";
    case Method::kTsaiLenz:
      return "tsai";
    case Method::kParkMartin:
      return "park";
  }
  return "?";
}

const char* NormName(TranslationNorm norm) {
  return norm == TranslationNorm::kLinf ? "linf" : "l2";
}

}  // namespace handeye
