#include "solver/hand_eye.h"

#include "solver/setting_names.h"

namespace handeye {

// The tables' names are string literals: data() is null-terminated.
const char* MethodName(Method method) { return kMethodNames.Name(method).data(); }

const char* NormName(TranslationNorm norm) { return kTranslationNormNames.Name(norm).data(); }

}  // namespace handeye
