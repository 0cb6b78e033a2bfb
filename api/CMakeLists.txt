# JSON <-> domain types and validation.
add_library(handeye_api
  units.cc
  pose_json.cc
  dataset_json.cc
  calibration_json.cc
)
target_include_directories(handeye_api PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(handeye_api PUBLIC handeye_solver nlohmann_json::nlohmann_json
                      PRIVATE handeye_warnings)
