# JSON <-> domain types and validation.
add_library(handeye_api
  units.cc
  pose_json.cc
  pose_repairs.cc
  stream_json.cc
  frames.cc
  calibration_export.cc
  dataset_json.cc
  calibration_json.cc
  constraints_json.cc
  guidance_json.cc
  noise_json.cc
  json_text.cc
)
target_include_directories(handeye_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_api PUBLIC handeye_solver nlohmann_json::nlohmann_json
                      PRIVATE handeye_warnings)
handeye_precompile(handeye_api <nlohmann/json.hpp> <Eigen/Dense> <Eigen/Geometry> <string> <vector>)

# The OpenAPI document, embedded: api/openapi.yaml becomes a generated openapi_document.cc
# (handeye::OpenApiYaml(), api/openapi_document.h), regenerated whenever the YAML changes.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc
  COMMAND ${CMAKE_COMMAND} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/openapi.yaml
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/openapi.yaml ${CMAKE_CURRENT_SOURCE_DIR}/embed_file.cmake
  COMMENT "Embedding api/openapi.yaml"
  VERBATIM)
add_library(handeye_openapi STATIC ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc
            openapi_document.h)
target_include_directories(handeye_openapi PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_openapi PRIVATE handeye_warnings)
