// The OpenAPI 3.1 description of the HTTP API (api/openapi.yaml), built into the binary so that
// handeyed can serve it at GET /v1/openapi.yaml (Content-Type: application/yaml).
//
// The bytes are generated at build time from api/openapi.yaml (api/embed_file.cmake); the target
// is handeye_openapi.
#pragma once

#include <string_view>

namespace handeye {

// api/openapi.yaml byte for byte (UTF-8), followed by a NUL that is not part of it.
extern const char kOpenApiYaml[];

// The document as a view of static storage: valid for the whole program.
std::string_view OpenApiYaml();

}  // namespace handeye
