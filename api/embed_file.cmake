# cmake -DINPUT=<file> -DOUTPUT=<file.cc> -P embed_file.cmake
#
# Writes a C++ source that defines `handeye::kOpenApiYaml` (the bytes of INPUT, NUL-terminated)
# and `handeye::OpenApiYaml()` (api/openapi_document.h). The bytes are written as hex escapes, so
# no content of INPUT can break the literal.
if(NOT DEFINED INPUT OR NOT DEFINED OUTPUT)
  message(FATAL_ERROR "usage: cmake -DINPUT=<file> -DOUTPUT=<file.cc> -P embed_file.cmake")
endif()
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_length)
math(EXPR size "${hex_length} / 2")
# A string literal of "\xNN" escapes (each escape closed by the next backslash or quote), split
# into one literal of 32 bytes per line; the compiler adds the terminating NUL.
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "\\\\x\\1" bytes "${hex}")
string(REGEX REPLACE "((\\\\x[0-9a-f][0-9a-f]){32})" "\\1\"\n    \"" bytes "${bytes}")
file(WRITE "${OUTPUT}"
"// Generated from ${INPUT} by api/embed_file.cmake. Do not edit.
#include \"api/openapi_document.h\"

namespace handeye {

extern const char kOpenApiYaml[];
const char kOpenApiYaml[${size} + 1] =
    \"${bytes}\";

std::string_view OpenApiYaml() { return std::string_view(kOpenApiYaml, ${size}); }

}  // namespace handeye
")
